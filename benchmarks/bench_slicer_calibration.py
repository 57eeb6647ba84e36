"""Calibrate the fast print checks against PrusaSlicer on a generated corpus.

Each shape of the corpus is checked by :func:`gielis.aesthetics.printability` (at the
export size, 60 mm, for generated shapes; at their own size in mm for the "user files")
and sliced by PrusaSlicer (:mod:`gielis.filescore.slicer`) in the orientation the checks
chose, twice, solid (100 % infill): without supports, as the part would be printed (a
slicer refuses a part whose first layer lays nothing, and the filament laid is compared
with the mesh's volume), and with automatic supports, whose filament is measured (with
them on, supports from the plate fill the first layer, so the refusal is not seen). The
corpus: random genomes of every range of both genome kinds, the presets, thin plates
(flat and standing), spikes and needles, overhangs (tilted slabs, T-shapes, mushrooms),
floating and multi-part shapes, and user-like files at several units.

The slicer's verdicts:

- *prints without supports*: sliced without supports it does not refuse and gives no
  "empty layer" warning, lays at least 95 % of the mesh's volume for the part (it drops
  no wall; more is a thin plate rounded up to whole layers), and with them the
  supports take at most :data:`SUPPORT_LIMIT` of the part's volume (a part in the air gets
  supports under it, so it fails here);
- *needs supports*: supports over :data:`SUPPORT_LIMIT` of the part's volume;
- *too thin*: sliced solid it lays under 95 % of the mesh's volume, or finds no layer.

Each is set against the fast verdict (``print_ok``; support share over the limit; a wall
or thickness below the nozzle or layer), as confusion matrices, with each disagreement
listed. Results are cached by mesh hash (``--cache``), so a second run slices nothing new.

Usage::

    nice -n 10 .venv/bin/python benchmarks/bench_slicer_calibration.py -j 2   # >= 300 shapes
    .venv/bin/python benchmarks/bench_slicer_calibration.py --quick            # 3 shapes
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import platform
import time
from collections import Counter
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

import numpy as np  # noqa: E402
import trimesh  # noqa: E402
from trimesh.creation import box, cone, cylinder, icosphere, revolve  # noqa: E402

import gielis.filescore.slicer as slicer_module  # noqa: E402
from gielis.aesthetics.printability import as_printed, printability  # noqa: E402
from gielis.filescore.slicer import find_slicer, slice_for_print  # noqa: E402
from gielis.parallel import make_executor  # noqa: E402
from gielis.shapes import (  # noqa: E402
    PRINT_SIZE_MM,
    RANGE_PRESETS,
    GielisError,
    mesh_for,
    preset,
    presets,
    space,
)

#: Supports over this share of the part's volume: the slicer says it needs them. A sphere
#: takes 6.4 % (30 mm), and the fast checks pass a sphere by design (MAX_SUPPORT_VOLUME).
SUPPORT_LIMIT = 0.10
#: Solid filament within this of the mesh's volume: the slicer drops nothing.
VOLUME_TOLERANCE = 0.05


def _turn(m, deg, axis=(0, 1, 0)):
    m = m.copy()
    m.apply_transform(trimesh.transformations.rotation_matrix(math.radians(deg), axis))
    return m


def _apart(a, b, offset):
    b = b.copy()
    b.apply_translation(offset)
    return trimesh.util.concatenate([a, b])


def made_shapes():
    """The hand-made cases: (name, kind, mesh, size_mm or None for its own size)."""
    out = []
    for t in (0.1, 0.15, 0.2, 0.3, 0.4, 0.6, 1.0):
        out.append((f"plate {t} mm flat", "plate", box(extents=(40, 20, t)), None))
        out.append((f"plate {t} mm standing", "plate", box(extents=(40, t, 20)), None))
    for d in (0.2, 0.3, 0.5, 0.8, 1.2, 2.0):
        out.append((f"needle {d} mm", "spike", cylinder(radius=d / 2, height=20, sections=24),
                    None))
        spiky = _apart(box(extents=(20, 20, 5)), cylinder(radius=d / 2, height=15, sections=24),
                       (0, 0, 9.9))  # the post sunk 0.1 mm into the block: one part
        out.append((f"post {d} mm on a block", "spike", spiky, None))
    for h in (5, 10, 20):
        out.append((f"cone tip {h} mm", "spike", cone(radius=h / 2, height=h, sections=48),
                    None))
    for deg in (20, 35, 45, 55, 70, 90):
        slab = _turn(box(extents=(4, 20, 30)), deg)
        out.append((f"slab tilted {deg} deg", "overhang", slab, None))
    for w in (10, 20, 40):
        tee = _apart(box(extents=(6, 6, 20)), box(extents=(w, 6, 4)), (0, 0, 11.9))
        out.append((f"T {w} mm", "overhang", tee, None))
    for r in (10, 20, 30):
        dome = [(r * np.cos(a), 20 + 8 * np.sin(a)) for a in np.linspace(0, np.pi / 2, 10)]
        m = revolve(np.array([(0, 0), (4, 0), (4, 20), *dome[:-1], (0, 28)]), sections=48)
        out.append((f"mushroom {r} mm", "overhang", m, None))
    out.append(("sphere 30 mm", "overhang", icosphere(4, radius=15), None))
    out.append(("octahedron on a tip", "floating",
                trimesh.convex.convex_hull(np.array([[0, 0, -10], [0, 0, 10], [10, 0, 0],
                                                     [-10, 0, 0], [0, 10, 0], [0, -10, 0]],
                                                    float)), None))
    for gap in (0.5, 5, 20):
        out.append((f"box over a box, {gap} mm gap", "floating",
                    _apart(box(extents=(10, 10, 10)), box(extents=(10, 10, 10)),
                           (0, 0, 10 + gap)), None))
        out.append((f"two boxes side by side, {gap} mm gap", "multipart",
                    _apart(box(extents=(10, 10, 10)), box(extents=(10, 10, 10)),
                           (10 + gap, 0, 0)), None))
    for shift in (2, 5, 8):
        out.append((f"two overlapping boxes, {shift} mm shift", "multipart",
                    _apart(box(extents=(10, 10, 10)), box(extents=(10, 10, 10)),
                           (shift, shift, 0)), None))
    out.append(("cross of two bars", "multipart",
                trimesh.util.concatenate([box(extents=(30, 4, 4)), box(extents=(4, 30, 4))]),
                None))
    out.append(("box inside a box", "multipart",
                trimesh.util.concatenate([box(extents=(20, 20, 20)), box(extents=(5, 5, 5))]),
                None))
    # User-like files: one part drawn in several units, read as mm (no --units).
    for unit, f in (("mm", 1.0), ("cm", 0.1), ("in", 1 / 25.4), ("m", 0.001)):
        for name, m in (("cube 20 mm", box(extents=(20, 20, 20))),
                        ("cylinder 30 mm", cylinder(radius=8, height=30, sections=48)),
                        ("sphere 40 mm", icosphere(3, radius=20))):
            m = m.copy()
            m.apply_scale(f)
            out.append((f"{name} drawn in {unit}", "user file", m, None))
    return out


#: ``--quick``: these hand-made cases and one random supershape at QUICK_MM (a 60 mm one
#: takes 15-25 CPU seconds to slice; these under a second each).
QUICK_MADE = ("cube 20 mm drawn in mm", "T 10 mm")
QUICK_MM = 20.0

#: The supershapes' grid: coarse, to keep slicing ~300 shapes within a machine-hour (the
#: verdicts come from walls of a millimetre and surfaces of 45°, which a 48 x 48 grid of a
#: 60 mm shape resolves; the spikiest shapes' tips are thinner still at any grid).
GRID = 48


def generated(rng, per_range: int, donuts: int):
    """Random genomes of every range and the donut, and the presets, at 60 mm."""
    out = []
    for name in presets():
        out.append((f"preset {name}", "preset", preset(name).mesh(GRID), PRINT_SIZE_MM))
    for rname in RANGE_PRESETS:
        sp = space(rname)
        for i in range(per_range):
            try:
                m = sp.shape(sp.sample(rng)).mesh(GRID)
            except GielisError:
                continue
            out.append((f"random {rname} #{i}", f"random {rname}", m, PRINT_SIZE_MM))
    sp = space("donut")
    for i in range(donuts):
        try:
            m = mesh_for(sp.shape(sp.sample(rng)), "render")
        except GielisError:
            continue
        out.append((f"random donut #{i}", "random donut", m, PRINT_SIZE_MM))
    return out


def _not_sliced(*_args, **_kw):
    raise LookupError("not in the cache")


def _task(context, item):
    cache, cached_only = context
    if cached_only:  # read what an earlier (interrupted) run sliced; slice nothing new
        slicer_module._run = _not_sliced
    name, kind, vertices, faces, size_mm = item
    mesh = trimesh.Trimesh(vertices, faces, process=False)
    t0 = time.perf_counter()
    try:
        rep = printability(mesh, size_mm=size_mm)
    except GielisError as e:
        return {"name": name, "kind": kind, "error": str(e)}
    fast_s = time.perf_counter() - t0
    try:
        solid = slice_for_print(mesh, rep, infill=1.0, supports=False, cache=cache)
        sup = slice_for_print(mesh, rep, infill=1.0, supports=True, cache=cache)
    except LookupError:
        return {"name": name, "kind": kind, "error": "not sliced"}
    sup = sup if sup["ok"] else None
    shells = len(mesh.split(only_watertight=False)) if rep["watertight"] else 1
    union = union_cm3(as_printed(mesh, rep)) if shells > 1 else None
    return {"name": name, "kind": kind, "fast_s": fast_s, "triangles": len(faces),
            "union_cm3": union,
            "fast": {k: rep[k] for k in ("ok", "badges", "wall_ok", "supports_ok",
                                         "support_share", "orientation", "wall_mm",
                                         "thickness_mm", "parts", "stable",
                                         "support_volume_share", "support_columns_share",
                                         "lost_volume_share", "dropped_share",
                                         "rounded_share", "first_layer_mm2")},
            "solid": solid, "supports": sup}


def union_cm3(mesh, n=40000, seed=0) -> float:
    """Volume of the union of a mesh's closed shells, cm³ (sampled: overlaps counted once)."""
    shells = mesh.split(only_watertight=False)
    lo, hi = mesh.bounds
    p = np.random.default_rng(seed).uniform(lo, hi, size=(n, 3))
    inside = np.zeros(n, dtype=bool)
    for sh in shells:
        inside |= sh.contains(p)
    return float(inside.mean() * np.prod(hi - lo)) / 1000.0


