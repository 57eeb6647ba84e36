"""``gielis measures``: the registered measures, and how well each tells genomes apart.

``gielis measures`` lists the registry: each measure, its outputs, direction, range, needs
and the first line of its docstring (kept in the user's cache folder while the measures'
code is unchanged, :mod:`gielis.cli.listing_cache`, so that it answers as fast as
``--help``). ``gielis measures --report`` scores seeded random genomes of each range (and
the donut) with the default measures and prints, per genome kind and range, each output's
spread (percentiles over the genomes, flagged when it is saturated: its middle half spans
under 5 % of its range, or nothing at all) and the pairs of outputs whose Spearman rank
correlation is at least ``--rho`` in size (two such objectives rank genomes nearly the
same way). It is the evidence the default NSGA-II objectives were chosen from (README,
benchmarks/RESULTS.md).
"""

from __future__ import annotations

import argparse
import math
import sys

from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import write_json

from .listing_cache import cached_text

__all__ = ["add_parser", "run"]

_EXAMPLES = """examples:
  gielis measures                      # the registry: names, directions, what each means
  gielis measures --report             # spread and rank correlation over random genomes
  gielis measures --report --n 60 --ranges 0-20,0-240 --json report.json
  gielis measures --report --kinds donut --workers 2
"""

def add_parser(sub) -> None:
    """Register ``gielis measures``.

    Parameters
    ----------
    sub : argparse subparsers
        The ``gielis`` command's subparsers.
    """
    p = sub.add_parser(
        "measures", help="list the measures; --report: how well each discriminates",
        description="List the registered measures, or (--report) score random genomes "
        "and print each measure's spread and the rank correlation between measures.",
        epilog=_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--report", action="store_true",
                   help="score random genomes and print spreads and rank correlations")
    p.add_argument("--n", type=int, default=40, metavar="N",
                   help="valid random genomes per range (default 40)")
    p.add_argument("--ranges", default="0-20,0-40,0-60,0-120,0-240", metavar="R,R",
                   help="paper 001 ranges for the supershape (default all five)")
    p.add_argument("--kinds", default="supershape,donut", metavar="K,K",
                   help="genome kinds: supershape, donut (default both)")
    p.add_argument("--measures", metavar="A,B", help="measures (default: the default set)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--rho", type=float, default=0.9,
                   help="print pairs with |Spearman rho| at least this (default 0.9)")
    p.add_argument("-j", "--workers", type=int, default=1, metavar="N",
                   help="worker processes (default 1)")
    p.add_argument("--json", metavar="FILE", help="also write the report as JSON")
    p.set_defaults(func=run)


def _print_report(rep: dict, out) -> None:
    from .measures_report import STATS  # numpy: only when a report runs

    for g in rep["groups"]:
        print(f"\n## {g['kind']} {g['range']}: {g['n']} genomes", file=out)
        print(f"{'output':<24}" + "".join(f"{c:>10}" for c in STATS) + "  flag", file=out)
        for k, s in g["outputs"].items():
            cells = "".join(f"{s[c]:>10.4g}" for c in STATS)
            print(f"{k:<24}{cells}  {s['flag']}", file=out)
        print(f"pairs with |Spearman rho| >= {rep['rho']:g}:", file=out)
        for a, b, r in g["pairs"] or [["(none)", "", math.nan]]:
            print(f"  {a:<26} {b:<26} {r:+.3f}" if b else f"  {a}", file=out)


def _listing() -> tuple[str, list[str]]:
    """Return the registry as text, and the modules it was read from."""
    import gielis.aesthetics as aesthetics  # heavy: the measures load OpenCV

    lines = []
    for name, m in aesthetics.measures().items():
        tag = " [default]" if m.default else ""
        lo, hi = m.range
        lines.append(f"{name}{tag}  ({m.direction}, range [{lo:g}, {hi:g}], needs "
                     f"{'+'.join(m.needs)})")
        lines.append(f"    {m.summary}")
        if m.outputs != (name,):
            lines.append(f"    outputs: {', '.join(m.outputs)}")
    modules = {m.func.__module__ for m in aesthetics.measures().values()}
    return "\n".join(lines) + "\n", sorted(modules | {aesthetics.__name__, __name__})


def run(args) -> int:
    """Run ``gielis measures`` (see the module docstring).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    int
        The exit status: 0.
    """
    if not args.report:
        # from the cache while the measures' code is unchanged: a list, not seconds of imports
        sys.stdout.write(cached_text("measures", _listing))
        return 0
    import gielis.aesthetics as aesthetics  # heavy: the measures load OpenCV

    kinds = [k.strip() for k in args.kinds.split(",") if k.strip()]
    bad = [k for k in kinds if k not in ("supershape", "donut")]
    if bad or not kinds:
        raise ParameterError(f"--kinds {args.kinds!r}: use supershape and/or donut")
    if args.n < 5:
        raise ParameterError(f"--n {args.n} is too small: rank correlations need >= 5")
    ranges = [r.strip() for r in args.ranges.split(",") if r.strip()]
    names = ([m.strip() for m in args.measures.split(",") if m.strip()]
             if args.measures else list(aesthetics.DEFAULT))
    for m in names:
        try:
            aesthetics.get(m)
        except ValueError as e:
            raise ParameterError(str(e)) from None
    from .measures_report import report  # numpy and the measures: only for a report

    rep = report(kinds, ranges, args.n, names, seed=args.seed, workers=args.workers,
                 rho=args.rho, progress=lambda s: print(s, file=sys.stderr, flush=True))
    _print_report(rep, sys.stdout)
    if args.json:
        write_json(args.json, rep, indent=1)
    return 0
