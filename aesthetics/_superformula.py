"""The superformula in log space, for the formula-based measures.

``aesthetics`` takes genomes as plain dicts and does not import ``gielis`` (the arrows run
``aesthetics -> render -> gielis`` shapes only), so the few lines of the formula live here.
"""

from __future__ import annotations

import numpy as np

__all__ = ["log_radius", "GRID"]

#: Grid the formula measures sample: gielis's default mesh, U = V = 64.
GRID = 64


def _log_abs_pow(x: np.ndarray, n: float) -> np.ndarray:
    if n == 0:
        return np.zeros_like(x)
    with np.errstate(divide="ignore"):
        return n * np.log(np.abs(x))


def log_radius(theta, m: float, n1: float, n2: float, n3: float, a: float = 1.0,
               b: float = 1.0) -> np.ndarray:
    """log r(θ), r = (|cos(mθ/4)/a|^n2 + |sin(mθ/4)/b|^n3)^(-1/n1) (Gielis 2003)."""
    if n1 == 0:
        raise ValueError(f"n1={n1} makes the superformula undefined (exponent -1/n1)")
    t = m * np.asarray(theta, dtype=np.float64) / 4.0
    with np.errstate(invalid="ignore", divide="ignore"):
        return -np.logaddexp(_log_abs_pow(np.cos(t) / a, n2),
                             _log_abs_pow(np.sin(t) / b, n3)) / n1
