"""Face index arrays for the two grid topologies the shapes use (vectorized, cached)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["sphere_faces", "grid_faces"]


@lru_cache(maxsize=32)
def sphere_faces(u: int, v: int) -> np.ndarray:
    """Triangles of a closed U×V latitude-longitude sphere with two pole vertices.

    Vertex layout: ``U * (V - 1)`` ring vertices, ring ``j`` (south to north) at
    ``j * U + i``, then the south pole ``U(V-1)`` and the north pole ``U(V-1) + 1``.
    Longitude ``i`` is periodic (no duplicated seam column). Faces are wound
    counter-clockwise seen from outside when longitude increases eastward and rings
    run south to north, so normals point outward. ``2U(V-1)`` triangles, Euler
    characteristic 2.
    """
    if u < 3 or v < 2:
        raise ValueError(f"sphere grid needs U >= 3 and V >= 2, got U={u}, V={v}")
    rings = v - 1
    i = np.arange(u)
    i1 = (i + 1) % u
    south, north = rings * u, rings * u + 1
    parts = []
    # South fan: pole, then the first ring going east is clockwise seen from below -> swap.
    parts.append(np.stack([np.full(u, south), i1, i], axis=1))
    if rings > 1:
        j = np.arange(rings - 1)[:, None]
        a = j * u + i  # (rings-1, u)
        b = j * u + i1
        c = (j + 1) * u + i1
        d = (j + 1) * u + i
        parts.append(np.stack([a, b, c], axis=-1).reshape(-1, 3))
        parts.append(np.stack([a, c, d], axis=-1).reshape(-1, 3))
    top = (rings - 1) * u
    parts.append(np.stack([top + i, top + i1, np.full(u, north)], axis=1))
    faces = np.concatenate(parts).astype(np.int64)
    faces.setflags(write=False)
    return faces


@lru_cache(maxsize=32)
def grid_faces(u: int, v: int, u_wrap: bool, v_wrap: bool) -> np.ndarray:
    """Triangles of a U×V quad grid, optionally glued along u and/or v.

    Vertex ``(i, j)`` is at ``i * nv + j`` where ``nv = v`` when wrapped along v and
    ``v + 1`` otherwise (likewise ``nu``). With both wraps on it is a torus: ``2UV``
    triangles, Euler characteristic 0.
    """
    if u < 3 or v < 3:
        raise ValueError(f"grid needs U >= 3 and V >= 3, got U={u}, V={v}")
    nv = v if v_wrap else v + 1
    nu = u if u_wrap else u + 1
    i = np.arange(u)[:, None]
    j = np.arange(v)[None, :]
    i1 = (i + 1) % nu
    j1 = (j + 1) % nv
    a = i * nv + j
    b = i1 * nv + j
    c = i1 * nv + j1
    d = i * nv + j1
    f = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                        np.stack([a, c, d], -1).reshape(-1, 3)]).astype(np.int64)
    f.setflags(write=False)
    return f
