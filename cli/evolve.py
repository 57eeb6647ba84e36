"""``gielis evolve``: the main job (``gielis runs`` and ``gielis show`` are in cli/runs.py)."""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from gielis.evolve.algorithms import ALGORITHMS  # the registry alone: no pymoo
from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import read_json
from gielis.shapes.locks import check_free

from .options import add_dask_option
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

#: What the operator options mean; which algorithms read each, and its default, come from
#: the algorithm registry (gielis.evolve.algorithms), as every default in --help does.
_OPERATOR_HELP = {
    "crossover_rate": ("crossover rate (paper: 0.5 or 0.9)", None),
    "crossover_reading": ("pair = the rate is the chance a pair is crossed (uniform "
                          "exchange); gene = the chance each gene swaps (r and 1 - r then "
                          "act alike); literal = a gene swaps when a draw is greater than "
                          "the rate (chance 1 - rate), as the sentence reads",
                          "pair|gene|literal"),
    "mutation_rate": ("per-gene mutation rate (paper: 0.01 or 0.1)", None),
    "mutation_reading": ("additive = x + N(0, (sigma*range)^2); multiplicative = x * "
                         "N(1, sigma^2), the paper's 'multiplied by a mutation value'; "
                         "literal = multiplicative with chance 1 - rate (the sentence's "
                         "'greater than the mutation rate')",
                         "additive|multiplicative|literal"),
    "sigma": ("Gaussian mutation step (additive: a fraction of each gene's range)", None),
}


def _per_algorithm(field: str) -> str:
    """``nsga2 40; ep 100; ...``: one registered default per algorithm."""
    def show(v):
        return ",".join(v) if isinstance(v, tuple) else str(v)
    return "; ".join(f"{n} {show(getattr(a, field))}" for n, a in ALGORITHMS.items())


def _operator_help(name: str) -> str:
    """``paper-moea: <meaning>; default 0.5; nsga2, ep refuse it``."""
    readers = {n: a.options[name] for n, a in ALGORITHMS.items() if name in a.options}
    defaults = ("; ".join(f"{n} {v}" for n, v in readers.items())
                if len(set(readers.values())) > 1 else next(iter(readers.values()), "none"))
    others = [n for n in ALGORITHMS if n not in readers]
    refused = f"; {', '.join(others)} refuse{'s' if len(others) == 1 else ''} it" \
        if others else ""
    return f"{', '.join(readers)}: {_OPERATOR_HELP[name][0]}; default {defaults}{refused}"

#: STL and 3MF files in best/ (gielis.evolve.export.BEST_FILES; a test keeps them equal,
#: and the parser does not import the exporter).
_BEST_FILES = 10

#: Options a run is made of: given with --resume they would change the run.
_RUN_OPTIONS = ("objectives", "genome", "range", "pop", "seed", "resolution",
                "crossover_rate", "crossover_reading", "mutation_rate", "mutation_reading",
                "sigma", "require", "seed_from", "near_distance")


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
    p.add_argument("--algorithm", default=next(iter(ALGORITHMS)), metavar="NAME",
                   help="; ".join(f"{n}: {a.summary}" for n, a in ALGORITHMS.items()))
    p.add_argument("--objectives", metavar="A,B,C", help="measures to optimize (default "
                   f"per algorithm: {_per_algorithm('objectives')})")
    p.add_argument("--genome", choices=("supershape", "donut"),
                   help="genome kind (default supershape)")
    p.add_argument("--range", help="number range: 0-20, 0-40, 0-60 (default), 0-120, 0-240")
    p.add_argument("--pop", type=int, help="population (ep: lambda; default per algorithm: "
                   f"{_per_algorithm('pop')})")
    p.add_argument("--generations", type=int, help="rounds of children after the initial "
                   f"population (default per algorithm: {_per_algorithm('generations')}); "
                   "with --resume, a larger number extends the run")
    p.add_argument("--seed", type=int, help="random seed (default 1)")
    add_dask_option(p)
    p.add_argument("--workers", type=int,
                   help=f"evaluation processes (default: all cores, {os.cpu_count()})")
    for name, (_, metavar) in _OPERATOR_HELP.items():
        p.add_argument(_flag(name), metavar=metavar, help=_operator_help(name),
                       type=None if metavar else float)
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
                   help="measure outputs every candidate must pass (>= 1), as constraints; "
                   "default for nsga2: print_ok (only shapes that pass the print checks at "
                   "the 60 mm print size), for ep and paper-moea none (as the papers ran); "
                   "'none' requires nothing")
    p.add_argument("--slicer", action="store_true",
                   help="slice the final set's STL files with PrusaSlicer (Debian's "
                   "prusa-slicer) as the print checks would print them; best/front.json "
                   "gets its verdict, print time and filament (slicer_* fields)")
    p.add_argument("--seed-from", metavar="FILE",
                   help="start from your own object: a fit written by 'gielis fit' (JSON), or "
                   "a mesh file to fit first (the fit is kept beside it as FILE.fit.json); "
                   "the first population lies around the fitted genes, and "
                   "distance_to_original / near_original become measures the run can use")
    p.add_argument("--near-distance", type=float, metavar="D",
                   help="with --seed-from: the bound of near_original, as an RMS radius "
                   "difference relative to the original's (default 0.1)")
    p.add_argument("--list-objectives", action="store_true",
                   help="list the measures usable as objectives and exit")
    p.set_defaults(func=run_evolve)


