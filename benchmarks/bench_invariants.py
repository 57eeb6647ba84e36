"""What the run-time invariants of ``gielis evolve`` cost, against the run they guard.

The fast path is a default NSGA-II run (view_complexity, mirror_symmetry, paper_fitness;
42 views at 128 px; 2 spawned workers); the figures are the time of the two checks the
runner makes: ``check_population`` after every generation (every kept individual holds its
stored objectives) and ``rescore_sample`` at the end (the best and 3 sampled genomes
evaluated again in the run's process, renderer start included).

Run: ``.venv/bin/python benchmarks/bench_invariants.py [--pop 40] [--generations 6]``
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
from pathlib import Path

from gielis.evolve import Callback, RunConfig, RunStore, run_evolution
from gielis.evolve.invariants import check_population, rescore_sample
from gielis.evolve.runner import measures_for


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pop", type=int, default=40)
    ap.add_argument("--generations", type=int, default=6)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--quick", action="store_true",
                    help="pop 4 x 1 generation in this process, the best and 1 sampled "
                    "genome rescored")
    args = ap.parse_args()
    sampled = 3  # genomes rescore_sample draws beside the best
    if args.quick:  # a check that it runs: seconds, not a figure to record
        args.pop, args.generations, sampled, args.workers = 4, 1, 1, 1

    class TimeChecks(Callback):
        seconds = 0.0

        def notify(self, run):
            t0 = time.perf_counter()
            check_population(run.algorithm.pop, run.space, run.scored, run.generation)
            TimeChecks.seconds += time.perf_counter() - t0
            self.run = run

    print(f"# bench_invariants  {platform.node()}  {os.cpu_count()} cores  "
          f"{time.strftime('%Y-%m-%d %H:%M')}  load {os.getloadavg()[0]:.1f}  "
          f"pop {args.pop} x {args.generations}, {args.workers} workers")
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        cfg = RunConfig(algorithm="nsga2", pop=args.pop, generations=args.generations,
                        seed=1, workers=args.workers)
        timer = TimeChecks()
        t0 = time.perf_counter()
        res = run_evolution(cfg, run_dir, export=False, progress=lambda s: None,
                            callbacks=(timer,))
        t_run = time.perf_counter() - t0
        with RunStore(run_dir / "run.sqlite") as st:
            rows = st.computed()
        run = timer.run
        t0 = time.perf_counter()
        n = rescore_sample(rows, run.space, run.objectives,
                           measures_for(cfg, run.objectives), cfg, n=sampled,
                           always=(rows[0]["key"],))
        t_rescore = time.perf_counter() - t0
    print(f"run {t_run:.1f} s, {res.n_computed} evaluations ({res.n_computed / t_run:.1f}/s), "
          "both checks included")
    print(f"check_population, all {args.generations + 1} generations: "
          f"{timer.seconds * 1000:.1f} ms ({100 * timer.seconds / t_run:.3f} % of the run)")
    print(f"rescore_sample, {n} genomes in this process: {t_rescore:.2f} s "
          f"({100 * t_rescore / t_run:.1f} % of the run)")


if __name__ == "__main__":
    main()
