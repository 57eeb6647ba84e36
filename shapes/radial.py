"""Shapes seen from their centre: radii along directions, for genomes and for any mesh.

A supershape is star-shaped from the origin, so it is one radius per direction. Its point
at parameters (θ, φ) is ``(r1 r2 cos θ cos φ, r1 r2 sin θ cos φ, r2 sin φ)`` (paper 001
eq. 2-4): its azimuth is θ, but its elevation ψ is not φ, since ``z`` lacks the factor r1:
``tan ψ = tan φ / r1(θ)``. So the radius seen along the direction (θ, ψ) is, in closed
form, ``r2(φ) · sqrt(r1(θ)² cos² φ + sin² φ)`` with ``φ = atan(r1(θ) tan ψ)``
(:func:`supershape_radii`). A mesh's radii come from rays cast from a centre
(:func:`mesh_radii`), the farthest hit on each: the outer envelope, which is the surface
itself exactly when the mesh is star-shaped from that centre (one hit per ray).

:func:`principal_frame` puts a mesh in a frame where these compare: centred, principal axes
as the coordinate axes, the chosen ``up`` as z (a supershape's poles lie on z).
"""

from __future__ import annotations

import numpy as np

from .superformula import log_superformula
from .supershape import GENES, MAX_LOG_RADIUS

__all__ = ["direction_grid", "directions", "supershape_radii", "mesh_radii",
           "principal_frame", "AXES"]

#: Axis names for ``up``: the principal axes by decreasing spread, or a file's own axes.
AXES = ("major", "middle", "minor", "x", "y", "z")


