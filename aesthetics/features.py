"""Per-view feature maps computed from a ViewSet, vectorized over all views."""

from __future__ import annotations

import cv2
import numpy as np

__all__ = ["tilt_map"]

_CV_MAX_CHANNELS = 128  # OpenCV filters take at most this many channels at once


def tilt_map(views) -> np.ndarray:
    """Surface tilt seen in each pixel: sin of the angle between its normal and the view axis.

    From the depth maps by Sobel derivatives (OpenCV, all views as channels of one image):
    with slope s = |∇depth| (depth units per unit of the framed sphere), tilt = s / √(1 + s²),
    in [0, 1): 0 where the surface faces the camera, → 1 at the outline and at occluding
    contours (where depth jumps). 0 on the background. Needs ``views.depth``.

    Returns
    -------
    (N, H, W) float32
    """
    if views.depth is None:
        raise ValueError("views.depth is None: render the views with the 'depth' channel")
    sil = np.asarray(views.silhouette, dtype=bool)
    n, h, w = sil.shape
    d = np.where(sil, views.depth, 0.0).astype(np.float32)
    out = np.empty((n, h, w), dtype=np.float32)
    for s in range(0, n, _CV_MAX_CHANNELS):
        stack = np.ascontiguousarray(d[s:s + _CV_MAX_CHANNELS].transpose(1, 2, 0))
        gx = cv2.Sobel(stack, cv2.CV_32F, 1, 0, ksize=3)
        gy = cv2.Sobel(stack, cv2.CV_32F, 0, 1, ksize=3)
        # the Sobel kernel weighs 8 x the per-pixel difference; a pixel spans 2/size units
        slope = np.hypot(gx, gy) * (w / 16.0)
        t = slope / np.sqrt(1.0 + slope * slope)
        out[s:s + _CV_MAX_CHANNELS] = (t.reshape(h, w, -1)).transpose(2, 0, 1)
    out[~sil] = 0.0
    return out
