"""Per-view feature maps computed from a ViewSet, vectorized over all views."""

from __future__ import annotations

import cv2
import numpy as np

from .registry import NotApplicable

__all__ = ["tilt_map"]

_CHUNK = 6

def tilt_map(views, downsample: int = 1) -> np.ndarray:
    """Surface tilt seen in each pixel: sin of the angle between its normal and the view axis.

    From the depth maps by Sobel derivatives (OpenCV): with slope s = |∇depth| (depth units
    per unit of the framed sphere), tilt = s / √(1 + s²), in [0, 1): 0 where the surface
    faces the camera, → 1 at the outline and at occluding contours (where depth jumps).
    0 on the background. Needs ``views.depth``. All views go through OpenCV as one tall
    image, each followed by two rows of background so no view's derivative sees the next.

    Parameters
    ----------
    downsample : {1, 2}
        2 returns 2 x 2 area averages of the map, (N, H/2, W/2), computed a few views at a
        time while they are in cache: what :func:`aesthetics.polar.polar_stack` would make
        of the full map first, to the same float32 values.

    Returns
    -------
    (N, H, W) or (N, H/2, W/2) float32
    """
    if views.depth is None:
        raise NotApplicable("views.depth is None: render the views with the 'depth' channel")
    depth = np.asarray(views.depth, dtype=np.float32)
    n, h, w = depth.shape
    if downsample not in (1, 2) or (downsample == 2 and (h % 2 or w % 2)):
        raise ValueError(f"downsample must be 1, or 2 for even sizes; got {downsample} "
                         f"for {h}x{w} views")
    out = np.empty((n, h // downsample, w // downsample), dtype=np.float32)
    # the Sobel kernel weighs 8 x the per-pixel difference and a pixel spans 2/size units:
    # slope² = k2 · (gx² + gy²), and tilt = √(slope² / (1 + slope²)) = √(q / (1/k2 + q))
    inv_k2 = np.float32((16.0 / w) ** 2)
    # ViewSet depth is 0 on the background; two zero rows after each view keep its Sobel
    # derivatives from seeing the next view and its 2 x 2 blocks from straddling two views
    rows = h + 2
    stack = np.zeros((min(_CHUNK, n), rows, w), dtype=np.float32)
    for s in range(0, n, _CHUNK):  # a few views at a time: the temporaries stay in cache
        part = depth[s:s + _CHUNK]
        c = len(part)
        stack[:c, :h] = part
        tall = stack[:c].reshape(c * rows, w)
        gx = cv2.Sobel(tall, cv2.CV_32F, 1, 0, ksize=3, borderType=cv2.BORDER_REPLICATE)
        gy = cv2.Sobel(tall, cv2.CV_32F, 0, 1, ksize=3, borderType=cv2.BORDER_REPLICATE)
        np.multiply(gx, gx, out=gx)
        np.multiply(gy, gy, out=gy)
        gx += gy  # q
        np.add(gx, inv_k2, out=gy)
        np.divide(gx, gy, out=gx)
        np.sqrt(gx, out=gx)
        gx *= tall > 0
        if downsample == 1:
            out[s:s + c] = gx.reshape(c, rows, w)[:, :h]
        else:
            small = cv2.resize(gx, (w // 2, c * rows // 2), interpolation=cv2.INTER_AREA)
            out[s:s + c] = small.reshape(c, rows // 2, w // 2)[:, :h // 2]
    return out
