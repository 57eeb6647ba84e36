import numpy as np
import pytest
from skimage.draw import polygon
from skimage.transform import rotate

from gielis.aesthetics.polar import angular_spectrum, polar_matrix, polar_stack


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


def test_polar_stack_of_silhouettes_equals_that_of_their_float_images():
    rng = np.random.default_rng(3)
    sil = rng.random((5, 128, 128)) > 0.5
    assert np.array_equal(polar_stack(sil), polar_stack(sil.astype(np.float32)))


def test_tilt_map_downsampled_is_what_polar_binning_would_average():
    # view_descriptors asks tilt_map for 2 x 2 averages; polar_stack must see the same values
    import trimesh

    import gielis.render as render
    from gielis.aesthetics.features import tilt_map

    with render.Renderer(size=128, views="dodecahedron-20") as r:
        vs = r.render(trimesh.creation.box(extents=(1, 2, 3)))
    full, half = tilt_map(vs), tilt_map(vs, downsample=2)
    assert half.shape == (20, 64, 64)
    assert np.array_equal(polar_stack(full), polar_stack(half))
    assert np.allclose(half, full.reshape(20, 64, 2, 64, 2).mean(axis=(2, 4)), atol=1e-6)
    with pytest.raises(ValueError, match="downsample"):
        tilt_map(vs, downsample=3)
