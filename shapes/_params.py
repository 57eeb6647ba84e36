"""Checking shape parameters: one place for the rules both shape classes share."""

from __future__ import annotations

import numpy as np

from .errors import ParameterError

#: The superformula exponents and symmetry numbers of the two factors.
POSITIVE_GENES = ("n11", "n21")  # n1: r = (...)^(-1/n1)
NONNEGATIVE_GENES = ("m1", "m2", "n12", "n13", "n22", "n23")


def number(name: str, value) -> float:
    """``value`` as a finite float, or a ParameterError naming it."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}={value!r} is not a number") from None
    if not np.isfinite(v):
        raise ParameterError(f"{name}={v} is not finite")
    return v


def check_genes(obj, *, positive=(), nonnegative=()) -> None:
    """Raise ParameterError for the first gene out of its range (n1 > 0, m and n2, n3 >= 0)."""
    for name in (*POSITIVE_GENES, *positive):
        if getattr(obj, name) <= 0:
            why = "n1 must be > 0 (r = (...)^(-1/n1))" if name in POSITIVE_GENES else "must be > 0"
            raise ParameterError(f"{name}={getattr(obj, name):g} is out of range: {why}")
    for name in (*NONNEGATIVE_GENES, *nonnegative):
        if getattr(obj, name) < 0:
            raise ParameterError(f"{name}={getattr(obj, name):g} is out of range: must be >= 0")
