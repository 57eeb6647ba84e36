"""``gielis evolve``, ``gielis runs`` and ``gielis show``: the main job and its results."""

from __future__ import annotations

import argparse
import json
import os
import time
from dataclasses import fields, replace
from pathlib import Path

from gielis.evolve.algorithms import ALGORITHMS
from gielis.evolve.config import ALGORITHM_DEFAULTS, ConfigError, RunConfig
from gielis.evolve.crossover import CROSSOVER_READINGS
from gielis.evolve.mutation import MUTATION_READINGS
from gielis.evolve.objectives import known_objectives, resolve_objectives
from gielis.evolve.runner import read_run_config, run_evolution
from gielis.evolve.store import STORE_NAME, RunStore
from gielis.shapes.errors import ParameterError
from gielis.shapes.spaces import space

__all__ = ["add_parser"]

_EXAMPLES = """examples:
  gielis evolve                                   # NSGA-II, default objectives, all cores
  gielis evolve --objectives view_complexity,mirror_symmetry --pop 60 --generations 40
  gielis evolve --algorithm ep --range 0-20 --seed 3            # paper 001's (1+100) EP
  gielis evolve --algorithm ep --objectives paper_fitness_power_log10   # paper 000 eq. 3
  gielis evolve --algorithm paper-moea --crossover-rate 0.9 --mutation-rate 0.01
  gielis evolve --algorithm paper-moea --crossover-reading gene --mutation-reading multiplicative
  gielis evolve --genome donut --objectives view_complexity,faces:min
  gielis evolve --resume runs/nsga2-20261212-101500-s1          # continue a killed run
  gielis evolve --resume runs/ep-20261212-101500-s3 --generations 20   # extend a run

--generations counts rounds of children after the initial population (generation 0), as
the papers do: ep --pop 100 --generations 10 evaluates 100 + 10 x 100 genomes.
Objectives are measure names (see 'gielis evolve --list-objectives'); each is read in
its registry direction, or as NAME:max / NAME:min. Exit codes: 0 done, 1 failed,
2 bad arguments, 130 interrupted (resume it with --resume RUN).
"""


def _flag(name: str, resume: bool = False) -> str:
    """Return the flag that sets the library's option ``name`` (``crossover_rate``)."""
    if name == "run_dir":
        return "--resume" if resume else "--run"
    return "--" + name.replace("_", "-")


def _default(name: str):
    return next(f.default for f in fields(RunConfig) if f.name == name)


def _per_algorithm(attr: str) -> str:
    return "; ".join(f"{a} {getattr(d, attr) if attr != 'objectives' else ','.join(d.objectives)}"
                     for a, d in ALGORITHM_DEFAULTS.items())


def add_parser(sub) -> None:
    """Add ``evolve``, ``runs`` and ``show`` to the ``gielis`` subcommands.

    Parameters
    ----------
    sub : argparse subparsers
        What ``gielis`` collects its subcommands in.
    """
    p = sub.add_parser("evolve", help="evolve shapes (NSGA-II, paper EP, paper MOEA)",
                       description="Evolve superformula shapes with any mix of the measures "
                       "as objectives; every evaluation is stored in RUN/run.sqlite and a "
                       "checkpoint is written each generation.",
                       epilog=_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--algorithm", default=_default("algorithm"), choices=sorted(ALGORITHMS),
                   help="nsga2 (default), ep (paper 001), paper-moea (paper 000, exp. 2)")
    p.add_argument("--objectives", metavar="A,B,C",
                   help=f"measures to optimize (default per algorithm: "
                   f"{_per_algorithm('objectives')})")
    p.add_argument("--genome", choices=("supershape", "donut"), default=None,
                   help=f"genome kind (default {_default('genome')})")
    p.add_argument("--range", help=f"number range: 0-20, 0-40, 0-60, 0-120, 0-240 "
                   f"(default {_default('range')})")
    p.add_argument("--pop", type=int, help="population (ep: lambda; default per algorithm: "
                   f"{_per_algorithm('pop')})")
    p.add_argument("--generations", type=int, help="rounds of children after the initial "
                   f"population (default per algorithm: {_per_algorithm('generations')}); "
                   "with --resume, a larger number extends the run")
    p.add_argument("--seed", type=int, help=f"random seed (default {_default('seed')})")
    p.add_argument("--workers", type=int,
                   help=f"evaluation processes (default: all cores, {os.cpu_count()})")
    p.add_argument("--crossover-rate", type=float,
                   help=f"paper-moea: crossover rate (paper: 0.5 or 0.9; default "
                   f"{_default('crossover_rate')})")
    p.add_argument("--crossover-reading", choices=sorted(CROSSOVER_READINGS),
                   help="paper-moea: pair = the rate is the chance a pair is crossed "
                   "(uniform exchange); gene = the chance each gene swaps (r and 1 - r "
                   f"then act alike); default {_default('crossover_reading')}")
    p.add_argument("--mutation-rate", type=float,
                   help=f"paper-moea: per-gene mutation rate (paper: 0.01 or 0.1; default "
                   f"{_default('mutation_rate')})")
    p.add_argument("--mutation-reading", choices=sorted(MUTATION_READINGS),
                   help="ep, paper-moea: additive = x + N(0, (sigma*range)^2); "
                   "multiplicative = x * N(1, sigma^2), the paper's 'multiplied by a "
                   f"mutation value'; default {_default('mutation_reading')}")
    p.add_argument("--sigma", type=float,
                   help="ep, paper-moea: Gaussian mutation step (additive: a fraction of "
                   f"each gene's range; default {_default('sigma')})")
    p.add_argument("--resolution", type=int,
                   help=f"mesh grid (default {_default('resolution')})")
    p.add_argument("--run", metavar="DIR", help="run folder (default runs/ALGO-DATE-sSEED)")
    p.add_argument("--resume", metavar="DIR", help="continue the run in DIR (or extend a "
                   "finished one with a larger --generations)")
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


