"""Polar resampling of a stack of views about the image centre, and roll-invariant spectra.

Every view is framed on the shape's centre, so the image centre is the same surface point's
projection in every view; a roll of the camera about its axis is then a circular shift
along the angle of the polar image, which the magnitude of its Fourier transform along the
angle ignores exactly (and a view's mirror image, the view from the opposite side, too).
"""

from __future__ import annotations

from functools import lru_cache

import cv2
import numpy as np
import scipy.sparse as sp

__all__ = ["polar_matrix", "polar_stack", "angular_spectrum", "N_RADII",
           "N_ANGLES", "N_HARMONICS"]

N_RADII = 16
N_ANGLES = 64
N_HARMONICS = 12
_SUPERSAMPLE = 4
#: Views larger than this are 2 x 2 area-averaged (repeatedly) before polar binning.
_BINNING_SIZE = 64


@lru_cache(maxsize=8)
def polar_matrix(size: int, n_radii: int = N_RADII, n_angles: int = N_ANGLES) -> sp.csr_matrix:
    """Sparse (size², n_radii·n_angles) matrix averaging image pixels into polar bins.

    Each pixel is split into 4 x 4 sub-pixels (finer below 128 px), each falling in one
    (radius, angle) bin of the disc inscribed in the image (radius 1 = the unit bounding
    sphere's edge), so every bin is an area average over the pixels it covers and none is
    empty.
    Unlike point-sampling (cv2.warpPolar, skimage.transform.warp_polar), no pixel is skipped
    at the outer radii, where 64 angles span fewer samples than pixels.
    """
    if size < 8:
        raise ValueError(f"size={size} is too small for polar binning (>= 8 px)")
    # finer sub-pixels for small images, so the innermost ring's sectors are never empty
    s = max(_SUPERSAMPLE, -(-512 // size))
    c = (np.arange(size * s) + 0.5) / s  # sub-pixel centres, pixel units
    y, x = np.meshgrid(c - size / 2, c - size / 2, indexing="ij")
    rad = np.hypot(x, y) / (size / 2)
    ang = np.mod(np.arctan2(y, x), 2 * np.pi)
    inside = rad < 1.0
    ri = np.minimum((rad * n_radii).astype(np.int64), n_radii - 1)
    ai = np.minimum((ang / (2 * np.pi) * n_angles).astype(np.int64), n_angles - 1)
    pix = (np.arange(size * s)[:, None] // s) * size + (np.arange(size * s)[None, :] // s)
    rows, cols = pix[inside], (ri * n_angles + ai)[inside]
    m = sp.coo_matrix((np.ones(rows.size), (rows, cols)),
                      shape=(size * size, n_radii * n_angles)).tocsc()
    counts = np.asarray(m.sum(axis=0)).ravel()
    if np.any(counts == 0):
        raise ValueError(f"size={size} leaves empty polar bins; use a larger image")
    return (m @ sp.diags(1.0 / counts)).astype(np.float32).tocsr()


@lru_cache(maxsize=8)
def _bins_by_pixels(size: int, n_radii: int, n_angles: int) -> sp.csr_matrix:
    """Return the transpose of :func:`polar_matrix`, (bins, pixels), row-compressed."""
    return polar_matrix(size, n_radii, n_angles).T.tocsr()


def polar_stack(images: np.ndarray, n_radii: int = N_RADII,
                n_angles: int = N_ANGLES) -> np.ndarray:
    """(N, H, W) views -> (N, n_radii, n_angles) polar images.

    The bins are weighted sums over the pixels they cover (:func:`polar_matrix`): one sparse
    (bins x pixels) @ (pixels x views) product for all views at once.
    """
    images = np.asarray(images)
    if images.ndim != 3 or images.shape[1] != images.shape[2]:
        raise ValueError(f"views must be an (N, H, W) square stack, got {images.shape}")
    n, h, w = images.shape
    if images.dtype != np.float32:
        images = images.astype(np.float32)
    if h > _BINNING_SIZE and h % 2 == 0:
        # 2 x 2 area averages first (all views as one tall image; blocks never straddle two
        # views): the same bin averages to within the pixel grid, a quarter of the products
        small = cv2.resize(images.reshape(n * h, w), (w // 2, n * h // 2),
                           interpolation=cv2.INTER_AREA)
        return polar_stack(small.reshape(n, h // 2, w // 2), n_radii, n_angles)
    m = _bins_by_pixels(h, n_radii, n_angles)
    # cv2.transpose: numpy's transposed copy of this (N, pixels) array costs 6x as much
    pixels_by_views = cv2.transpose(np.ascontiguousarray(images.reshape(n, h * w)))
    return cv2.transpose(m @ pixels_by_views).reshape(n, n_radii, n_angles)


def angular_spectrum(polar: np.ndarray, n_harmonics: int = N_HARMONICS) -> np.ndarray:
    """Roll-invariant descriptor: |FFT along the angle| per radius band, area-weighted.

    Harmonics 0..n_harmonics of each band, divided by the number of angles (harmonic 0 is
    the band's mean), the others × √2 (both signs of the frequency) and every band × √(its
    ring area), so the squared L2 distance between two descriptors approximates the
    area-weighted integral of the squared difference of their low-pass angular profiles.

    Returns
    -------
    (N, n_radii * (n_harmonics + 1)) float32
    """
    n, nr, na = polar.shape
    f = np.abs(np.fft.rfft(polar, axis=-1))[..., : n_harmonics + 1] / na
    f[..., 1:] *= np.sqrt(2.0)
    edges = np.arange(nr + 1) / nr
    ring = np.sqrt(np.pi * (edges[1:] ** 2 - edges[:-1] ** 2))
    return (f * ring[None, :, None]).reshape(n, -1).astype(np.float32)
