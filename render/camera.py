"""Camera poses looking at the framed mesh from given directions."""

from __future__ import annotations

import numpy as np

__all__ = ["CAMERA_DISTANCE", "default_up", "look_at_poses"]

#: Cameras sit this far from the centre of the unit bounding sphere, so surface depths lie in
#: [1, 3] (the ViewSet contract).
CAMERA_DISTANCE = 2.0


def default_up(directions: np.ndarray) -> np.ndarray:
    """Up vectors: world +z projected off each direction (world +y when looking along z).

    The roll this picks is arbitrary, as measures must not depend on it, but it is fixed, so the
    same directions always give the same images.
    """
    d = np.asarray(directions, dtype=np.float64)
    ref = np.tile([0.0, 0.0, 1.0], (len(d), 1))
    ref[np.abs(d[:, 2]) > 0.999] = [0.0, 1.0, 0.0]
    up = ref - (ref * d).sum(axis=1, keepdims=True) * d
    return up / np.linalg.norm(up, axis=1, keepdims=True)


def look_at_poses(directions: np.ndarray, up: np.ndarray | None = None) -> np.ndarray:
    """Camera-to-world 4x4 poses (OpenGL convention: the camera looks down its -z axis).

    Parameters
    ----------
    directions : (N, 3)
        Unit vectors from the centre towards each camera.
    up : (N, 3), optional
        Wanted up vectors; :func:`default_up` when omitted. Made orthogonal to the direction.

    Returns
    -------
    (N, 4, 4) float64
    """
    d = np.asarray(directions, dtype=np.float64)
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    u = default_up(d) if up is None else np.asarray(up, dtype=np.float64)
    u = u - (u * d).sum(axis=1, keepdims=True) * d
    u = u / np.linalg.norm(u, axis=1, keepdims=True)
    x = np.cross(u, d)
    poses = np.zeros((len(d), 4, 4))
    poses[:, :3, 0] = x
    poses[:, :3, 1] = u
    poses[:, :3, 2] = d
    poses[:, :3, 3] = CAMERA_DISTANCE * d
    poses[:, 3, 3] = 1.0
    return poses
