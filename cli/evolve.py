"""``gielis evolve``: the main job (``gielis runs`` and ``gielis show`` are in cli/runs.py)."""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from gielis.shapes.errors import ParameterError

from .options import add_dask_option
from .options import flag_for as _flag
from .runs import print_front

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

#: What --help says; the values themselves live in gielis.evolve.config (RunConfig and
#: ALGORITHM_DEFAULTS, which import pymoo), and a test keeps the two in step. The options
#: are checked by RunConfig when the command runs, so that building the parser stays instant.
_ALGORITHM_HELP = "nsga2 (default), ep (paper 001), paper-moea (paper 000, exp. 2)"
_DEFAULTS_HELP = {
    "objectives": "nsga2 view_complexity,intricacy,fitness_eq5_p001; ep fitness_eq5_p001; "
                  "paper-moea formula_symmetry,radius_differential",
    "pop": "nsga2 40; ep 100; paper-moea 100",
    "generations": "nsga2 25; ep 10; paper-moea 200",
}

#: STL and 3MF files in best/ (gielis.evolve.export.BEST_FILES; a test keeps them equal,
#: and the parser does not import the exporter).
_BEST_FILES = 10

#: Options a run is made of: given with --resume they would change the run.
_RUN_OPTIONS = ("objectives", "genome", "range", "pop", "seed", "resolution",
                "crossover_rate", "crossover_reading", "mutation_rate", "mutation_reading",
                "sigma", "require")


def add_parser(sub) -> None:
    """Add ``evolve`` to the ``gielis`` subcommands.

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
    p.add_argument("--algorithm", default="nsga2", metavar="NAME", help=_ALGORITHM_HELP)
    p.add_argument("--objectives", metavar="A,B,C", help="measures to optimize (default "
                   f"per algorithm: {_DEFAULTS_HELP['objectives']})")
    p.add_argument("--genome", choices=("supershape", "donut"),
                   help="genome kind (default supershape)")
    p.add_argument("--range", help="number range: 0-20, 0-40, 0-60 (default), 0-120, 0-240")
    p.add_argument("--pop", type=int, help="population (ep: lambda; default per algorithm: "
                   f"{_DEFAULTS_HELP['pop']})")
    p.add_argument("--generations", type=int, help="rounds of children after the initial "
                   f"population (default per algorithm: {_DEFAULTS_HELP['generations']}); "
                   "with --resume, a larger number extends the run")
    p.add_argument("--seed", type=int, help="random seed (default 1)")
    add_dask_option(p)
    p.add_argument("--workers", type=int,
                   help=f"evaluation processes (default: all cores, {os.cpu_count()})")
    p.add_argument("--crossover-rate", type=float,
                   help="paper-moea: crossover rate (paper: 0.5 or 0.9; default 0.5)")
    p.add_argument("--crossover-reading", metavar="pair|gene",
                   help="paper-moea: pair = the rate is the chance a pair is crossed "
                   "(uniform exchange); gene = the chance each gene swaps (r and 1 - r then "
                   "act alike); default pair")
    p.add_argument("--mutation-rate", type=float,
                   help="paper-moea: per-gene mutation rate (paper: 0.01 or 0.1; default 0.1)")
    p.add_argument("--mutation-reading", metavar="additive|multiplicative",
                   help="ep, paper-moea: additive = x + N(0, (sigma*range)^2); "
                   "multiplicative = x * N(1, sigma^2), the paper's 'multiplied by a "
                   "mutation value'; default additive")
    p.add_argument("--sigma", type=float,
                   help="ep, paper-moea: Gaussian mutation step (additive: a fraction of "
                   "each gene's range; default 0.1)")
    p.add_argument("--resolution", type=int,
                   help="mesh grid N x N; default 0: per genome, from its m and exponents")
    p.add_argument("--run", metavar="DIR", help="run folder (default runs/ALGO-DATE-sSEED)")
    p.add_argument("--resume", metavar="DIR", help="continue the run in DIR (or extend a "
                   "finished one with a larger --generations)")
    p.add_argument("--best-files", type=int, default=_BEST_FILES, metavar="N",
                   help="STL and 3MF files in RUN/best for the first N of the final set, "
                   f"best first (default {_BEST_FILES}); every shape of it gets a picture and its "
                   "genome and command in best/front.json")
    p.add_argument("--require", metavar="A,B",
                   help="measure outputs every candidate must pass (>= 1), as constraints: "
                   "e.g. print_ok keeps only shapes that pass the print checks at the "
                   "60 mm print size")
    p.add_argument("--list-objectives", action="store_true",
                   help="list the measures usable as objectives and exit")
    p.set_defaults(func=run_evolve)


def _given(args) -> dict:
    return {k: getattr(args, k) for k in _RUN_OPTIONS if getattr(args, k) is not None}


def run_evolve(args) -> int:
    """Run ``gielis evolve``: list objectives, start, resume or extend a run.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed flags.
    """
    # pymoo and the measures load here, not when the parser is built (gielis --help):
    from gielis.evolve.config import ConfigError  # (imports pymoo)
    from gielis.evolve.objectives import known_objectives  # (imports the measures)

    if args.list_objectives:
        _list_objectives(known_objectives())
        return 0
    if args.best_files < 0:
        raise ParameterError(f"--best-files {args.best_files} must be 0 or more")
    try:
        return _evolve(args)
    except ConfigError as e:  # the library names the option; the user typed a flag
        raise ParameterError(f"{_flag(e.parameter, bool(args.resume))} {e.problem}") from None


def _evolve(args) -> int:
    # Loaded with pymoo when the command runs, not to build the parser (see run_evolve):
    if any(str(o).startswith("taste:") for o in (args.objectives or "").split(",")):
        # a taste learned in an interactive run: gielis.interactive registers that kind
        import gielis.interactive  # noqa: F401
    from gielis.evolve.config import ConfigError, RunConfig  # (imports pymoo)
    from gielis.evolve.objectives import resolve_objectives  # (imports the measures)
    from gielis.evolve.runner import read_run_config, run_evolution  # (pymoo)
    from gielis.shapes.spaces import space  # (numpy)

    if args.resume:
        given = _given(args)
        if given:
            raise ParameterError(f"{_flag(next(iter(given)))} cannot change on --resume: "
                                 "a resumed run keeps its options")
        run_dir = Path(args.resume)
        stored = read_run_config(run_dir)
        config = RunConfig(**{**stored.to_dict(), "workers": args.workers or stored.workers,
                              "generations": args.generations or stored.generations})
        print(f"Resuming {run_dir}" + (f" to {config.generations} generations"
                                       if config.generations != stored.generations else ""))
        result = run_evolution(config, run_dir, resume=True, best_files=args.best_files)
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
            result = run_evolution(config, run_dir, best_files=args.best_files)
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
