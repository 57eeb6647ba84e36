"""One mesh per genome: a default evaluation, print checks included, against the fixed grid.

Same process, same genomes (seeded samples of the default 0-60 supershape space, invalid
ones skipped), candidates evaluated in turn as one worker does:

``baseline``
    The evaluation before per-genome grids: a 64 x 64 mesh, 42 Fibonacci views at 128 px,
    the default NSGA-II objectives' measures, no print checks.
``default``
    The shipped default evaluation (:func:`gielis.evolve.evaluate.evaluate_genome` with the
    default NSGA-II run's measures, ``print_checks`` included since it is required, and
    its gate: a candidate failing the required ``print_ok`` is not drawn or scored further,
    as it is infeasible whatever its other values).

For each it reports the median milliseconds a candidate, wall and CPU (the process's, the
rasteriser's threads included: steadier than wall time on a shared machine), a breakdown
(meshing, the depth pass with its read-back, the view measures, the print checks), the
default's depth pass alone against the whole baseline (the least ratio any saving
elsewhere can reach), and for the default mesh the median and largest triangle counts and
the binary STL size at the print size.

``--run DIR`` takes the genomes a run evaluated instead (its ``run.sqlite``, spread evenly
over its generations, each genome once): what that run paid per candidate, where random
genomes are the first generation only. Run ``.venv/bin/python benchmarks/bench_mesh.py``
(several minutes on 2 cores) or ``--quick``. Record the output in benchmarks/RESULTS.md
with the load.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from datetime import date

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OPENCV_FOR_THREADS_NUM"):
    os.environ.setdefault(_k, "1")  # as a worker runs (gielis.render.WORKER_ENV)

import gielis.aesthetics as aesthetics  # noqa: E402
import gielis.render as render  # noqa: E402  (sets the OpenGL platform first)
from gielis.evolve.config import RunConfig  # noqa: E402
from gielis.evolve.evaluate import evaluate_genome  # noqa: E402
from gielis.evolve.objectives import resolve_objectives  # noqa: E402
from gielis.evolve.runner import measures_for  # noqa: E402
from gielis.shapes.errors import GielisError  # noqa: E402
from gielis.shapes.spaces import supershape_space  # noqa: E402

BASELINE_GRID, BASELINE_VIEWS = 64, "fibonacci-42"
PHASES = ("mesh", "depth pass", "measures", "print checks")


def genomes(n: int, seed: int = 0):
    """``n`` valid genomes of the default space, the same for both paths."""
    sp = supershape_space("0-60")
    out, i = [], 0
    while len(out) < n:
        g = sp.sample(seed + i)
        i += 1
        try:
            sp.shape(g).check(64)
        except GielisError:
            continue
        out.append(g)
    return sp, out


def run_genomes(run: str, n: int):
    """``n`` genomes a run evaluated (valid, distinct), spread evenly over its generations."""
    import json
    from pathlib import Path

    from gielis.evolve.store import RunStore

    cfg = json.loads((Path(run) / "config.json").read_text())
    sp = supershape_space(cfg["config"].get("range", "0-60"))
    rows = [r for r in RunStore(Path(run) / "run.sqlite").computed() if r["valid"]]
    if not rows:
        raise SystemExit(f"{run}: no valid evaluation in its run.sqlite")
    pick = [rows[round(i * (len(rows) - 1) / max(n - 1, 1))] for i in range(min(n, len(rows)))]
    return sp, [r["genome"] for r in pick]


#: CPU milliseconds of each phase of the last :func:`_ms` calls, by phase name.
_CPU: dict[str, float] = {}


def _ms(fn, phase: str | None = None) -> tuple[float, object]:
    """Wall milliseconds of ``fn()`` and its value; its CPU ms go to ``_CPU[phase]``."""
    t, c = time.perf_counter(), time.process_time()
    v = fn()
    if phase:
        _CPU[phase] = (time.process_time() - c) * 1000
    return (time.perf_counter() - t) * 1000, v


def breakdown(sp, g, measures, *, resolution, views, gate=()):
    """Milliseconds of each phase of one evaluation (as evaluate_genome runs them)."""
    shape = sp.shape(g)
    # the one mesh as a candidate is scored and its file holds it (print size, welded);
    # the views draw it too, as the file's views do
    _CPU.clear()
    t_mesh, mesh = _ms(lambda: aesthetics.shape_mesh(shape, resolution=resolution), "mesh")
    t_print, passed = 0.0, True
    if "print_checks" in measures:  # first, as the gate scores it
        t_print, s = _ms(lambda: aesthetics.score(mesh, measures=["print_checks"]),
                         "print checks")
        passed = all(s.get(o, 1.0) >= 1 for o in gate)
    t_depth = t_meas = 0.0
    if passed:
        t_depth, vs = _ms(lambda: aesthetics.render_views(mesh, measures, views=views),
                          "depth pass")
        view_measures = [m for m in measures if m != "print_checks"]
        t_meas, _ = _ms(lambda: aesthetics.score(mesh, views=vs, genome=g,
                                                 measures=view_measures), "measures")
    return {"mesh": t_mesh, "depth pass": t_depth, "measures": t_meas,
            "print checks": t_print, "triangles": len(mesh.faces),
            "stl_mb": (84 + 50 * len(mesh.faces)) / 1e6,
            "cpu": {k: _CPU.get(k, 0.0) for k in PHASES}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="3 genomes, one pass")
    ap.add_argument("--genomes", type=int, help="genomes (default 24)")
    ap.add_argument("--run", help="the genomes this run folder evaluated (its run.sqlite), "
                    "spread over its generations, instead of random ones")
    args = ap.parse_args(argv)
    n = args.genomes or (3 if args.quick else 24)
    cfg = RunConfig()
    objectives = resolve_objectives(cfg.objectives)
    default = tuple(dict.fromkeys(measures_for(cfg, objectives) + ("print_checks",)))
    base = tuple(m for m in measures_for(RunConfig(require=()), objectives)
                 if m != "print_checks")
    sp, gs = run_genomes(args.run, n) if args.run else genomes(n)
    n = len(gs)
    source = f"evaluated by {args.run}" if args.run else "of supershape 0-60"
    print(f"{date.today()} {platform.node()} load {os.getloadavg()[0]:.2f}; {n} genomes "
          f"{source}; require={','.join(cfg.require) or 'none'}")
    print(f"default measures : {', '.join(default)}  (resolution {cfg.resolution}, "
          f"{cfg.views})")
    print(f"baseline measures: {', '.join(base)}  (grid {BASELINE_GRID}, {BASELINE_VIEWS})")
    gate = tuple(cfg.require)
    for g in gs[:2]:  # warm both renderers and the caches
        evaluate_genome(sp, g, base, BASELINE_GRID, views=BASELINE_VIEWS)
        evaluate_genome(sp, g, default, cfg.resolution, views=cfg.views)
    totals = {"baseline": [], "default": []}
    cpu = {"baseline": [], "default": []}  # the process's CPU (llvmpipe's threads too)
    for g in gs:  # interleaved, so load changes hit both alike
        for name, res, views, ms, gt in (("baseline", BASELINE_GRID, BASELINE_VIEWS, base, ()),
                                         ("default", cfg.resolution, cfg.views, default, gate)):
            c = time.process_time()
            totals[name].append(_ms(lambda g=g, ms=ms, res=res, views=views, gt=gt:
                                    evaluate_genome(sp, g, ms, res, views=views, gate=gt))[0])
            cpu[name].append((time.process_time() - c) * 1000)
    b, d = statistics.median(totals["baseline"]), statistics.median(totals["default"])
    print(f"\nper candidate, median ms: baseline {b:.1f}, default {d:.1f}: "
          f"{d / b:.2f}x the baseline (target <= 1.5x)")
    cb, cd = statistics.median(cpu["baseline"]), statistics.median(cpu["default"])
    print(f"  CPU, median ms: baseline {cb:.1f}, default {cd:.1f}: {cd / cb:.2f}x "
          "(steadier than wall time on a loaded machine)")
    sb, sd = sum(totals["baseline"]), sum(totals["default"])
    print(f"  sum over {n}: baseline {sb:.0f} ms, default {sd:.0f} ms ({sd / sb:.2f}x)")
    paths = (("baseline", BASELINE_GRID, BASELINE_VIEWS, base, ()),
             ("default", cfg.resolution, cfg.views, default, gate))
    rows_of = {name: [] for name, *_ in paths}
    for g in gs:  # interleaved too
        for name, res, views, ms, gt in paths:
            rows_of[name].append(breakdown(sp, g, ms, resolution=res, views=views, gate=gt))
    medians = {}
    for name, *_ in paths:
        rows = rows_of[name]
        parts = {k: statistics.median(r[k] for r in rows) for k in PHASES}
        cpu_parts = {k: statistics.median(r["cpu"][k] for r in rows) for k in PHASES}
        medians[name] = cpu_parts
        tri = [r["triangles"] for r in rows]
        stl = [r["stl_mb"] for r in rows]
        print(f"{name:9s} breakdown, median ms: " + ", ".join(f"{k} {v:.1f}"
                                                              for k, v in parts.items()))
        print(f"{'':9s} CPU ms: " + ", ".join(f"{k} {v:.1f}" for k, v in cpu_parts.items()))
        print(f"{'':9s} triangles (the views draw the same mesh) median "
              f"{statistics.median(tri):.0f} (max {max(tri)}), "
              f"binary STL median {statistics.median(stl):.2f} MB (max {max(stl):.2f})")
    # the floor the views set: the default's depth pass alone against the whole baseline
    floor = medians["default"]["depth pass"] / sum(medians["baseline"].values())
    print(f"default depth pass alone: {floor:.2f}x the baseline's whole breakdown (CPU) "
          f"(views drawn: the print mesh, {cfg.views})")
    print(f"renderers: {render.get_renderer.__name__} per process; load after "
          f"{os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
