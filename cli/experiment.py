"""``gielis experiment``: rerun the papers' experiments and write their reports."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from gielis.shapes.errors import ParameterError

from .options import add_dask_option

__all__ = ["add_parser", "run", "EXPERIMENTS"]

#: Experiment name -> what it answers (the help text).
EXPERIMENTS = {
    "range-sweep": "paper 001: (1 + 100) EP on eq. 5 in the ranges 0-20 ... 0-240, under "
                   "both readings of the units; diversity, spikiness, printability measured",
    "single-objective": "paper 000 experiment 1: EP on eq. 2 and eq. 3, final shapes "
                        "exported as STL/3MF with their print verdict",
    "moea-settings": "paper 000 experiment 2: crossover 50/90 % x mutation 1/10 %; who "
                     "feeds the merged Pareto front; hypervolume per generation",
    "unit-scale": "paper 001's units: coordinates x k before V̄ is taken, k swept; the EP's "
                  "m1 + m2 per range, the tables' percentiles, paper 000 experiment 1's "
                  "upper region, which k reproduces the tables",
    "print-outcomes": "paper 001: the 7 shapes whose print outcome the paper states, beside "
                      "gielis's print checks at 60 mm",
    "interactive-sim": "paper 000 experiment 3: interactive evolution of the donut with a "
                       "measure as the person (faces, view_complexity), with and without "
                       "--assist; the rating over generations, faces, the learned taste",
}

_EXAMPLES = """examples:
  gielis experiment range-sweep                      # the paper's size, all cores
  gielis experiment moea-settings --seeds 10 --out results/moea
  gielis experiment single-objective --quick         # a small version, seconds
  gielis experiment interactive-sim --workers 2      # paper 000 exp. 3, simulated persons

Each writes OUT/report.md, OUT/gallery.html and keeps every run in OUT/runs/: run the
same command again after a kill and it continues; finished runs are never redone.
"""


def add_parser(sub) -> None:
    """Register ``gielis experiment`` with the top-level parser.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``gielis`` command's subparsers.
    """
    p = sub.add_parser("experiment", help="rerun the papers' experiments, with reports",
                       description="Rerun an experiment of the papers with its stated "
                       "settings and write a report that sets the paper's results beside "
                       "ours, measured.\n\n" + "\n".join(f"  {k}: {v}"
                                                         for k, v in EXPERIMENTS.items()),
                       epilog=_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("name", choices=tuple(EXPERIMENTS), help="the experiment")
    p.add_argument("--out", type=Path, help="experiment folder (default experiments-out/NAME)")
    p.add_argument("--quick", action="store_true",
                   help="a small version (1-2 seeds, 2-3 generations, few children): for tests")
    p.add_argument("--seeds", type=int,
                   help="runs per setting (default 5; --quick 2, interactive-sim 1)")
    p.add_argument("--crossover-reading", choices=("pair", "gene", "literal"),
                   help="moea-settings: how the crossover rate is read (default pair; "
                        "gielis.evolve.crossover quotes each reading's sentence)")
    p.add_argument("--mutation-reading", choices=("additive", "multiplicative", "literal"),
                   help="moea-settings: how the mutation rate and step are read (default "
                        "additive; gielis.evolve.mutation quotes each reading's sentence)")
    p.add_argument("--faces", choices=("min", "max"),
                   help="interactive-sim: the faces objective's direction (default min; paper "
                        "000 does not say which way it points)")
    add_dask_option(p)
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help=f"runs at once, one per process (default: all cores, {os.cpu_count()})")
    p.set_defaults(func=run)


def run(args) -> int:
    """Run the experiment ``args.name``; print where its report is.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    # the experiments load pymoo, trimesh and matplotlib: only when one is run
    import gielis.papers as ex

    if args.seeds is not None and args.seeds < 1:
        raise ParameterError(f"--seeds {args.seeds} is out of range: a whole number >= 1")
    if args.workers < 1:
        raise ParameterError(f"--workers {args.workers} is out of range: a whole number >= 1")
    out = args.out or Path("experiments-out") / args.name
    kinds = {"range-sweep": (ex.SweepSettings, ex.run_range_sweep),
             "single-objective": (ex.SingleSettings, ex.run_single_objective),
             "moea-settings": (ex.MoeaSettings, ex.run_moea_settings),
             "interactive-sim": (ex.InteractiveSettings, ex.run_interactive_sim),
             "unit-scale": (ex.UnitScaleSettings, ex.run_unit_scale)}
    if args.name == "print-outcomes":  # no settings: the paper's seven shapes
        report = ex.run_print_outcomes(out, say=lambda s: print(
            f"gielis experiment {args.name}: {s}", file=sys.stderr, flush=True))
        print(report)
        return 0
    settings_cls, runner = kinds[args.name]
    owner = {"crossover_reading": "moea-settings", "mutation_reading": "moea-settings",
             "faces": "interactive-sim"}
    readings = {k: v for k in owner if (v := getattr(args, k, None)) is not None}
    for k in readings:
        if owner[k] != args.name:
            raise ParameterError(f"--{k.replace('_', '-')} is an option of {owner[k]} only, "
                                 f"not of {args.name}")
    if args.quick:
        settings = settings_cls.quick(args.seeds, **readings)
    else:
        settings = settings_cls(**({"seeds": args.seeds} if args.seeds else {}), **readings)
    t0 = time.perf_counter()
    report = runner(out, settings=settings, workers=args.workers,
                    say=lambda s: print(f"gielis experiment {args.name}: {s}", file=sys.stderr,
                                        flush=True))
    print(f"{report}  ({time.perf_counter() - t0:.0f} s; gallery: {Path(out) / 'gallery.html'})")
    return 0
