"""Bergen & Ross's surface histograms: dihedral angles and adjacent-face area differences.

Over each interior edge of a mesh, Bergen & Ross [1]_ take the signed angle between the two
face normals and the signed relative difference of the two faces' areas, histogram them
and score the histograms with distribution tests (:mod:`gielis.aesthetics.distribution`):
deviation from normality, entropy and 1/f noise.

What is ours: the bins. Bergen & Ross bin over fixed ranges; a dihedral angle across a
smooth surface shrinks with the edge length, so fixed bins make the numbers depend on the
tessellation (the star preset's DFN was 1.55 / 1.32 / 6.97 at resolution 32 / 64 / 96) and
on the bin width (8.2 / 7.0 / 0.84 with 1° / 5° / 10° bins). Here the 41 bins span the
values' mean ± 4 standard deviations, so each number describes the *shape* of the
distribution, which a finer tessellation of the same smooth surface keeps. Values that are
0 up to the rounding of a float32 file (a flat edge inside a plane, |angle| <= 0.05°; two
equal faces of one split triangle, |difference| <= 1e-5) are triangulation, not shape, and
are left out, which makes every number unchanged by a midpoint subdivision. A user may
compare these numbers across meshes of different resolution and across translations,
rotations, scales and reorderings of one mesh (tolerances in each measure's docstring);
not the spread itself, which these numbers deliberately ignore.

References
----------
.. [1] Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. Genetic Programming
   and Evolvable Machines 14(3), 339-367.
"""

from __future__ import annotations

import numpy as np
import trimesh

from ._checks import check_mesh
from .distribution import dfn, normalized_entropy, rank_slope
from .meshfacts import dihedral, facts
from .registry import NotApplicable, register

__all__ = ["dihedral_angles", "area_differences", "scaled_histogram", "HIST_BINS",
           "HIST_SPAN", "normal_hist", "area_hist", "hist_noise"]

#: Bins of every surface histogram, over the values' mean ± HIST_SPAN standard deviations.
HIST_BINS = 41
HIST_SPAN = 4.0
#: |angle| (degrees) and |area difference| at or below which a value counts as 0: a flat
#: edge or two equal faces. Above rounding for float32 files (binary STL): their flat edges
#: read as up to ~0.03° (arccos near 1) and equal faces differ by ~1e-6.
_ANGLE_ZERO = 0.05
_AREA_ZERO = 1e-5
#: Smallest spread the bins scale to, so that a single value (a box's edges are all 90°)
#: gives one full bin and a point-mass DFN, not a division by zero.
_ANGLE_FLOOR = 0.01
_AREA_FLOOR = 1e-4


def dihedral_angles(mesh: trimesh.Trimesh) -> np.ndarray:
    """Signed angle between adjacent face normals across each interior edge, degrees.

    In [-180, 180]: 0 where the surface is flat, positive across a convex edge, negative
    across a concave one (a cube's edges give +90). One value per edge shared by exactly two
    faces (the same pairs as trimesh's ``face_adjacency``). The sign is geometric, so it
    does not depend on the order of the faces or vertices.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        A consistently wound surface (outward normals).

    Returns
    -------
    (E,) float64

    Examples
    --------
    >>> import trimesh
    >>> a = dihedral_angles(trimesh.creation.box())
    >>> bool(abs(a.max() - 90) < 1e-6)
    True
    """
    mesh = check_mesh(mesh)
    return dihedral(facts(mesh), np.asarray(mesh.vertices, dtype=np.float64),
                    np.asarray(mesh.faces, dtype=np.int64))


def area_differences(mesh: trimesh.Trimesh) -> np.ndarray:
    """Relative area differences (A_f - A_g)/(A_f + A_g) of adjacent faces, both ways.

    Each interior edge gives the pair's difference with both signs, so the set (and every
    histogram of it) is independent of which face of a pair is listed first: symmetric
    about 0, in [-1, 1].

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The surface.

    Returns
    -------
    (2E,) float64
        ``d`` for every interior edge followed by ``-d``.
    """
    mesh = check_mesh(mesh)
    mf = facts(mesh)
    a = mf.area.take(mf.adjacency)
    s = a[:, 0] + a[:, 1]
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.where(s > 0, (a[:, 0] - a[:, 1]) / s, 0.0)
    return np.concatenate([d, -d])


