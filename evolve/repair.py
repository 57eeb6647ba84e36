"""Repair: every child back onto the parameter space's grid."""

from __future__ import annotations

from pymoo.core.repair import Repair

__all__ = ["QuantizeRepair"]


class QuantizeRepair(Repair):
    """Clip to the bounds and round to the space's grid after every variation.

    Children are then shapes the papers' tables could hold (m whole, n with one decimal).

    Parameters
    ----------
    space : gielis.ParameterSpace
        The space whose bounds and grid the children are put back on.
    """

    def __init__(self, space):
        super().__init__()
        self.space = space

    def _do(self, problem, X, **kwargs):
        return self.space.quantize(X)
