"""Resolution study: the default measures on a fixed 64 grid and on per-genome grids,
against their converged values, and what each sampling costs.

Run: ``.venv/bin/python benchmarks/bench_resolution.py`` (``--n 200`` random genomes per
range for the formula measures, ``--n-mesh 20`` of them for the mesh and view measures,
``--ref 512`` the reference grid of those). Genomes: paper 001's 25 presets and seeded
uniform samples of each of its five ranges (invalid shapes skipped). For each measure
output and sampling it prints the median and 90th percentile of |value - converged|, and
that 90th percentile over the output's spread across the genomes (the interquartile range
of the converged values): an error well below the spread does not change rankings; and
the median and 90th percentile of the relative error |value - converged| / |converged|.

- formula measures (radius_differential, fitness_eq2_p000, fitness_eq5_p001): "before"
  is today's reading off the 64 x 64 render mesh, "after" the default (1-D grids from
  ``resolution_for(shape, "measure")``), converged a 2**18-sample grid per factor (radius
  differential) or a 2048 x 2048 grid (the fitness);
- mesh and view measures (the rest of the default set): "before" the 64 x 64 mesh,
  "after" ``resolution_for(shape, "mesh")`` (the one mesh), converged the ``--ref`` grid (U = 2V).
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from datetime import date

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OPENCV_FOR_THREADS_NUM"):
    os.environ.setdefault(_k, "1")

import numpy as np  # noqa: E402

import gielis.aesthetics as aesthetics  # noqa: E402
import gielis.aesthetics.formula as formula  # noqa: E402
import gielis.render as render  # noqa: E402
from gielis.shapes import PRESETS, InvalidShape, Supershape, space  # noqa: E402
from gielis.shapes.spaces import RANGE_PRESETS  # noqa: E402

FORMULA = ("radius_differential", "fitness_eq2_p000", "fitness_eq5_p001")
MESHY = tuple(n for n in aesthetics.DEFAULT if n not in FORMULA + ("formula_symmetry",))


def genomes(n: int, seed: int = 0, every: int = 1) -> list[tuple[str, dict]]:
    """Every ``every``-th of the 25 paper presets and ``n`` valid random genomes per range
    (label, genome)."""
    out = [(f"preset:{k}", g) for k, (g, _) in PRESETS.items() if k.startswith("range")]
    out = out[::every]
    for r in RANGE_PRESETS:
        sp, rng, got = space(r), np.random.default_rng(seed), 0
        while got < n:
            g = sp.sample(rng)
            try:
                Supershape(**g).mesh(16)
            except InvalidShape:
                continue
            out.append((r, g))
            got += 1
    return out


def formula_values(g: dict) -> dict[str, tuple[float, float, float]]:
    """(before, after, converged) per formula output."""
    s = Supershape(**g)
    m64 = s.mesh(64)
    vals = {"radius_differential": (
        aesthetics.radius_differential(g, resolution=64), aesthetics.radius_differential(g),
        aesthetics.radius_differential(g, resolution=(1 << 18, 1 << 18)))}
    real = formula._resolution_for
    formula._resolution_for = lambda shape, use: (2048, 2048)
    formula._formula_facts.cache_clear()
    try:
        conv = {f: getattr(aesthetics, f)(None, g) for f in FORMULA[1:]}
    finally:
        formula._resolution_for = real
        formula._formula_facts.cache_clear()
    for f in FORMULA[1:]:
        fn = getattr(aesthetics, f)
        vals[f] = (fn(m64, g, grid="mesh"), fn(None, g), conv[f])
    return vals


def mesh_values(g: dict, grids: dict, renderer) -> tuple[dict, dict]:
    """Scores of the mesh/view measures and the seconds (mesh + views + score) per grid."""
    s = Supershape(**g)
    out, secs = {}, {}
    for name, res in grids.items():
        t = time.perf_counter()
        mesh = s.mesh(res(s) if callable(res) else res)
        views = renderer.render(mesh, channels=("silhouette", "depth"))
        out[name] = aesthetics.score(mesh, views=views, genome=g, measures=list(MESHY))
        secs[name] = time.perf_counter() - t
    return out, secs


def _table(rows: dict[str, dict[str, list]], samplings: tuple[str, ...], ref: str) -> None:
    print(f"{'output':<24} {'sampling':<8} {'median |err|':>13} {'p90 |err|':>11} "
          f"{'p90/IQR':>9} {'median rel':>11} {'p90 rel':>9}")
    for out, by in rows.items():
        conv = np.asarray(by[ref], dtype=float)
        fin = conv[np.isfinite(conv)]
        iqr = float(np.subtract(*np.percentile(fin, [75, 25]))) if fin.size else 0.0
        for smp in samplings:
            err = np.abs(np.asarray(by[smp], dtype=float) - conv)
            ok = np.isfinite(err)
            if not ok.any():
                continue
            rel = err[ok] / np.maximum(np.abs(conv[ok]), 1e-12)
            p90 = float(np.percentile(err[ok], 90))
            ratio = f"{p90 / iqr:>9.3f}" if iqr > 0 else f"{'-':>9}"
            print(f"{out:<24} {smp:<8} {np.median(err[ok]):>13.4g} {p90:>11.4g} {ratio} "
                  f"{np.median(rel):>11.2e} {np.percentile(rel, 90):>9.2e}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=200, help="random genomes per range (formula)")
    ap.add_argument("--n-mesh", type=int, default=20,
                    help="random genomes per range for the mesh/view measures")
    ap.add_argument("--ref", type=int, default=512, help="reference grid U (V = U/2)")
    ap.add_argument("--formula-only", action="store_true", help="skip the mesh/view part")
    ap.add_argument("--quick", action="store_true",
                    help="3 presets, 2 genomes a range, meshes of the presets only")
    args = ap.parse_args()
    every = 1
    if args.quick:  # a check that it runs: seconds, not a figure to record
        args.n, args.n_mesh, args.ref, every = 2, 0, 128, 12
    print(f"bench_resolution {date.today()} on {platform.node()} ({os.cpu_count()} CPUs), "
          f"python {platform.python_version()}")
    gs = genomes(args.n, every=every)
    n_presets = sum(1 for label, _ in gs if label.startswith("preset"))
    print(f"\n## formula measures: {len(gs)} genomes ({n_presets} presets + {args.n} per range)")
    rows: dict[str, dict[str, list]] = {}
    t_before = t_after = 0.0
    for _, g in gs:
        t = time.perf_counter()
        Supershape(**g).mesh(64)
        t_before += time.perf_counter() - t
        formula._formula_facts.cache_clear()
        t = time.perf_counter()
        for f in FORMULA:
            getattr(aesthetics, f)(**({"genome": g} if f == "radius_differential"
                                      else {"mesh": None, "genome": g}))
        t_after += time.perf_counter() - t
        for k, (b, a, c) in formula_values(g).items():
            d = rows.setdefault(k, {"before": [], "after": [], "converged": []})
            d["before"].append(b)
            d["after"].append(a)
            d["converged"].append(c)
    _table(rows, ("before", "after"), "converged")
    print(f"time per genome, the three formula measures on their 1-D grids: "
          f"{1e3 * t_after / len(gs):.2f} ms (building the 64 mesh alone: "
          f"{1e3 * t_before / len(gs):.2f} ms)")

    if args.formula_only:
        return
    mg = [x for x in gs if x[0].startswith("preset")]
    for r in RANGE_PRESETS:
        mg += [x for x in gs if x[0] == r][:args.n_mesh]
    renderer = render.get_renderer(aesthetics.scoring.VIEW_SIZE, aesthetics.scoring.VIEW_SET)
    grids = {"before": 64, "after": lambda s: s.resolution_for("mesh"),
             "converged": (args.ref, args.ref // 2)}
    print(f"\n## mesh and view measures: {len(mg)} genomes ({n_presets} presets + "
          f"{args.n_mesh} per range), converged = {args.ref} x {args.ref // 2}")
    rows, secs = {}, {k: [] for k in grids}
    for i, (_, g) in enumerate(mg):
        vals, sec = mesh_values(g, grids, renderer)
        for k in grids:
            secs[k].append(sec[k])
            for o, v in vals[k].items():
                rows.setdefault(o, {kk: [] for kk in grids})[k].append(v)
        if (i + 1) % 25 == 0:
            print(f"  {i + 1}/{len(mg)} genomes", flush=True)
    _table(rows, ("before", "after"), "converged")
    tri = [2 * u * (v - 1) for u, v in (Supershape(**g).resolution_for("mesh").size
                                         for _, g in mg)]
    print(f"per-genome render grids: median {np.median(tri):.0f} triangles, "
          f"{np.mean(np.asarray(tri) > 8064):.0%} finer than 64 x 64")
    for k, v in secs.items():
        print(f"time per genome (mesh + 42 views + measures), {k}: mean {np.mean(v):.3f} s, "
              f"median {np.median(v):.3f} s")


if __name__ == "__main__":
    main()
