"""``gielis evolve``: the main job (``gielis runs`` and ``gielis show`` are in cli/runs.py)."""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from gielis.shapes.errors import ParameterError

from .runs import print_front

__all__ = ["add_parser"]

_EXAMPLES = """examples:
  gielis evolve                                   # NSGA-II, default objectives, all cores
  gielis evolve --objectives view_complexity,mirror_symmetry --pop 60 --generations 40
  gielis evolve --algorithm ep --range 0-20 --seed 3            # paper 001's EP (eq. 5)
  gielis evolve --algorithm ep --objectives paper_fitness_power_log10   # paper 000 eq. 3
  gielis evolve --algorithm paper-moea --crossover-rate 0.9 --mutation-rate 0.01
  gielis evolve --genome donut --objectives view_complexity,faces:min
  gielis evolve --resume runs/nsga2-20261212-101500-s1          # continue a killed run

Objectives are measure names (see 'gielis evolve --list-objectives'); each is read in
its registry direction, or as NAME:max / NAME:min. Exit codes: 0 done, 1 failed,
2 bad arguments, 130 interrupted (resume it with --resume RUN).
"""


#: The algorithms --help names; the registry (gielis.evolve.algorithms, which imports pymoo)
#: is checked when the command runs, so that building the parser stays instant.
_ALGORITHM_HELP = "nsga2 (default), ep (paper 001), paper-moea (paper 000, exp. 2)"


def add_parser(sub) -> None:
    p = sub.add_parser("evolve", help="evolve shapes (NSGA-II, paper EP, paper MOEA)",
                       description="Evolve superformula shapes with any mix of the measures "
                       "as objectives; every evaluation is stored in RUN/run.sqlite and a "
                       "checkpoint is written each generation.",
                       epilog=_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--algorithm", default="nsga2", metavar="NAME", help=_ALGORITHM_HELP)
    p.add_argument("--objectives", metavar="A,B,C",
                   help="measures to optimize (default per algorithm: nsga2 "
                   "view_complexity,mirror_symmetry,paper_fitness; ep paper_fitness; "
                   "paper-moea formula_symmetry,radius_differential)")
    p.add_argument("--genome", choices=("supershape", "donut"), default="supershape")
    p.add_argument("--range", default="0-60", help="number range: 0-20, 0-40, 0-60 (default), "
                   "0-120, 0-240")
    p.add_argument("--pop", type=int, help="population (nsga2 40; ep: lambda 100; "
                   "paper-moea 100)")
    p.add_argument("--generations", type=int, help="generations (nsga2 25, ep 10, "
                   "paper-moea 200)")
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help=f"evaluation processes (default: all cores, {os.cpu_count()})")
    p.add_argument("--crossover-rate", type=float, default=0.5,
                   help="paper-moea: per-gene uniform crossover rate (0.5 or 0.9)")
    p.add_argument("--mutation-rate", type=float, default=0.1,
                   help="paper-moea: per-gene Gaussian mutation rate (0.01 or 0.1)")
    p.add_argument("--sigma", type=float, default=0.1,
                   help="Gaussian mutation step as a fraction of each gene's range (0.1)")
    p.add_argument("--resolution", type=int, default=64, help="mesh grid (default 64)")
    p.add_argument("--run", metavar="DIR", help="run folder (default runs/ALGO-DATE-sSEED)")
    p.add_argument("--resume", metavar="DIR", help="continue the run in DIR")
    p.add_argument("--list-objectives", action="store_true",
                   help="list the measures usable as objectives and exit")
    p.set_defaults(func=run_evolve)


def run_evolve(args) -> int:
    from gielis.evolve.algorithms import ALGORITHM_DEFAULTS, ALGORITHMS
    from gielis.evolve.config import RunConfig
    from gielis.evolve.objectives import known_objectives, resolve_objectives
    from gielis.evolve.runner import run_evolution

    if args.list_objectives:
        _list_objectives(known_objectives())
        return 0
    if args.algorithm not in ALGORITHMS:
        raise ParameterError(f"argument --algorithm: invalid choice: {args.algorithm!r} "
                             f"(choose from {', '.join(sorted(ALGORITHMS))})")
    if args.workers < 1:
        raise ParameterError(f"--workers {args.workers} is out of range: >= 1")
    if args.resume:
        run_dir = Path(args.resume)
        config = RunConfig(workers=args.workers)
        print(f"Resuming {run_dir}")
        result = run_evolution(config, run_dir, resume=True)
    else:
        d = ALGORITHM_DEFAULTS[args.algorithm]
        if args.objectives:
            resolve_objectives(args.objectives)  # one clear line now, not after the run starts
            objectives = tuple(s.strip() for s in args.objectives.split(",") if s.strip())
        else:
            objectives = tuple(d["objectives"] or ())
        from gielis.shapes.spaces import space

        space(args.range if args.genome == "supershape" else "donut")  # validate early
        pop = d["pop"] if args.pop is None else args.pop
        gens = d["generations"] if args.generations is None else args.generations
        config = RunConfig(algorithm=args.algorithm, objectives=objectives, genome=args.genome,
                           range=args.range, pop=pop, generations=gens, seed=args.seed,
                           workers=args.workers, resolution=args.resolution,
                           crossover_rate=args.crossover_rate,
                           mutation_rate=args.mutation_rate, sigma=args.sigma)
        run_dir = Path(args.run or f"runs/{args.algorithm}-{time.strftime('%Y%m%d-%H%M%S')}"
                       f"-s{args.seed}")
        if run_dir.exists() and any(run_dir.iterdir()):
            raise ParameterError(f"run folder {run_dir} already exists: continue it with "
                                 f"--resume {run_dir}, or choose another --run")
        print(f"Run folder {run_dir}  ({args.algorithm}, pop {config.pop}, "
              f"{config.generations} generations, seed {config.seed}, "
              f"{config.workers} workers)")
        try:
            result = run_evolution(config, run_dir)
        except KeyboardInterrupt:
            print(f"Interrupted. Continue with: gielis evolve --resume {run_dir}")
            raise
    _print_result(result.run_dir)
    return 0


def _list_objectives(objectives: dict) -> None:
    # The descriptions come from the measures' docstrings (gallery.measure_info, light).
    from gielis.gallery.measure_info import describe, direction_word

    info = describe()
    width = max(map(len, objectives))
    for name, o in objectives.items():
        d = info.get(name, {})
        word = direction_word(o.direction, o.target)
        text = d.get("explanation") or ""
        print(f"{name:<{width}}  {word:<22} {text}")


def _print_result(run_dir: Path) -> None:
    summary = json.loads((run_dir / "summary.json").read_text())
    print(f"Done: {summary['generations']} generations, {summary['evaluations']} evaluations, "
          f"{summary['invalid']} infeasible.")
    print_front(run_dir, summary["front"])

