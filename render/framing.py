"""Centring and scaling a mesh into the unit bounding sphere, the same for every view."""

from __future__ import annotations

import numpy as np

from gielis.shapes.geometry import edge_cross

__all__ = ["framing", "check_mesh"]


def check_mesh(vertices: np.ndarray, faces: np.ndarray) -> None:
    """Raise a clear error for a mesh that cannot be rendered (empty, non-finite, bad faces)."""
    if vertices.ndim != 2 or vertices.shape[1] != 3 or len(vertices) == 0:
        raise ValueError(f"cannot render an empty mesh (vertices of shape {vertices.shape})")
    if faces.ndim != 2 or faces.shape[1] != 3 or len(faces) == 0:
        raise ValueError(f"cannot render a mesh with no triangles (faces of shape {faces.shape})")
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        raise ValueError(
            f"cannot render a mesh with non-finite vertices: {int(bad.sum())} of "
            f"{len(vertices)} contain NaN or inf"
        )
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise ValueError(f"mesh faces index vertices outside 0..{len(vertices) - 1}")


def framing(vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, float]:
    """Return the centre and radius that frame a mesh.

    The centre is the area-weighted centroid of the surface and the radius the largest vertex
    distance from it. Both move with the mesh under translation, uniform scaling and rotation,
    so the framed views of a moved mesh are those of the original (up to the camera's view of a
    rotated shape). Computed in float64.

    Returns
    -------
    centre : (3,) float64
    radius : float
        > 0.

    Raises
    ------
    ValueError
        For an empty or non-finite mesh, one whose vertices all coincide, or one whose
        size overflows.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    check_mesh(v, f)
    a, e1, e2, cross = edge_cross(v, f)
    area = np.sqrt(np.einsum("ij,ij->i", cross, cross))  # twice the area; the ratio is what counts
    total = area.sum()
    if total > 0 and np.isfinite(total):
        # Area-weighted triangle centroids (einsum, not BLAS: no thread pool woken for this).
        centre = np.einsum("i,ij->j", area, 3 * a + e1 + e2) / (3 * total)
    else:  # a surface of zero area still has points to look at
        centre = v.mean(axis=0)
    d = v - centre
    radius = float(np.sqrt(np.einsum("ij,ij->i", d, d).max()))
    if not np.isfinite(radius):  # finite coordinates whose distances overflow
        raise ValueError(f"cannot frame a mesh whose size overflows (radius {radius}): "
                         "coordinates near 1e154 or more; rescale it")
    if not radius > 0:
        raise ValueError(f"cannot frame a mesh whose vertices all coincide (radius {radius})")
    return centre, radius
