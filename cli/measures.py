"""``gielis measures``: the registered measures, and how well each tells genomes apart.

``gielis measures`` lists the registry: each measure, its outputs, direction, range, needs
and the first line of its docstring. ``gielis measures --report`` scores seeded random
genomes of each range (and the donut) with the default measures and prints, per genome
kind and range, each output's spread (percentiles over the genomes, flagged when it is
saturated: its middle half spans under 5 % of its range, or nothing at all) and the
pairs of outputs whose Spearman rank correlation is at least ``--rho`` in size (two such
objectives rank genomes nearly the same way). It is the evidence the default NSGA-II
objectives were chosen from (README, benchmarks/RESULTS.md).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np
from gielis.shapes.atomic import atomic_write
from gielis.shapes.errors import InvalidShape, ParameterError
from gielis.shapes.spaces import space as make_space

__all__ = ["add_parser", "run", "spread", "saturated", "correlated_pairs", "report"]

_EXAMPLES = """examples:
  gielis measures                      # the registry: names, directions, what each means
  gielis measures --report             # spread and rank correlation over random genomes
  gielis measures --report --n 60 --ranges 0-20,0-240 --json report.json
  gielis measures --report --kinds donut --workers 2
"""

#: A middle-50 % spread under this fraction of the range flags an output as saturated.
SATURATION = 0.05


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


def spread(values: np.ndarray) -> dict[str, float]:
    """Percentiles of the finite ``values``: min, p5, p25, median, p75, p95, max, count.

    Parameters
    ----------
    values : array_like
        One output over many genomes (NaN where it did not apply).

    Returns
    -------
    dict
        ``n`` and ``min``, ``p5``, ``p25``, ``median``, ``p75``, ``p95``, ``max`` (NaN
        when none is finite).
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if not v.size:
        return {"n": 0, **{k: math.nan for k in _STATS}}
    q = np.percentile(v, [5, 25, 50, 75, 95])
    return {"n": int(v.size), "min": float(v.min()),
            **{k: float(x) for k, x in zip(_STATS[1:-1], q, strict=True)},
            "max": float(v.max())}


_STATS = ("min", "p5", "p25", "median", "p75", "p95", "max")


def saturated(s: dict[str, float], value_range: tuple[float, float]) -> str:
    """Why an output cannot tell genomes apart, or ``""`` when it can.

    Parameters
    ----------
    s : dict
        A :func:`spread` result.
    value_range : (float, float)
        The measure's registered range. For an unbounded one the middle half is compared
        with the size of its ends instead (``max(|p25|, |p75|)``), so outliers do not
        make a spread look small.

    Returns
    -------
    str
        ``"constant"``, ``"saturated"`` (the middle half spans under 5 % of the range),
        ``"no values"`` or ``""``.

    Examples
    --------
    >>> saturated(spread([0.97, 0.98, 0.99, 0.99, 1.0]), (0.0, 1.0))
    'saturated'
    >>> saturated(spread([0.1, 0.5, 0.9]), (0.0, 1.0))
    ''
    """
    if s["n"] == 0:
        return "no values"
    if s["max"] == s["min"]:
        return "constant"
    lo, hi = value_range
    width = hi - lo if math.isfinite(lo) and math.isfinite(hi) else max(abs(s["p25"]),
                                                                        abs(s["p75"]))
    if width > 0 and (s["p75"] - s["p25"]) < SATURATION * width:
        return "saturated"
    return ""


def correlated_pairs(table: dict[str, np.ndarray], threshold: float
                     ) -> list[tuple[str, str, float]]:
    """Pairs of outputs whose Spearman ρ over the genomes is at least ``threshold`` in size.

    Parameters
    ----------
    table : dict
        Output name -> values over the same genomes (NaN where not applicable; a pair
        uses the genomes where both are finite, and needs at least 5).
    threshold : float
        The |ρ| to report from.

    Returns
    -------
    list of (str, str, float)
        ``(a, b, rho)``, largest |ρ| first.

    Examples
    --------
    >>> x = np.arange(10.0)
    >>> correlated_pairs({"a": x, "b": -x ** 3, "c": np.sin(x)}, 0.9)
    [('a', 'b', -1.0)]
    """
    from scipy.stats import spearmanr  # heavy, only for the report

    names = [k for k, v in table.items() if np.nanstd(np.asarray(v, float)) > 0]
    out = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            x, y = np.asarray(table[a], float), np.asarray(table[b], float)
            ok = np.isfinite(x) & np.isfinite(y)
            if ok.sum() < 5 or np.ptp(x[ok]) == 0 or np.ptp(y[ok]) == 0:
                continue
            rho = float(spearmanr(x[ok], y[ok]).statistic)
            if abs(rho) >= threshold:
                out.append((a, b, round(rho, 4)))
    return sorted(out, key=lambda t: -abs(t[2]))


