"""``gielis evolve``, ``gielis runs`` and ``gielis show``: the main job and its results."""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from gielis.shapes.errors import ParameterError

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


def add_parser(sub) -> None:
    from gielis.evolve.algorithms import ALGORITHMS

    p = sub.add_parser("evolve", help="evolve shapes (NSGA-II, paper EP, paper MOEA)",
                       description="Evolve superformula shapes with any mix of the measures "
                       "as objectives; every evaluation is stored in RUN/run.sqlite and a "
                       "checkpoint is written each generation.",
                       epilog=_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--algorithm", default="nsga2", choices=sorted(ALGORITHMS),
                   help="nsga2 (default), ep (paper 001), paper-moea (paper 000, exp. 2)")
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

    r = sub.add_parser("runs", help="list runs", description="List the runs under a folder.")
    r.add_argument("folder", nargs="?", default="runs")
    r.set_defaults(func=run_runs)

    s = sub.add_parser("show", help="print a run's summary and best shapes",
                       description="Print a run's configuration, progress and final set.")
    s.add_argument("run_dir", metavar="RUN")
    s.set_defaults(func=run_show)


def run_evolve(args) -> int:
    from gielis.evolve.algorithms import ALGORITHM_DEFAULTS
    from gielis.evolve.config import RunConfig
    from gielis.evolve.objectives import known_objectives, resolve_objectives
    from gielis.evolve.runner import run_evolution

    if args.list_objectives:
        for name, o in known_objectives().items():
            print(f"{name:<28} {o.direction}")
        return 0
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


def _print_result(run_dir: Path) -> None:
    summary = json.loads((run_dir / "summary.json").read_text())
    print(f"Done: {summary['generations']} generations, {summary['evaluations']} evaluations, "
          f"{summary['invalid']} infeasible.")
    _print_front(run_dir, summary["front"])


def _print_front(run_dir: Path, front: list[dict], limit: int = 10) -> None:
    if not front:
        print("No feasible shape in the final set.")
        return
    names = list(front[0]["objectives"])
    print(f"Final set ({len(front)} shapes), best by {names[0]} first:")
    print("  #  " + "  ".join(f"{n:>18}" for n in names) + "  genome")
    for i, m in enumerate(front[:limit]):
        vals = "  ".join(f"{m['objectives'][n]:>18.5g}" for n in names)
        genes = ",".join(f"{k}={v:g}" for k, v in m["genome"].items())
        print(f"{i:>3}  {vals}  {genes}")
    if len(front) > limit:
        print(f"  ... {len(front) - limit} more in {run_dir / 'best' / 'front.csv'}")
    best = run_dir / "best"
    if best.exists():
        print(f"STL, 3MF and PNG of each: {best.resolve()}")


def _run_info(run_dir: Path) -> dict:
    from gielis.evolve.store import STORE_NAME, RunStore

    cfg = json.loads((run_dir / "config.json").read_text())["config"]
    with RunStore(run_dir / STORE_NAME) as st:
        sums = st.summaries()
        status = st.get_meta("status", "unknown")
        n = st.count()
    done = sums[-1]["generation"] if sums else 0
    return {"cfg": cfg, "done": done, "status": status, "evaluations": n,
            "last": sums[-1] if sums else None}


def run_runs(args) -> int:
    folder = Path(args.folder)
    runs = sorted(p.parent for p in folder.glob("*/config.json")) if folder.exists() else []
    if not runs:
        print(f"No runs under {folder}/ (start one with 'gielis evolve').")
        return 0
    print(f"{'run':<40} {'algorithm':<11} {'gens':>9} {'evals':>7}  status      objectives")
    for r in runs:
        try:
            info = _run_info(r)
        except Exception as e:  # a damaged run folder is listed, not fatal
            print(f"{r.name:<40} (unreadable: {type(e).__name__})")
            continue
        c = info["cfg"]
        status = "complete" if info["status"] == "complete" else "incomplete"
        print(f"{r.name:<40} {c['algorithm']:<11} {info['done']:>4}/{c['generations']:<4} "
              f"{info['evaluations']:>7}  {status:<10}  {','.join(c['objectives'])}")
    return 0


def run_show(args) -> int:
    run_dir = Path(args.run_dir)
    if not (run_dir / "config.json").exists():
        raise ParameterError(f"{run_dir} is not a run folder (no config.json)")
    info = _run_info(run_dir)
    c = info["cfg"]
    print(f"Run {run_dir}")
    print(f"  algorithm   {c['algorithm']}  (pop {c['pop']}, seed {c['seed']})")
    print(f"  objectives  {', '.join(c['objectives'])}")
    print(f"  space       {c['genome']} {c['range'] if c['genome'] == 'supershape' else ''}")
    print(f"  progress    {info['done']}/{c['generations']} generations, "
          f"{info['evaluations']} evaluations, {info['status']}")
    if info["last"] and info["last"].get("best"):
        best = "  ".join(f"{k}={v:.4g}" for k, v in info["last"]["best"].items())
        print(f"  best        {best}")
    if (run_dir / "summary.json").exists():
        _print_front(run_dir, json.loads((run_dir / "summary.json").read_text())["front"])
    else:
        print(f"Not finished: continue with gielis evolve --resume {run_dir}")
    return 0
