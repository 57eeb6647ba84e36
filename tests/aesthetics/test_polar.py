import numpy as np
import pytest
from skimage.draw import polygon
from skimage.transform import rotate

from aesthetics.polar import angular_spectrum, polar_matrix, polar_stack


def _square(size=128, half=30):
    img = np.zeros((size, size), dtype=np.float32)
    c = size / 2
    rr, cc = polygon([c - half, c - half, c + half, c + half],
                     [c - half, c + half, c + half, c - half], img.shape)
    img[rr, cc] = 1
    return img


def test_bins_are_averages():
    m = polar_matrix(64)
    p = polar_stack(np.ones((1, 64, 64), dtype=np.float32))
    assert np.allclose(p, 1, atol=1e-5)
    assert m.shape == (64 * 64, 16 * 64)


def test_spectrum_roll_invariant():
    sq = _square()
    rolled = rotate(sq, 23, center=(63.5, 63.5), order=1, preserve_range=True)
    a, b = angular_spectrum(polar_stack(np.stack([sq, rolled.astype(np.float32)])))
    assert np.linalg.norm(a - b) < 0.03 * np.linalg.norm(a)


def test_spectrum_mirror_invariant():
    img = np.zeros((64, 64), dtype=np.float32)
    img[20:30, 32:60] = 1
    img[30:50, 32:40] = 1
    a, b = angular_spectrum(polar_stack(np.stack([img, img[:, ::-1].copy()])))
    assert np.linalg.norm(a - b) < 0.05 * np.linalg.norm(a)


def test_non_square_rejected():
    with pytest.raises(ValueError, match="square"):
        polar_stack(np.zeros((2, 32, 16), dtype=np.float32))
