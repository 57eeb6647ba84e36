"""The papers' fitness formulas by reading, resolved to the measure outputs this gielis has.

Each reading lists candidate output names, the equation's own name first: the names by
equation (``fitness_eq5_p001`` and its print-scale ``*_print`` variant) and, before they
are on an install, the older aliases that compute the same formula. Switching an
experiment to another measure is one line here.
"""

from __future__ import annotations

import gielis.aesthetics as aesthetics

__all__ = ["EQ5", "EQ2", "EQ3", "UNIT_READINGS", "resolve", "measure_of"]

#: Paper 001 eq. 5 as printed (the |n22 - n23| factor), per reading of the units.
EQ5 = {"genome": ("fitness_eq5_p001", "paper_fitness_factor"),
       "print": ("fitness_eq5_p001_print",)}
#: Paper 000 eq. 2 (no |n22 - n23| term), per reading of the units.
EQ2 = {"genome": ("fitness_eq2_p000", "paper_fitness"),
       "print": ("fitness_eq2_p000_print",)}
#: Paper 000 eq. 3, the power reading, as log10, per reading of the units.
EQ3 = {"genome": ("fitness_eq3_p000_log10", "paper_fitness_power_log10"),
       "print": ("fitness_eq3_p000_log10_print",)}

#: The readings of the units: the genome's own units, or mm / mm³ at the print size.
UNIT_READINGS = {"genome": "genome units (a shape spans about 2 units)",
                 "print": "print scale (longest side 60 mm; V̄ in mm³, σ in mm)"}


def _outputs() -> dict[str, str]:
    return {o: m.name for o, m in aesthetics.output_index().items()}


def resolve(candidates: tuple[str, ...]) -> str | None:
    """Return the first candidate output this install offers, or None.

    Parameters
    ----------
    candidates : tuple of str
        Output names in order of preference.

    Examples
    --------
    >>> resolve(EQ5["genome"]) is not None
    True
    >>> resolve(("no_such_measure",)) is None
    True
    """
    known = _outputs()
    return next((c for c in candidates if c in known), None)


def measure_of(output: str) -> str:
    """Return the registry measure that yields ``output``.

    Parameters
    ----------
    output : str
        A measure output name.
    """
    return _outputs()[output]