def _flag(name: str, resume: bool = False) -> str:
    """Return the flag that sets the library's option ``name`` (``crossover_rate``)."""
    if name == "run_dir":
        return "--resume" if resume else "--run"
    return "--" + name.replace("_", "-")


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
    if args.slicer:
        from gielis.filescore.slicer import find_slicer  # lazy: only with --slicer

        find_slicer()  # a missing slicer is one line before the run, not after it
        if args.best_files == 0:
            raise ParameterError("--slicer needs STL files of the final set: drop "
                                 "--best-files 0")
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
        if "seed_from" in kw:
            kw["seed_from"], fitted = _seed_from(kw["seed_from"])
            if fitted == "donut":
                kw.setdefault("genome", "donut")
            else:
                kw.setdefault("range", fitted)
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
            check_free(run_dir)  # a run going there: say so (exit 2)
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
    if args.slicer:
        _slice_final_set(Path(result.run_dir), config.workers)
    _print_result(result.run_dir)
    return 0


def _slice_final_set(run_dir: Path, workers: int) -> None:
    """Add PrusaSlicer's verdict, time and filament to each sliced shape of best/front.json."""
    from gielis.filescore.slicer import card_fields, card_text, slice_files  # lazy
    from gielis.shapes.jsonfile import write_json  # lazy, as above

    front = run_dir / "best" / "front.json"
    doc = read_json(front)
    todo = [m for m in doc if m.get("files", {}).get("stl")]
    print(f"Slicing {len(todo)} shapes of the final set with PrusaSlicer")
    results = slice_files([front.parent / m["files"]["stl"] for m in todo],
                          workers=max(1, int(workers or 1)))
    for m, r in zip(todo, results, strict=True):
        m["slicer"] = card_fields(r)
        said = card_text(m["slicer"]) or f"refused: {m['slicer']['slicer_message']}"
        print(f"  {m['files']['stl']}: {said}")
    write_json(front, doc, indent=1)


def _seed_from(path: str) -> tuple[str, str]:
    """Return the fit to seed a run from: a fit's JSON, or a mesh file fitted (kept beside it)."""
    from gielis.evolve.fit import Fit  # (scipy)

    src = Path(path)
    if not src.is_file():
        raise ParameterError(f"--seed-from {path}: no such file")
    if src.suffix.lower() == ".json":
        return str(src), Fit.read(src).range
    kept = src.with_name(src.name + ".fit.json")
    if kept.is_file() and kept.stat().st_mtime >= src.stat().st_mtime:
        print(f"Using the fit of {src} in {kept}")
        return str(kept), Fit.read(kept).range
    from gielis.shapes.jsonfile import write_json  # (numpy), as every import here

    from .fit import fit_file  # (scipy, trimesh)

    fit, _ = fit_file(src)
    write_json(kept, fit.to_dict(), indent=2)
    print(f"Fitted {src} (Chamfer {100 * fit.chamfer_relative:.2f} % of its diagonal) "
          f"into {kept}")
    return str(kept), fit.range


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
    summary = read_json(run_dir / "summary.json")
    print(f"Done: {summary['generations']} generations, {summary['evaluations']} evaluations, "
          f"{summary['invalid']} infeasible.")
    print_front(run_dir, summary["front"])