#: Options a run is made of: given with --resume they would change the run.
_RUN_OPTIONS = ("objectives", "genome", "range", "pop", "seed", "resolution",
                "crossover_rate", "crossover_reading", "mutation_rate", "mutation_reading",
                "sigma")


def _given(args) -> dict:
    return {k: getattr(args, k) for k in _RUN_OPTIONS if getattr(args, k) is not None}


def run_evolve(args) -> int:
    """Run ``gielis evolve``: list objectives, start, resume or extend a run.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed flags.
    """
    if args.list_objectives:
        for name, o in known_objectives().items():
            print(f"{name:<28} {o.direction}")
        return 0
    try:
        return _evolve(args)
    except ConfigError as e:  # the library names the option; the user typed a flag
        raise ParameterError(f"{_flag(e.parameter, bool(args.resume))} {e.problem}") from None


def _evolve(args) -> int:
    if args.resume:
        given = _given(args)
        if given:
            raise ParameterError(f"{_flag(next(iter(given)))} cannot change on --resume: "
                                 "a resumed run keeps its options")
        run_dir = Path(args.resume)
        stored = read_run_config(run_dir)
        config = replace(stored, workers=args.workers or stored.workers,
                         generations=args.generations or stored.generations)
        config = RunConfig(**config.to_dict())  # checks workers and generations again
        print(f"Resuming {run_dir}" + (f" to {config.generations} generations"
                                       if config.generations != stored.generations else ""))
        result = run_evolution(config, run_dir, resume=True)
    else:
        kw = _given(args)
        if "objectives" in kw:
            resolve_objectives(kw["objectives"])  # one clear line now, not after start-up
            kw["objectives"] = tuple(s.strip() for s in kw["objectives"].split(",")
                                     if s.strip())
        config = RunConfig(algorithm=args.algorithm, generations=args.generations,
                           workers=args.workers, **kw)
        space(config.space_name)  # validate early
        run_dir = Path(args.run or f"runs/{args.algorithm}-{time.strftime('%Y%m%d-%H%M%S')}"
                       f"-s{config.seed}")
        if run_dir.exists() and any(run_dir.iterdir()):
            raise ConfigError("run_dir", f"{run_dir} already exists: continue it with "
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
        except Exception as e:  # noqa: BLE001 - a damaged run folder is listed, not fatal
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
    if c["algorithm"] in ("ep", "paper-moea"):
        cross = (f"crossover {c.get('crossover_reading', '?')} {c['crossover_rate']}, "
                 if c["algorithm"] == "paper-moea" else "")
        rate = c["mutation_rate"] if c["algorithm"] == "paper-moea" else 1.0
        print(f"  operators   {cross}mutation {c.get('mutation_reading', '?')} "
              f"rate {rate} sigma {c['sigma']}")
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
