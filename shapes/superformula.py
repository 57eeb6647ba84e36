"""The Gielis superformula, vectorized and evaluated in log space."""

from __future__ import annotations

import numpy as np

__all__ = ["superformula", "log_superformula"]


def _log_abs_pow(x: np.ndarray, n) -> np.ndarray:
    """log(|x| ** n) with 0 ** 0 = 1 and 0 ** n = 0 for n > 0, without overflow.

    ``n`` may be an array broadcasting against ``x`` (many genomes at once).
    """
    ax = np.abs(x)
    if np.ndim(n) == 0 and n == 0:
        return np.zeros_like(ax)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = n * np.log(ax)
    if np.ndim(n) == 0:
        return out
    return np.where(np.broadcast_to(n, out.shape) == 0, 0.0, out)


def log_superformula(theta, m: float, n1: float, n2: float, n3: float, a: float = 1.0,
                     b: float = 1.0) -> np.ndarray:
    """Natural log of the superformula radius; see :func:`superformula`.

    The genes may be arrays that broadcast against ``theta`` (one row per genome).
    Working in log space keeps ``|cos|^n2 + |sin|^n3`` from overflowing or underflowing
    for the large exponents of paper 001's ``0-240`` range; only the final radius can be
    out of range, and that is the caller's to judge.
    """
    if np.any(np.asarray(n1) == 0):
        raise ValueError(f"n1={n1} makes the superformula undefined (exponent -1/n1)")
    theta = np.asarray(theta, dtype=np.float64)
    t = m * theta / 4.0
    lc = _log_abs_pow(np.cos(t) / a, n2)
    ls = _log_abs_pow(np.sin(t) / b, n3)
    with np.errstate(invalid="ignore", divide="ignore"):
        return -np.logaddexp(lc, ls) / n1


def superformula(theta, m: float, n1: float, n2: float, n3: float, a: float = 1.0,
                 b: float = 1.0) -> np.ndarray:
    """Gielis superformula radius r(θ).

    r(θ) = (|cos(mθ/4)/a|^n2 + |sin(mθ/4)/b|^n3)^(-1/n1)  (Gielis 2003; paper 001 eq. 1).

    Parameters
    ----------
    theta : array_like
        Angles in radians.
    m : float
        Symmetry number: r has period 4π/m, and 2π/m when n2 = n3, so for whole m and
        n2 = n3 the closed curve over [-π, π] has m-fold rotational symmetry.
    n1, n2, n3 : float
        Shape exponents; n1 must be non-zero.
    a, b : float
        Scale of the cosine and sine terms (1 in the papers).

    Returns
    -------
    ndarray
        r(θ), float64, same shape as ``theta``. May hold ``inf`` or ``0`` for degenerate
        exponents; :class:`gielis.Supershape` turns those into :class:`gielis.InvalidShape`.

    Examples
    --------
    >>> import numpy as np
    >>> bool(np.allclose(superformula(np.linspace(-3, 3, 7), 4, 2, 2, 2), 1.0))
    True
    """
    with np.errstate(over="ignore"):
        return np.exp(log_superformula(theta, m, n1, n2, n3, a, b))
