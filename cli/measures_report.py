"""The analysis behind ``gielis measures --report``: spreads, saturation, rank correlations.

Kept apart from :mod:`gielis.cli.measures` so that building the ``gielis`` parser imports
no numpy; this module loads only when a report runs.
"""

from __future__ import annotations

import math
import time

import numpy as np

from gielis.shapes.errors import InvalidShape
from gielis.shapes.spaces import space as make_space

__all__ = ["spread", "saturated", "correlated_pairs", "report", "SATURATION", "STATS"]

#: A middle-50 % spread under this fraction of the range flags an output as saturated.
SATURATION = 0.05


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
        return {"n": 0, **{k: math.nan for k in STATS}}
    q = np.percentile(v, [5, 25, 50, 75, 95])
    return {"n": int(v.size), "min": float(v.min()),
            **{k: float(x) for k, x in zip(STATS[1:-1], q, strict=True)},
            "max": float(v.max())}


STATS = ("min", "p5", "p25", "median", "p75", "p95", "max")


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
    from gielis.evolve.evaluate import GenomeEvaluator  # heavy: pools and the renderer

    groups, pooled = [], {}
    plan = [("supershape", r) for r in ranges if "supershape" in kinds]
    plan += [("donut", "donut")] if "donut" in kinds else []
    for kind, rng_name in plan:
        sp = make_space(rng_name)
        genomes = _sample(sp, n, np.random.default_rng(seed))
        t = time.perf_counter()
        with GenomeEvaluator(sp, tuple(measures), workers=workers) as ev:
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


