"""The data a render hands to the measures: one shape seen from N directions."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["ViewSet"]


@dataclass(frozen=True)
class ViewSet:
    """N orthographic (or perspective) views of one mesh, framed identically.

    Every mesh is centred on its area-weighted surface centroid and scaled so its farthest
    vertex lies on the unit sphere before rendering, with the same framing for every view, so
    views compare across shapes and files (and do not change when the mesh is moved, scaled
    or, for the views' set as a whole, rotated). See :func:`render.framing`.

    Attributes
    ----------
    directions : (N, 3) float64
        Unit vectors from the shape's centre towards each camera.
    silhouette : (N, H, W) bool
        True where the shape covers the pixel.
    depth : (N, H, W) float32 or None
        Distance from the camera's image plane to the surface, in units of the unit bounding
        sphere (the camera plane sits 2 units from the centre, so covered pixels lie in
        [1, 3]); 0 where the background shows.
    color : (N, H, W, 3) uint8 or None
        Shaded RGB for people to look at, only when asked for.
    normals : (N, H, W, 3) float32 or None
        Camera-space unit normals, only when asked for; 0 on the background.
    up : (N, 3) float64
        Each camera's up vector (image rows run against it). Measures must not depend on it:
        a view's roll about its axis is arbitrary.
    projection : str
        ``"orthographic"`` or ``"perspective"``.
    meta : dict
        How the views were made: ``centre`` and ``radius`` of the framing (in the mesh's own
        units), ``views`` (the viewpoint-set name) and ``margin``.
    """

    directions: np.ndarray
    silhouette: np.ndarray
    depth: np.ndarray | None = None
    color: np.ndarray | None = None
    normals: np.ndarray | None = None
    up: np.ndarray | None = None
    projection: str = "orthographic"
    meta: dict = field(default_factory=dict)

    @property
    def n_views(self) -> int:
        """The number of views."""
        return int(self.directions.shape[0])

    @property
    def size(self) -> int:
        """The image side in pixels."""
        return int(self.silhouette.shape[-1])