def scaled_histogram(values: np.ndarray, *, zero: float = 0.0, floor: float = 0.0,
                     bins: int = HIST_BINS) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Histogram over the values' mean ± HIST_SPAN standard deviations, zeros left out.

    Parameters
    ----------
    values : (K,) array_like
        The values.
    zero : float
        Values with ``|v| <= zero`` are left out (exact zeros up to rounding).
    floor : float
        Smallest standard deviation the bins scale to (> 0 when every value may be equal).
    bins : int
        Number of bins; values beyond the span fall in the end bins.

    Returns
    -------
    counts, edges, mean, sd
        The counts, the ``bins + 1`` edges, and the mean and (floored) standard deviation
        of the kept values; all-zero values give one count in the middle bin about 0.

    Raises
    ------
    NotApplicable
        When there are no values at all (a mesh with no interior edge).
    """
    v = np.asarray(values, dtype=np.float64)
    if v.size == 0:
        raise NotApplicable("too little surface to measure: the mesh has no interior edge "
                            "(no two faces share an edge)")
    v = v[np.abs(v) > zero]
    if v.size == 0:
        v = np.zeros(1)
    mu = float(v.mean())
    sd = max(float(v.std()), floor)
    if not sd > 0:
        raise ValueError("every value is the same and floor=0: the histogram has no width")
    edges = mu + sd * np.linspace(-HIST_SPAN, HIST_SPAN, bins + 1)
    counts = np.histogram(np.clip(v, edges[0], edges[-1]), edges)[0]
    return counts, edges, mu, sd


def _tests(values: np.ndarray, prefix: str, zero: float, floor: float,
           bins: int) -> dict[str, float]:
    counts, edges, mu, sd = scaled_histogram(values, zero=zero, floor=floor, bins=bins)
    return {f"{prefix}_dfn": dfn(counts, edges, mean=mu, sd=sd),
            f"{prefix}_entropy": normalized_entropy(counts)}


@register("normal_hist", direction="minimize", range=(0.0, np.inf), needs=("mesh",),
          outputs=("normal_hist_dfn", "normal_hist_entropy"), default=True)
def normal_hist(mesh: trimesh.Trimesh, *, bins: int = HIST_BINS) -> dict[str, float]:
    """Bergen & Ross's tests on the dihedral-angle histogram; ours: bins follow the data.

    ``normal_hist_dfn``: deviation from normality of the histogram of
    :func:`dihedral_angles` (flat edges left out, 41 bins over the mean ± 4 sd), ``>= 0``,
    lower is closer to a bell curve (Bergen & Ross's direction, after Ross et al. 2006).
    ``normal_hist_entropy``: its normalized entropy in [0, 1]; with bins that follow the
    data it is high for a spread-out, featureless distribution (surface noise gives a
    near-normal one, 0.8) and low where most folds share a few angles (a box's are all
    90°: 0), so it is minimized: read as order, so that a noisy surface is not rewarded
    by both outputs. A box (every crease 90°) gives a point mass: DFN 2.55, the largest
    a single value can give.

    Invariance (tests/aesthetics/test_invariance.py), absolute: translation, scale,
    rotation and a permutation of faces or vertices 1e-6; a midpoint subdivision 1e-9
    (flat edges are left out, every other edge splits into two of the same angle); the
    star, cube and heart presets at resolution 32, 64 and 96: DFN within 0.35 (cube
    1.17 / 1.09 / 0.82), entropy within 0.1. The bin count is part of the measure (star:
    DFN 0.59 / 0.79 / 0.92 with 21 / 41 / 81 bins): compare values at one ``bins``.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        A consistently wound surface.
    bins : int
        Number of bins (keyword), 41 by default.

    Returns
    -------
    dict
        ``normal_hist_dfn`` in [0, inf), minimize; ``normal_hist_entropy`` in [0, 1],
        minimize.

    References
    ----------
    Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. GPEM 14(3), 339-367.

    Examples
    --------
    >>> import trimesh
    >>> box = normal_hist(trimesh.creation.box())
    >>> ball = normal_hist(trimesh.creation.icosphere(3))
    >>> box["normal_hist_entropy"] < ball["normal_hist_entropy"]
    True
    """
    return _tests(dihedral_angles(mesh), "normal_hist", _ANGLE_ZERO, _ANGLE_FLOOR, bins)


@register("area_hist", direction="minimize", range=(0.0, np.inf), needs=("mesh",),
          outputs=("area_hist_dfn", "area_hist_entropy"), default=True)
def area_hist(mesh: trimesh.Trimesh, *, bins: int = HIST_BINS) -> dict[str, float]:
    """Bergen & Ross's tests on adjacent-face area differences; ours: bins follow the data.

    ``area_hist_dfn`` (``>= 0``, lower is closer to normal) and ``area_hist_entropy``
    ([0, 1], minimized as for :func:`normal_hist`) of the histogram of
    :func:`area_differences` (each pair both ways, so the face order does not matter;
    equal pairs left out; 41 bins over ± 4 sd). These describe the tessellation as much
    as the shape: compare them between meshes made the same way (supershapes on their
    grid), not between a supershape and a user's file. A mesh whose adjacent faces are
    all equal gives a point mass (DFN 2.55, entropy 0).

    Invariance (tests/aesthetics/test_invariance.py), absolute: translation, scale,
    rotation and a permutation of faces or vertices 1e-6; a midpoint subdivision 1e-9
    (the split triangles' equal pairs are left out, every other pair keeps its ratio);
    the star, cube and heart presets at resolution 32, 64 and 96: DFN within 0.15,
    entropy within 0.07.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The surface.
    bins : int
        Number of bins (keyword), 41 by default.

    Returns
    -------
    dict
        ``area_hist_dfn`` in [0, inf), minimize; ``area_hist_entropy`` in [0, 1], minimize.

    References
    ----------
    Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. GPEM 14(3), 339-367.

    Examples
    --------
    >>> import trimesh
    >>> even = area_hist(trimesh.creation.box())["area_hist_entropy"]
    >>> uneven = area_hist(trimesh.creation.uv_sphere(count=[16, 16]))["area_hist_entropy"]
    >>> even < uneven
    True
    """
    return _tests(area_differences(mesh), "area_hist", _AREA_ZERO, _AREA_FLOOR, bins)


@register("hist_noise", direction="minimize", range=(0.0, np.inf), needs=("mesh",),
          outputs=("normal_hist_1f", "area_hist_1f"))
def hist_noise(mesh: trimesh.Trimesh, *, bins: int = HIST_BINS) -> dict[str, float]:
    """Bergen & Ross's 1/f noise of the histograms, our reading: rank-frequency slope vs -1.

    Bergen & Ross (2013) list 1/f noise among their distribution tests (with entropy,
    complexity, deviation from normality and symmetry); the texts available to us (their
    abstract, paper 000's summary) do not give its formula. Our reading is the
    rank-frequency form of a 1/f (Zipf) distribution: the non-empty bins of each histogram
    of :func:`normal_hist` and :func:`area_hist` sorted by count, the count-weighted
    least-squares slope β of log count against log rank, and the score ``|β + 1|``: 0
    when the counts fall off as 1/rank, larger for flatter (β → 0, noise-like) or steeper
    (a few dominant values) histograms. Fewer than 3 non-empty bins (a point mass) give
    1, as for a flat one.
    Opt-in: not in the default set.

    Invariance: as :func:`normal_hist` for translation, scale, rotation, permutation and
    midpoint subdivision; the star, cube and heart presets at resolution 32 / 64 / 96
    within 0.25 (star 0.17 / 0.07 / 0.01, heart 0.67 / 0.73 / 0.76 for the angles).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        A consistently wound surface.
    bins : int
        Number of bins (keyword), 41 by default.

    Returns
    -------
    dict
        ``normal_hist_1f`` and ``area_hist_1f`` in [0, inf); lower is closer to 1/f.

    References
    ----------
    Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. GPEM 14(3), 339-367.
    Manaris, B. et al. (2005). Zipf's law, music classification, and aesthetics. Computer
    Music Journal 29(1), 55-69 (rank-frequency slopes as aesthetic measures).

    Examples
    --------
    >>> import trimesh
    >>> s = hist_noise(trimesh.creation.uv_sphere(count=[16, 16]))
    >>> bool(s["normal_hist_1f"] >= 0 and s["area_hist_1f"] >= 0)
    True
    """
    out = {}
    for key, values, zero, floor in (("normal_hist_1f", dihedral_angles(mesh), _ANGLE_ZERO,
                                      _ANGLE_FLOOR),
                                     ("area_hist_1f", area_differences(mesh), _AREA_ZERO,
                                      _AREA_FLOOR)):
        counts = scaled_histogram(values, zero=zero, floor=floor, bins=bins)[0]
        out[key] = abs(rank_slope(counts) + 1.0)
    return out
