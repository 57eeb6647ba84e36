"""``intricacy``: how much a surface bends both ways — detail, not outline change.

``view_complexity`` measures how much the outline changes from view to view, so a flat
disc or a cube outranks a bunny; this measure reads the surface itself. It is the total
absolute Gaussian curvature ∫|K| dA in units of a sphere's 4π, computed exactly for the
mesh as a polyhedron: the Gaussian curvature of a polyhedral surface sits at its vertices
as the angle deficit K_v = 2π − Σ(face angles at v) (Descartes; the discrete
Gauss-Bonnet theorem), so ∫|K| dA = Σ_v |K_v|.

Why it means detail: for a closed surface ∫K dA = 4π(1 − g) (Gauss-Bonnet), and ∫|K| dA
≥ 4π(1 + g) with equality exactly for convex surfaces (and "tight" ones such as a torus
of revolution) (Chern & Lashof 1957). Every convex shape — sphere, cube, disc — scores 1;
each bump, dent, saddle, spike or handle adds positive and negative curvature that does not
cancel in |K|, so the score grows with the amount of such relief. Angles do not change
under rotation, translation or uniform scale, so neither does the score. Vertices on open
boundaries (a mesh with holes) are left out: their deficit is not curvature.
"""

from __future__ import annotations

import numpy as np
import trimesh

from ._checks import check_mesh
from .meshfacts import facts
from .registry import NotApplicable, register

__all__ = ["intricacy", "angle_deficits"]


def angle_deficits(mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """Angle deficit 2π − Σ(corner angles) at every vertex, and which vertices are interior.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Any triangle mesh.

    Returns
    -------
    deficit : ndarray
        Radians per vertex (2π for a vertex no face uses).
    interior : ndarray of bool
        False for vertices on an edge with only one face (a boundary) and unused ones.

    Examples
    --------
    >>> import trimesh
    >>> d, inside = angle_deficits(trimesh.creation.box())
    >>> bool(np.allclose(d, np.pi / 2)) and bool(inside.all())  # 8 corners: 8 · π/2 = 4π
    True
    """
    v = np.asarray(mesh.vertices, dtype=np.float64)
    f = np.asarray(mesh.faces, dtype=np.int64)
    p = [v.take(f[:, k], axis=0) for k in range(3)]
    # |a × b| at every corner of a face is twice its area: the mesh facts hold it
    twice_area = 2.0 * facts(mesh).area
    total = np.zeros(len(v))
    for k in range(3):
        a = p[(k + 1) % 3] - p[k]
        b = p[(k + 2) % 3] - p[k]
        ang = np.arctan2(twice_area, np.einsum("ij,ij->i", a, b))
        total += np.bincount(f[:, k], weights=ang, minlength=len(v))
    used = np.bincount(f.ravel(), minlength=len(v)) > 0
    interior = used.copy()
    if not facts(mesh).watertight:
        e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        edges, counts = np.unique(e, axis=0, return_counts=True)
        interior[edges[counts == 1].ravel()] = False
    return 2.0 * np.pi - total, interior


@register("intricacy", direction="maximize", range=(0.0, np.inf), needs=("mesh",),
          default=True)
def intricacy(mesh: trimesh.Trimesh) -> float:
    """Surface detail: total absolute Gaussian curvature over a sphere's, Σ|K_v| / 4π.

    The angle deficits K_v of the mesh's interior vertices (module docstring), summed in
    absolute value and divided by 4π. Every convex closed surface scores exactly 1 (a
    sphere, a cube, a disc); bumps, dents, saddles, spikes and handles add to it (a torus
    of revolution scores 2, a noisy or finely relieved surface far more). Unlike
    ``view_complexity`` it reads relief on the surface, not how the outline changes
    between views. Invariant to rotation, translation and scale; for a smooth surface it
    converges as the mesh is refined (an aliased mesh of a many-lobed supershape adds
    false relief, so mesh it finely enough: gielis.shapes.resolution_for).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The shape; open boundaries are left out (their vertices carry no curvature).

    Returns
    -------
    float
        ``>= 0``; 1 for convex closed shapes; higher is more intricate (maximize for
        detail).

    References
    ----------
    Chern, S.-S., Lashof, R. K. (1957). On the total curvature of immersed manifolds.
    Amer. J. Math. 79(2), 306-318. The angle deficit as discrete Gaussian curvature:
    Meyer, Desbrun, Schröder, Barr (2003), Discrete differential-geometry operators for
    triangulated 2-manifolds, VisMath. Using it as an aesthetic detail measure is ours.

    Examples
    --------
    >>> import trimesh
    >>> ball = trimesh.creation.icosphere(3)
    >>> bumpy = ball.copy()
    >>> bumpy.vertices *= 1 + 0.05 * np.sin(7 * bumpy.vertices[:, [0]])
    >>> round(intricacy(ball), 6), intricacy(bumpy) > intricacy(ball)
    (1.0, True)
    """
    mesh = check_mesh(mesh)
    deficit, interior = angle_deficits(mesh)
    if not interior.any():
        raise NotApplicable("the mesh has no interior vertex to carry curvature")
    return float(np.abs(deficit[interior]).sum() / (4.0 * np.pi))
