"""A measure standing in for the person: ratings 1-10 read from a measure's value.

The scale is fixed once, from the first generation's values: its lowest value rates 1,
its highest 10, linearly between, rounded; later shapes beyond either end get 1 or 10. A
fixed scale (not one stretched per generation) keeps a rating meaning the same value all
run long, as a person's would. A shape whose measure is undefined rates 1. ``NAME:min``
turns the scale over (low values rate high).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["MeasureRater"]


class MeasureRater:
    """Rates shapes from one measure output; see the module docstring.

    Parameters
    ----------
    spec : str
        ``NAME`` or ``NAME:min`` (a measure output).
    """

    def __init__(self, spec: str):
        name, _, way = spec.partition(":")
        self.name = name
        self.sign = -1.0 if way == "min" else 1.0
        self.scale: tuple[float, float] | None = None

    def value(self, measures: dict) -> float:
        """Return the measure value the rating reads, turned over for ``:min`` (NaN if missing).

        Parameters
        ----------
        measures : dict
            A shape's measures.
        """
        v = measures.get(self.name)
        if v is None or not math.isfinite(v):
            return math.nan
        return self.sign * float(v)

    def fix_scale(self, measures: list[dict]) -> None:
        """Fix the scale from these shapes' values (the first generation's).

        Parameters
        ----------
        measures : list of dict
            The shapes' measures.
        """
        vals = [v for v in map(self.value, measures) if math.isfinite(v)]
        self.scale = (min(vals), max(vals)) if vals else (0.0, 1.0)

    def rate(self, measures: list[dict]) -> list[int]:
        """Ratings 1-10 for these shapes.

        Parameters
        ----------
        measures : list of dict
            The shapes' measures.
        """
        if self.scale is None:
            self.fix_scale(measures)
        lo, hi = self.scale
        out = []
        for v in map(self.value, measures):
            if not math.isfinite(v):
                out.append(1)
            elif hi <= lo:
                out.append(5)
            else:
                out.append(int(np.clip(np.rint(1 + 9 * (v - lo) / (hi - lo)), 1, 10)))
        return out