def direction_grid(n_theta: int, n_psi: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Azimuths, elevations (cell centres, poles left out) and each cell's solid-angle weight.

    Parameters
    ----------
    n_theta, n_psi : int
        Samples of the azimuth over [-π, π) and of the elevation over (-π/2, π/2).

    Returns
    -------
    theta : ndarray (n_theta,)
    psi : ndarray (n_psi,)
    weight : ndarray (n_theta, n_psi)
        ``cos ψ`` normalised to sum to 1: each direction's share of the sphere.
    """
    theta = -np.pi + 2 * np.pi * np.arange(n_theta) / n_theta
    psi = -np.pi / 2 + np.pi * (np.arange(n_psi) + 0.5) / n_psi
    w = np.broadcast_to(np.cos(psi)[None, :], (n_theta, n_psi)).copy()
    return theta, psi, w / w.sum()


def directions(theta, psi) -> np.ndarray:
    """Return unit vectors for azimuths ``theta`` and elevations ``psi``, shape (..., 3)."""
    theta, psi = np.broadcast_arrays(np.asarray(theta, float), np.asarray(psi, float))
    return np.stack([np.cos(psi) * np.cos(theta), np.cos(psi) * np.sin(theta), np.sin(psi)],
                    axis=-1)


def supershape_radii(genes, theta, psi) -> np.ndarray:
    """Radii of supershapes along directions (θ, ψ), in closed form (module docstring).

    Parameters
    ----------
    genes : array_like (8,) or (P, 8)
        m1, n11, n12, n13, m2, n21, n22, n23 (:data:`gielis.GENES` order); one row per
        genome.
    theta : array_like (T,)
        Azimuths.
    psi : array_like (S,)
        Elevations in (-π/2, π/2).

    Returns
    -------
    ndarray (P, T, S)
        Radii; ``nan`` where a genome's radius is non-finite or out of range.

    Examples
    --------
    >>> import numpy as np
    >>> r = supershape_radii([0, 1, 1, 1, 0, 1, 1, 1], [0.0, 1.0], [-0.5, 0.0, 0.5])
    >>> bool(np.allclose(r, 1.0))                       # m = 0: the unit sphere
    True
    """
    g = np.atleast_2d(np.asarray(genes, dtype=np.float64))
    if g.shape[1] != len(GENES):
        raise ValueError(f"genes has {g.shape[1]} columns, expected {len(GENES)} ({GENES})")
    theta = np.asarray(theta, dtype=np.float64)
    psi = np.asarray(psi, dtype=np.float64)
    col = [g[:, i, None] for i in range(8)]
    lr1 = log_superformula(theta[None, :], col[0], col[1], col[2], col[3])
    with np.errstate(over="ignore", invalid="ignore"):
        r1 = np.exp(np.clip(lr1, -MAX_LOG_RADIUS, MAX_LOG_RADIUS))[:, :, None]
        phi = np.arctan(r1 * np.tan(psi)[None, None, :])
        c3 = [c[:, :, None] for c in col[4:]]
        lr2 = log_superformula(phi, c3[0], c3[1], c3[2], c3[3])
        rho = np.exp(lr2) * np.sqrt((r1 * np.cos(phi)) ** 2 + np.sin(phi) ** 2)
    bad = ~np.isfinite(lr1).all(axis=1)
    rho[bad] = np.nan
    rho[~np.isfinite(rho) | (np.abs(lr2) > MAX_LOG_RADIUS)] = np.nan
    return rho


def mesh_radii(mesh, dirs: np.ndarray, centre) -> tuple[np.ndarray, np.ndarray]:
    """Cast a ray from ``centre`` along each direction; the farthest hit and the hit count.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    dirs : ndarray (..., 3)
        Unit directions in the mesh's coordinates.
    centre : array_like (3,)

    Returns
    -------
    radius : ndarray (...)
        Distance to the farthest hit (0 where the ray hits nothing).
    hits : ndarray (...) of int
        Hits per ray: 1 along every ray exactly when the mesh is closed and star-shaped
        from ``centre``.
    """
    d = np.asarray(dirs, dtype=np.float64).reshape(-1, 3)
    origins = np.broadcast_to(np.asarray(centre, dtype=np.float64), d.shape)
    loc, idx, _ = mesh.ray.intersects_location(origins, d, multiple_hits=True)
    dist = np.einsum("ij,ij->i", loc - origins[idx], d[idx]) if len(idx) else np.zeros(0)
    radius = np.zeros(len(d))
    np.maximum.at(radius, idx, dist)
    hits = np.bincount(idx, minlength=len(d))
    shape = np.shape(dirs)[:-1]
    return radius.reshape(shape), hits.reshape(shape)


def principal_frame(mesh, up: str = "minor") -> tuple[np.ndarray, np.ndarray, float]:
    """Centre, axes and size of a mesh, for comparing it with shapes in their own frame.

    The centre is the enclosed volume's centroid for a closed mesh, else the area-weighted
    surface centroid; the axes are the principal axes of the surface (area-weighted face
    centroids), and ``up`` picks which of them becomes z: ``"major"``, ``"middle"`` or
    ``"minor"`` (the most, middle, least spread), or the file's own ``"x"``, ``"y"``, ``"z"``
    (then x and y are the principal axes across it).

    Returns
    -------
    centre : ndarray (3,)
    axes : ndarray (3, 3)
        Rows are the frame's x, y, z in the mesh's coordinates (a rotation: det = +1).
    size : float
        RMS distance of the surface from the centre (area-weighted), the unit of the frame.
    """
    if up not in AXES:
        raise ValueError(f"up={up!r} is not one of {AXES}")
    area = mesh.area_faces
    cen = mesh.triangles_center
    if mesh.is_watertight and mesh.volume > 0:
        centre = np.asarray(mesh.center_mass, dtype=np.float64)
    else:
        centre = (cen * area[:, None]).sum(0) / area.sum()
    rel = cen - centre
    cov = (rel * area[:, None]).T @ rel / area.sum()
    vals, vecs = np.linalg.eigh(cov)
    order = np.argsort(vals)[::-1]
    pa = vecs[:, order].T  # rows: major, middle, minor
    if up in ("major", "middle", "minor"):
        k = ("major", "middle", "minor").index(up)
        z = pa[k]
        x = pa[[i for i in range(3) if i != k][0]]
    else:
        z = np.eye(3)[("x", "y", "z").index(up)]
        across = rel - np.outer(rel @ z, z)
        c2 = (across * area[:, None]).T @ across / area.sum()
        v2, e2 = np.linalg.eigh(c2)
        x = e2[:, np.argmax(v2)]
    x = x - (x @ z) * z
    x /= np.linalg.norm(x)
    axes = np.stack([x, np.cross(z, x), z])
    size = float(np.sqrt((np.einsum("ij,ij->i", rel, rel) * area).sum() / area.sum()))
    return centre, axes, size
