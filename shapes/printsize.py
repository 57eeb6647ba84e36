"""The size an object is printed at: one constant for export, the gallery and the print checks.

A generated shape has no size of its own (a supershape spans about two model units), so it
is exported, offered for download and checked for printing with its longest side at
:data:`PRINT_SIZE_MM`. A user's file has a size: its coordinates in its own units
(:data:`UNITS`, millimetres unless told otherwise), unless a print size is asked for.
"""

from __future__ import annotations

import numpy as np
import trimesh

from .errors import ParameterError

__all__ = ["PRINT_SIZE_MM", "UNITS", "PLAUSIBLE_MM", "print_scale", "format_size",
           "likely_units"]

#: Longest side, mm, of every generated shape as exported, downloaded and checked.
PRINT_SIZE_MM = 60.0

#: Millimetres per model unit for the units a mesh file may be in.
UNITS = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}

#: Longest sides, mm, of the objects people print on a desktop printer: a file whose size
#: in its stated unit falls below this range is likely drawn in a larger unit.
PLAUSIBLE_MM = (5.0, 500.0)


def print_scale(mesh: trimesh.Trimesh, *, size_mm: float | None = None,
                units: str = "mm") -> float:
    """Millimetres per model unit at the size ``mesh`` will be printed.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    size_mm : float, optional
        Print the longest bounding-box side at this many millimetres; when None the mesh
        keeps its own size, read in ``units``.
    units : str
        The unit of the mesh's coordinates when ``size_mm`` is None: one of :data:`UNITS`.

    Returns
    -------
    float
        The factor that turns model coordinates into millimetres.

    Raises
    ------
    ParameterError
        For a unit that is not in :data:`UNITS`, a size that is not a positive length, or a
        mesh with no extent to scale.

    Examples
    --------
    >>> import trimesh
    >>> print_scale(trimesh.creation.box(extents=(2, 1, 1)), size_mm=60)
    30.0
    >>> print_scale(trimesh.creation.box(), units="cm")
    10.0
    """
    if units not in UNITS:
        raise ParameterError(f"unknown unit {units!r}: use one of {', '.join(UNITS)}")
    if size_mm is None:
        return UNITS[units]
    size_mm = float(size_mm)
    if not (np.isfinite(size_mm) and size_mm > 0):
        raise ParameterError(f"print size {size_mm} mm is out of range: give a positive "
                             "length in mm")
    ext = float(np.ptp(np.asarray(mesh.vertices, dtype=np.float64), axis=0).max())
    if not ext > 0:
        raise ParameterError("cannot scale a mesh with zero extent to a print size")
    return size_mm / ext


def format_size(extents_mm) -> str:
    """``"60 × 22 × 0.1 mm"``: extents as people read them (3 significant digits).

    Parameters
    ----------
    extents_mm : sequence of float
        The bounding-box sides in millimetres.
    """
    return " × ".join(f"{float(x):.3g}" for x in extents_mm) + " mm"


def likely_units(longest: float, units: str = "mm") -> str | None:
    """Return the unit a file is likely drawn in when its size in ``units`` is implausible.

    A part whose longest side reads under :data:`PLAUSIBLE_MM` (5 mm) in ``units`` is
    more likely drawn in a larger unit (a CAD file in metres or inches exported bare).
    Of the larger units in :data:`UNITS` that bring the longest side into the plausible
    range, the one nearest 60 mm (on a log scale) is returned.

    Parameters
    ----------
    longest : float
        The longest bounding-box side in the file's own coordinates.
    units : str
        The unit those coordinates are read in (one of :data:`UNITS`).

    Returns
    -------
    str or None
        A key of :data:`UNITS`, or None when the size is plausible as it is or no unit
        makes it so.

    Examples
    --------
    >>> likely_units(0.05)
    'm'
    >>> likely_units(2.4)
    'in'
    >>> likely_units(40.0) is None
    True
    """
    if units not in UNITS:
        raise ParameterError(f"unknown unit {units!r}: use one of {', '.join(UNITS)}")
    lo, hi = PLAUSIBLE_MM
    size = float(longest) * UNITS[units]
    if not (np.isfinite(size) and 0 < size < lo):
        return None
    fits = [(abs(np.log(float(longest) * f / PRINT_SIZE_MM)), u) for u, f in UNITS.items()
            if f > UNITS[units] and lo <= float(longest) * f <= hi]
    return min(fits)[1] if fits else None
