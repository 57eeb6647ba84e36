"""End-to-end NSGA-II evaluations/s against rendering alone, same candidates, same run.

The fast path is ``gielis evolve``'s loop: NSGA-II with the default objectives
(view_complexity, mirror_symmetry, paper_fitness), the measures' views
(``gielis.aesthetics.scoring.VIEW_SET`` at ``VIEW_SIZE``: 64 at 128 px), 2 spawned workers
that mesh, render and measure and return numbers, the SQLite store and a checkpoint per
generation. The baseline is the floor under it: the same distinct genomes meshed and
rendered (silhouette + depth) by 2 spawned workers of a plain ``ProcessPoolExecutor`` (not
gielis.parallel, so the baseline does not move with the code measured), no measures, no
pymoo, no store.
Target on the 2-core machine: >= 30 evaluations/s and >= 80 % of the render-only rate.

Run: ``.venv/bin/python benchmarks/bench_evolve.py [--pop 40] [--generations 6]``
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import platform
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path


def _init():
    os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    import gielis.render  # noqa: F401  (sets the platform before any OpenGL import)


def _render_only(args) -> int:
    space_json, genome = args
    import gielis.render as render
    from gielis import InvalidShape
    from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE  # the views the loop renders
    from gielis.shapes.spaces import ParameterSpace

    sp = ParameterSpace.from_json(space_json)
    try:
        mesh = sp.shape(genome).mesh(64)
    except InvalidShape:
        return 0
    vs = render.get_renderer(VIEW_SIZE, VIEW_SET).render(mesh, ("silhouette", "depth"))
    return int(vs.silhouette.sum())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pop", type=int, default=40)
    ap.add_argument("--generations", type=int, default=6)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="pop 4 x 1 generation")
    args = ap.parse_args()
    if args.quick:  # a check that it runs: seconds, not a figure to record
        args.pop, args.generations = 4, 1

    import gielis.render as render
    from gielis import space
    from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE
    from gielis.evolve import RunConfig, RunStore, run_evolution

    print(f"# bench_evolve  {platform.node()}  {os.cpu_count()} cores  "
          f"{time.strftime('%Y-%m-%d')}  pop {args.pop} x {args.generations} gens, "
          f"{args.workers} workers, {VIEW_SET} @ {VIEW_SIZE} px")
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        lines = []
        cfg = RunConfig(algorithm="nsga2", pop=args.pop, generations=args.generations, seed=1,
                        workers=args.workers)
        t0 = time.perf_counter()
        res = run_evolution(cfg, run_dir, export=False, progress=lines.append)
        t_evolve = time.perf_counter() - t0
        with RunStore(run_dir / "run.sqlite") as st:
            genomes = [r["genome"] for r in st.computed()]
            per_gen = [s["seconds"] for s in st.summaries()]
            computed = [s["computed"] for s in st.summaries()]
        # Pool start-up (spawn + imports + first renderer) is paid once per run: report
        # the steady rate over generations 2.. as well as the whole.
        steady = sum(computed[1:]) / sum(per_gen[1:]) if len(per_gen) > 1 else 0.0

        sj = space("0-60").to_json()
        ctx = mp.get_context("spawn")
        t0 = time.perf_counter()
        with render.worker_environment(), ProcessPoolExecutor(
            args.workers, mp_context=ctx, initializer=_init
        ) as pool:
            list(pool.map(_render_only, [(sj, genomes[0])] * args.workers))  # warm
            t1 = time.perf_counter()
            list(pool.map(_render_only, [(sj, g) for g in genomes], chunksize=4))
            t_render = time.perf_counter() - t1
        t_render_all = time.perf_counter() - t0

    n = res.n_computed
    e2e, rend = n / t_evolve, n / t_render
    print(f"evolve end to end : {n} evaluations in {t_evolve:6.2f} s = {e2e:6.1f} eval/s "
          f"(steady, gens 2..: {steady:6.1f} eval/s)")
    print(f"render only       : {n} candidates  in {t_render:6.2f} s = {rend:6.1f} cand/s "
          f"(with pool start-up {t_render_all:6.2f} s)")
    print(f"ratio evolve/render: {e2e / rend:.2f} (whole run), {steady / rend:.2f} (steady)")


if __name__ == "__main__":
    main()