def _sample(space, n: int, rng) -> list[dict]:
    """``n`` random genomes of ``space`` that make a valid shape."""
    out, tries = [], 0
    while len(out) < n and tries < 50 * n:
        tries += 1
        g = space.sample(rng)
        try:
            shape = space.shape(g)
            shape.mesh() if space.kind == "donut" else shape.mesh(16)
        except InvalidShape:
            continue
        out.append(g)
    return out


def report(kinds, ranges, n: int, measures, *, seed: int = 0, workers: int = 1,
           rho: float = 0.9, progress=None) -> dict:
    """Score random genomes per kind and range; each output's spread and correlated pairs.

    Parameters
    ----------
    kinds : iterable of str
        ``"supershape"`` and/or ``"donut"``.
    ranges : iterable of str
        Supershape ranges (``0-20`` ...); the donut has one space.
    n : int
        Valid genomes per range.
    measures : iterable of str
        Registry names.
    seed : int
        Seed of the genome samples (one generator per range).
    workers : int
        Evaluation processes.
    rho : float
        The |ρ| from which pairs are reported.
    progress : callable, optional
        ``progress(text)`` after each group.

    Returns
    -------
    dict
        ``{"groups": [{"kind", "range", "n", "outputs": {name: spread + "flag"},
        "pairs": [[a, b, rho], ...]}, ...]}``; the last supershape group (``range``
        ``"all"``) pools every range.
    """
    import gielis.aesthetics as aesthetics  # heavy: the measures load OpenCV
    from gielis.evolve.evaluate import Evaluator  # heavy: pools and the renderer

    groups, pooled = [], {}
    plan = [("supershape", r) for r in ranges if "supershape" in kinds]
    plan += [("donut", "donut")] if "donut" in kinds else []
    for kind, rng_name in plan:
        sp = make_space(rng_name)
        genomes = _sample(sp, n, np.random.default_rng(seed))
        t = time.perf_counter()
        with Evaluator(sp, tuple(measures), workers=workers) as ev:
            evals = [e for e in ev.evaluate(genomes) if e.valid]
        table: dict[str, list] = {}
        for e in evals:
            for k, v in e.measures.items():
                table.setdefault(k, []).append(v)
        groups.append(_group(kind, rng_name, len(evals), table, aesthetics, rho))
        if kind == "supershape":
            for k, v in table.items():
                pooled.setdefault(k, []).extend(v)
        if progress:
            progress(f"{kind} {rng_name}: {len(evals)} genomes in "
                     f"{time.perf_counter() - t:.0f} s")
    if pooled and len(ranges) > 1:
        groups.append(_group("supershape", "all", len(next(iter(pooled.values()))), pooled,
                             aesthetics, rho))
    return {"measures": list(measures), "seed": seed, "n_per_range": n, "rho": rho,
            "groups": groups}


def _group(kind, rng_name, n, table, aesthetics, rho) -> dict:
    outs = {}
    for k, v in table.items():
        s = spread(v)
        s["flag"] = saturated(s, aesthetics.get(k).range)
        outs[k] = s
    arrays = {k: np.asarray(v, float) for k, v in table.items()}
    return {"kind": kind, "range": rng_name, "n": n, "outputs": outs,
            "pairs": [list(p) for p in correlated_pairs(arrays, rho)]}


def _print_report(rep: dict, out) -> None:
    for g in rep["groups"]:
        print(f"\n## {g['kind']} {g['range']}: {g['n']} genomes", file=out)
        print(f"{'output':<24}" + "".join(f"{c:>10}" for c in _STATS) + "  flag", file=out)
        for k, s in g["outputs"].items():
            cells = "".join(f"{s[c]:>10.4g}" for c in _STATS)
            print(f"{k:<24}{cells}  {s['flag']}", file=out)
        print(f"pairs with |Spearman rho| >= {rep['rho']:g}:", file=out)
        for a, b, r in g["pairs"] or [["(none)", "", math.nan]]:
            print(f"  {a:<26} {b:<26} {r:+.3f}" if b else f"  {a}", file=out)


def _list(out) -> None:
    import gielis.aesthetics as aesthetics  # heavy: the measures load OpenCV

    for name, m in aesthetics.measures().items():
        tag = " [default]" if m.default else ""
        lo, hi = m.range
        print(f"{name}{tag}  ({m.direction}, range [{lo:g}, {hi:g}], needs "
              f"{'+'.join(m.needs)})", file=out)
        print(f"    {m.summary}", file=out)
        if m.outputs != (name,):
            print(f"    outputs: {', '.join(m.outputs)}", file=out)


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
    import gielis.aesthetics as aesthetics  # heavy: the measures load OpenCV

    if not args.report:
        _list(sys.stdout)
        return 0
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
    rep = report(kinds, ranges, args.n, names, seed=args.seed, workers=args.workers,
                 rho=args.rho, progress=lambda s: print(s, file=sys.stderr, flush=True))
    _print_report(rep, sys.stdout)
    if args.json:
        atomic_write(args.json, json.dumps(rep, indent=1, allow_nan=True))
    return 0
