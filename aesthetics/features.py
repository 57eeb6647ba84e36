"""Per-view feature maps computed from a ViewSet, vectorized over all views."""

from __future__ import annotations

import cv2
import numpy as np

from .registry import NotApplicable

__all__ = ["tilt_map"]

_CHUNK = 6

def tilt_map(views) -> np.ndarray:
    """Surface tilt seen in each pixel: sin of the angle between its normal and the view axis.

    From the depth maps by Sobel derivatives (OpenCV): with slope s = |∇depth| (depth units
    per unit of the framed sphere), tilt = s / √(1 + s²), in [0, 1): 0 where the surface
    faces the camera, → 1 at the outline and at occluding contours (where depth jumps).
    0 on the background. Needs ``views.depth``. All views go through OpenCV as one tall
    image, each followed by a row of background so no view's derivative sees the next.

    Returns
    -------
    (N, H, W) float32
    """
    if views.depth is None:
        raise NotApplicable("views.depth is None: render the views with the 'depth' channel")
    depth = np.asarray(views.depth, dtype=np.float32)
    n, h, w = depth.shape
    out = np.empty((n, h, w), dtype=np.float32)
    k2 = np.float32((w / 16.0) ** 2)
    # the Sobel kernel weighs 8 x the per-pixel difference and a pixel spans 2/size units
    for s in range(0, n, _CHUNK):  # a few views at a time: the temporaries stay in cache
        part = depth[s:s + _CHUNK]
        c = len(part)
        # ViewSet depth is 0 on the background; one zero row separates the views
        tall = np.zeros((c, h + 1, w), dtype=np.float32)
        tall[:, :h] = part
        tall = tall.reshape(c * (h + 1), w)
        gx = cv2.Sobel(tall, cv2.CV_32F, 1, 0, ksize=3, borderType=cv2.BORDER_REPLICATE)
        gy = cv2.Sobel(tall, cv2.CV_32F, 0, 1, ksize=3, borderType=cv2.BORDER_REPLICATE)
        np.multiply(gx, gx, out=gx)
        np.multiply(gy, gy, out=gy)
        gx += gy
        gx *= k2  # slope²
        np.add(gx, 1.0, out=gy)
        np.divide(gx, gy, out=gx)
        np.sqrt(gx, out=gx)
        gx *= tall > 0
        out[s:s + c] = gx.reshape(c, h + 1, w)[:, :h]
    return out
