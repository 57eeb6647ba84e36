"""Paper 001 as data: its five ranges, its tables (from the presets) and its claims."""

from __future__ import annotations

from gielis.shapes.presets import PRESETS

__all__ = ["RANGES", "DIVERSE", "SPIKY", "TABLES", "paper_table"]

#: Paper 001's five ranges, by upper bound.
RANGES = (20, 40, 60, 120, 240)
#: §IV: "{0-20}, {0-60} and {0-120} shows a diversity of 3D object evolved"; {0-40} and
#: {0-240} "did not manage to evolve shapes that look different ... most of the time ...
#: spiky shapes".
DIVERSE, SPIKY = (20, 60, 120), (40, 240)
#: The table numeral of each range.
TABLES = {20: "I", 40: "II", 60: "III", 120: "IV", 240: "V"}


def paper_table(hi: int) -> list[dict]:
    """Paper 001's table for range 0-``hi``: five genomes, runs 1-5, from the presets.

    Parameters
    ----------
    hi : int
        The range's upper bound (20, 40, 60, 120 or 240).

    Examples
    --------
    >>> paper_table(20)[2]["m1"], paper_table(20)[2]["n13"]
    (5, 0.2)
    """
    return [dict(PRESETS[f"range{hi}-run{k}"][0]) for k in range(1, 6)]