def slicer_verdicts(r: dict) -> dict:
    """The slicer's three verdicts for one result of :func:`_task`."""
    s, sup = r["solid"], r["supports"]
    vol = r.get("union_cm3") or s.get("mesh_cm3") or math.nan
    ratio = s.get("extruded_ratio", math.nan)
    ratio = math.nan if ratio is None else ratio
    if r.get("union_cm3") and s["ok"]:  # shells overlap: against the union's volume
        ratio = (s["filament_cm3"] - s["support_cm3"]) / r["union_cm3"]
    floating = "Empty layer" in (s.get("message") or "")
    support = (sup["support_cm3"] / vol) if sup and sup.get("ok") and vol > 0 else math.nan
    thin = (not s["ok"] and "No layers" in (s.get("message") or "")) or \
        (s["ok"] and ratio < 1 - VOLUME_TOLERANCE)
    needs = bool(support > SUPPORT_LIMIT) if math.isfinite(support) else not s["ok"]
    # More than the mesh is no fault: a 0.3 mm plate prints as two 0.2 mm layers.
    prints = bool(s["ok"] and not floating and ratio >= 1 - VOLUME_TOLERANCE
                  and math.isfinite(support) and support <= SUPPORT_LIMIT)
    return {"prints": prints, "needs_supports": needs, "too_thin": bool(thin),
            "floating": floating, "ratio": ratio, "support_share_of_volume": support,
            "refused": None if s["ok"] else s.get("message")}


