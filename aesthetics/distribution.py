"""Distribution tests on a histogram: deviation from normality and normalized entropy.

References
----------
.. [1] Ross, B. J., Ralph, W., Zong, H. (2006). Evolutionary image synthesis using a model
   of aesthetics. IEEE Congress on Evolutionary Computation, 1087-1094.
.. [2] Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. Genetic Programming
   and Evolvable Machines 14(3), 339-367.
"""

from __future__ import annotations

import numpy as np
from scipy.special import ndtr

from ._checks import check_probabilities

__all__ = ["dfn", "normalized_entropy", "rank_slope"]


def dfn(counts: np.ndarray, edges: np.ndarray, *, mean: float | None = None,
        sd: float | None = None) -> float:
    """Deviation from normality: KL divergence of a histogram from its fitted normal.

    The normal has the given ``mean`` and ``sd`` (those of the raw values, when the caller
    has them), else the histogram's own (bin centres weighted by the counts); its
    probability in each bin comes from the normal CDF at the bin edges, renormalised over
    the histogram's range. DFN = Σ p_i log(p_i / q_i) in nats, summed over the non-empty
    bins [1]_ (Ross et al. scale it by 1000; we do not). A histogram's own standard
    deviation is floored at a bin width / √12 (a uniform spread within one bin), so a
    histogram that sits in one bin gives a finite value; that value is small only when the
    bins are wide against the spread, so a caller whose values may all be equal should
    scale the bins to the data and pass ``sd`` (as :mod:`gielis.aesthetics.histograms`
    does: a point mass then scores 2.55).

    Parameters
    ----------
    counts : (B,) array_like
        Bin counts or weights, non-negative.
    edges : (B + 1,) array_like
        Increasing bin edges.
    mean, sd : float, optional
        The fitted normal's parameters (keyword); ``sd > 0``.

    Returns
    -------
    float
        ``>= 0``; 0 for a histogram shaped like a normal; lower is closer to the bell curve
        that Ross et al. found in aesthetically rated images.

    Examples
    --------
    >>> import numpy as np
    >>> edges = np.linspace(-4, 4, 33)
    >>> bell = np.histogram(np.random.default_rng(0).normal(size=20000), edges)[0]
    >>> flat = np.ones(32)
    >>> dfn(bell, edges) < dfn(flat, edges)
    True
    """
    p = check_probabilities(counts)
    edges = np.asarray(edges, dtype=np.float64)
    if edges.shape != (p.size + 1,) or np.any(np.diff(edges) <= 0):
        raise ValueError(f"edges must be {p.size + 1} increasing values, got shape "
                         f"{edges.shape}")
    centres = 0.5 * (edges[1:] + edges[:-1])
    mu = float(p @ centres) if mean is None else float(mean)
    if sd is None:
        sd = float(np.sqrt(p @ (centres - mu) ** 2))
        sd = max(sd, float(np.min(np.diff(edges))) / np.sqrt(12.0))
    elif not sd > 0:
        raise ValueError(f"sd must be > 0, got {sd}")
    q = np.diff(ndtr((edges - mu) / sd))
    q = q / q.sum()
    nz = p > 0
    q = np.maximum(q[nz], 1e-300)
    return float(max(0.0, np.sum(p[nz] * np.log(p[nz] / q))))


def normalized_entropy(counts: np.ndarray) -> float:
    """Shannon entropy of a histogram divided by its maximum, log(B).

    Parameters
    ----------
    counts : (B,) array_like
        Bin counts or weights, non-negative, B >= 2.

    Returns
    -------
    float
        In [0, 1]: 0 when everything falls in one bin, 1 for a flat histogram [2]_.

    Examples
    --------
    >>> import numpy as np
    >>> normalized_entropy(np.ones(10)) > normalized_entropy(np.r_[10, np.zeros(9)])
    True
    """
    p = check_probabilities(counts)
    if p.size < 2:
        raise ValueError(f"entropy needs at least 2 bins, got {p.size}")
    nz = p[p > 0]
    return float(min(1.0, max(0.0, -np.sum(nz * np.log(nz)) / np.log(p.size))))


def rank_slope(counts: np.ndarray) -> float:
    """Count-weighted least-squares slope of log count against log rank, non-empty bins.

    The bins sorted by count, largest first (a rank-frequency plot); -1 for counts that
    fall off as 1/rank (1/f, Zipf), 0 for a flat histogram. Each bin weighs by its count,
    so the sparsely filled tail (a few stray values) does not set the slope. Fewer than 3
    non-empty bins give 0 (no slope to fit).

    Parameters
    ----------
    counts : (B,) array_like
        Bin counts or weights, non-negative.

    Returns
    -------
    float
        ``<= 0``.

    Examples
    --------
    >>> import numpy as np
    >>> round(rank_slope(1.0 / np.arange(1, 30)), 6)
    -1.0
    """
    p = check_probabilities(counts)
    nz = np.sort(p[p > 0])[::-1]
    if nz.size < 3:
        return 0.0
    x = np.log(np.arange(1, nz.size + 1))
    y = np.log(nz)
    x = x - (nz @ x)  # nz sums to 1: weighted means
    return float(min(0.0, (nz * x) @ (y - nz @ y) / ((nz * x) @ x)))
