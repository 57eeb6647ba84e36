"""Per-triangle geometry shared by the renderer and the measures."""

from __future__ import annotations

import numpy as np

__all__ = ["edge_cross"]


def edge_cross(vertices: np.ndarray, faces: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """First corners, both edge vectors and their cross product for every triangle.

    Returns ``(a, e1, e2, cross)``, each (F, 3) float64: ``a`` the first corner, ``e1`` and
    ``e2`` the edges from it to the second and third, ``cross = e1 × e2`` (twice the area
    along the face normal, by the winding). Written with ``take`` and out component by
    component: fancy indexing and ``np.cross`` cost 3-4x as much.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces)
    a = v.take(f[:, 0], axis=0)
    e1, e2 = v.take(f[:, 1], axis=0) - a, v.take(f[:, 2], axis=0) - a
    cross = np.empty_like(a)
    cross[:, 0] = e1[:, 1] * e2[:, 2] - e1[:, 2] * e2[:, 1]
    cross[:, 1] = e1[:, 2] * e2[:, 0] - e1[:, 0] * e2[:, 2]
    cross[:, 2] = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    return a, e1, e2, cross
