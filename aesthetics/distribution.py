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

__all__ = ["dfn", "normalized_entropy"]


def dfn(counts: np.ndarray, edges: np.ndarray) -> float:
    """Deviation from normality: KL divergence of a histogram from its fitted normal.

    The normal has the histogram's own mean and standard deviation (bin centres weighted by
    the counts); its probability in each bin comes from the normal CDF at the bin edges,
    renormalised over the histogram's range. DFN = Σ p_i log(p_i / q_i) in nats, summed over
    the non-empty bins [1]_ (Ross et al. scale it by 1000; we do not). The standard deviation
    is floored at a bin width / √12 (a uniform spread within one bin), so a histogram that
    sits in one bin gives a finite value.

    Parameters
    ----------
    counts : (B,) array_like
        Bin counts or weights, non-negative.
    edges : (B + 1,) array_like
        Increasing bin edges.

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
    mu = float(p @ centres)
    sd = float(np.sqrt(p @ (centres - mu) ** 2))
    sd = max(sd, float(np.min(np.diff(edges))) / np.sqrt(12.0))
    q = np.diff(ndtr((edges - mu) / sd))
    q = q / q.sum()
    nz = p > 0
    q = np.maximum(q[nz], 1e-300)
    return float(max(0.0, np.sum(p[nz] * np.log(p[nz] / q))))


def normalized_entropy(counts: np.ndarray) -> float:
    """Shannon entropy of a histogram divided by its maximum, log(B).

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