def fast_verdicts(r: dict) -> dict:
    f = r["fast"]
    return {"prints": bool(f["ok"]), "needs_supports": not f["supports_ok"],
            "too_thin": not f["wall_ok"]}


def matrix(rows, key) -> tuple[str, float, list]:
    """A 2x2 confusion matrix in Markdown, the agreement and the disagreeing rows."""
    c = Counter((r["fastv"][key], r["slicerv"][key]) for r in rows)
    agree = (c[(True, True)] + c[(False, False)]) / max(len(rows), 1)
    text = (f"| fast \\ slicer | yes | no |\n|---|---|---|\n"
            f"| yes | {c[(True, True)]} | {c[(True, False)]} |\n"
            f"| no | {c[(False, True)]} | {c[(False, False)]} |")
    return text, agree, [r for r in rows if r["fastv"][key] != r["slicerv"][key]]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="3 small shapes, to check it runs")
    ap.add_argument("-j", "--workers", type=int, default=1)
    ap.add_argument("--per-range", type=int, default=33, help="random genomes per range")
    ap.add_argument("--donuts", type=int, default=50)
    ap.add_argument("--cache", default="out/slicer-calibration/cache")
    ap.add_argument("--out", default="out/slicer-calibration/results.json")
    ap.add_argument("--cached-only", action="store_true",
                    help="use only shapes an earlier run sliced (in --cache)")
    args = ap.parse_args()
    find_slicer()
    rng = np.random.default_rng(2026)
    if args.quick:  # a check that it runs: three small shapes, seconds of slicing
        made = {m[0]: m for m in made_shapes()}
        gen = generated(rng, 1, 1)
        n, k, m, _ = next(g for g in gen if g[1].startswith("random"))
        shapes = [made[n] for n in QUICK_MADE] + [(f"{n} at {QUICK_MM:g} mm", k, m, QUICK_MM)]
    else:
        gen = generated(rng, args.per_range, args.donuts)
        by_kind: dict[str, list] = {}
        for g in gen:
            by_kind.setdefault(g[1], []).append(g)
        # round robin over the kinds, so an interrupted run has some of each
        gen = [g for row in itertools.zip_longest(*by_kind.values()) for g in row if g]
        shapes = made_shapes() + gen
    items = [(n, k, np.asarray(m.vertices), np.asarray(m.faces), s) for n, k, m, s in shapes]
    t0 = time.perf_counter()
    rows = []
    with make_executor(args.workers) as ex:
        for i, r in enumerate(ex.map(_task, items, context=(args.cache, args.cached_only)), 1):
            if "error" not in r:
                r["fastv"], r["slicerv"] = fast_verdicts(r), slicer_verdicts(r)
                rows.append(r)
            if i % 25 == 0:
                print(f"  {i}/{len(items)} in {time.perf_counter() - t0:.0f} s", flush=True)
    wall = time.perf_counter() - t0
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(rows, default=str, indent=1))
    sliced = [r["solid"]["seconds"] for r in rows if not r["solid"].get("cached")]
    fast = [r["fast_s"] for r in rows]
    print(f"# slicer calibration, {time.strftime('%Y-%m-%d')}, {platform.node()}, "
          f"load {os.getloadavg()[0]:.1f}, {args.workers} worker(s), "
          f"{len(rows)} shapes ({len(items) - len(rows)} not meshable or not sliced), "
          f"{wall:.0f} s")
    print(f"kinds: {dict(Counter(r['kind'] for r in rows))}")
    if sliced:
        print(f"slice time (new slices, s): median {np.median(sliced):.2f}, "
              f"p90 {np.percentile(sliced, 90):.2f}, max {max(sliced):.2f}; fast checks "
              f"median {np.median(fast):.3f} s")
    for key, label in (("prints", "prints without supports"),
                       ("needs_supports", "needs supports"), ("too_thin", "too thin")):
        text, agree, bad = matrix(rows, key)
        print(f"\n## {label}: agreement {agree * 100:.1f} % ({len(rows) - len(bad)} of "
              f"{len(rows)})\n{text}")
        if key == "prints":  # by kind, and the generated shapes evolution meets
            by = Counter(r["kind"] for r in rows)
            ok = Counter(r["kind"] for r in rows if r not in bad)
            gen = [k for k in by if k.startswith(("random", "preset"))]
            g_ok, g_n = sum(ok[k] for k in gen), sum(by[k] for k in gen)
            print("by kind: " + ", ".join(f"{k} {ok[k]}/{by[k]}" for k in by)
                  + f"; generated {g_ok}/{g_n} ({100 * g_ok / max(g_n, 1):.1f} %)")
        for r in bad:
            s = r["slicerv"]
            print(f"- {r['name']} [{r['kind']}]: fast {r['fastv'][key]} "
                  f"({', '.join(r['fast']['badges']) or 'passes'}; {r['fast']['orientation']});"
                  f" slicer {s[key]} (ratio {s['ratio']:.3f}, supports "
                  f"{s['support_share_of_volume']:.3f} of volume"
                  + (f", refused: {s['refused']}" if s["refused"] else "")
                  + (", empty layer" if s["floating"] else "") + ")")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
