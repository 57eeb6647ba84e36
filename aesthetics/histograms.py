"""Bergen & Ross's surface histograms: dihedral angles and adjacent-face area differences.

Over each interior edge of a mesh, Bergen & Ross [1]_ take the signed angle between the two
face normals and the signed relative difference of the two faces' areas, histogram them
over fixed bins and score the histograms with distribution tests
(:mod:`aesthetics.distribution`).

References
----------
.. [1] Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. Genetic Programming
   and Evolvable Machines 14(3), 339-367.
"""

from __future__ import annotations

import numpy as np
import trimesh

from ._checks import check_mesh
from .distribution import dfn, normalized_entropy
from .meshfacts import dihedral, facts
from .registry import register

__all__ = ["dihedral_angles", "area_differences", "ANGLE_EDGES", "AREA_EDGES",
           "normal_hist", "area_hist"]

#: Fixed bins for the signed dihedral angle, degrees: 73 bins of 5° centred on -180, ...,
#: 0, ..., 180. A flat edge's angle is 0 up to rounding, of either sign, so 0 must be a bin
#: centre, not an edge, or moving the mesh would move flat edges between bins.
ANGLE_EDGES = np.linspace(-182.5, 182.5, 74)
#: Fixed bins for the signed relative area difference: 41 bins over [-1, 1], 0 at a centre.
AREA_EDGES = np.linspace(-1.0, 1.0, 42)


def dihedral_angles(mesh: trimesh.Trimesh) -> np.ndarray:
    """Signed angle between adjacent face normals across each interior edge, degrees.

    In [-180, 180]: 0 where the surface is flat, positive across a convex edge, negative
    across a concave one (a cube's edges give +90). One value per edge shared by exactly two
    faces (the same pairs as trimesh's ``face_adjacency``).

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
    """Signed relative area difference (A_f - A_g)/(A_f + A_g) of adjacent faces, in [-1, 1].

    Each pair's order comes from the mesh's edge order; the sign is arbitrary but fixed, so
    the histogram of a mesh is reproducible (and symmetric in expectation).
    """
    mesh = check_mesh(mesh)
    mf = facts(mesh)
    a = mf.area.take(mf.adjacency)
    s = a[:, 0] + a[:, 1]
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.where(s > 0, (a[:, 0] - a[:, 1]) / s, 0.0)
    return d


def _tests(values: np.ndarray, edges: np.ndarray, prefix: str) -> dict[str, float]:
    counts = np.histogram(np.clip(values, edges[0], edges[-1]), edges)[0]
    return {f"{prefix}_dfn": dfn(counts, edges),
            f"{prefix}_entropy": normalized_entropy(counts)}


@register("normal_hist", direction="minimize", range=(0.0, np.inf), needs=("mesh",),
          outputs=("normal_hist_dfn", "normal_hist_entropy"), default=True,
          output_directions={"normal_hist_entropy": "maximize"})
def normal_hist(mesh: trimesh.Trimesh) -> dict[str, float]:
    """Distribution tests on the histogram of signed dihedral angles (Bergen & Ross 2013).

    ``normal_hist_dfn``: deviation from normality of the 5° histogram of
    :func:`dihedral_angles`, ``>= 0``, lower is closer to a bell curve (the registry's
    direction, after Ross et al. 2006). ``normal_hist_entropy``: its normalized entropy in
    [0, 1], higher is a more varied surface (read it as "maximize" for variety). A finely
    meshed smooth shape puts almost every edge in the bin at 0°.

    Returns
    -------
    dict
        ``normal_hist_dfn`` in [0, inf), minimize; ``normal_hist_entropy`` in [0, 1],
        maximize.

    References
    ----------
    Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. GPEM 14(3), 339-367.

    Examples
    --------
    >>> import trimesh
    >>> box = normal_hist(trimesh.creation.box())
    >>> ball = normal_hist(trimesh.creation.icosphere(3))
    >>> ball["normal_hist_entropy"] < box["normal_hist_entropy"]
    True
    """
    return _tests(dihedral_angles(mesh), ANGLE_EDGES, "normal_hist")


@register("area_hist", direction="minimize", range=(0.0, np.inf), needs=("mesh",),
          outputs=("area_hist_dfn", "area_hist_entropy"), default=True,
          output_directions={"area_hist_entropy": "maximize"})
def area_hist(mesh: trimesh.Trimesh) -> dict[str, float]:
    """Distribution tests on the histogram of adjacent-face area differences (Bergen & Ross).

    ``area_hist_dfn`` (``>= 0``, lower is closer to normal) and ``area_hist_entropy``
    ([0, 1], higher is more varied) of the 41-bin histogram of :func:`area_differences`.
    A uniformly tessellated mesh puts everything in the middle bin.

    Returns
    -------
    dict
        ``area_hist_dfn`` in [0, inf), minimize; ``area_hist_entropy`` in [0, 1], maximize.

    References
    ----------
    Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. GPEM 14(3), 339-367.

    Examples
    --------
    >>> import trimesh
    >>> even = area_hist(trimesh.creation.icosphere(2))["area_hist_entropy"]
    >>> uneven = area_hist(trimesh.creation.uv_sphere(count=[16, 16]))["area_hist_entropy"]
    >>> even < uneven
    True
    """
    return _tests(area_differences(mesh), AREA_EDGES, "area_hist")
