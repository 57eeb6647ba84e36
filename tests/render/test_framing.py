import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from gielis.render import framing


def test_framing_moves_with_translation_scaling_and_rotation(star):
    c0, r0 = framing(star.vertices, star.faces)
    R = Rotation.from_euler("xyz", [0.3, -1.1, 2.0]).as_matrix()
    t = np.array([3.0, -7.0, 11.0])
    moved = 2.5 * star.vertices @ R.T + t
    c1, r1 = framing(moved, star.faces)
    assert np.allclose(c1, 2.5 * R @ c0 + t, atol=1e-9)
    assert r1 == pytest.approx(2.5 * r0, rel=1e-12)


def test_sphere_is_framed_on_its_centre(sphere):
    c, r = framing(sphere.vertices + [1.0, 2.0, 3.0], sphere.faces)
    assert np.allclose(c, [1.0, 2.0, 3.0], atol=1e-9)
    assert r == pytest.approx(1.0)


def test_empty_mesh_is_a_clear_error():
    with pytest.raises(ValueError, match="empty mesh"):
        framing(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))


def test_nan_vertices_are_a_clear_error():
    m = trimesh.creation.box()
    v = m.vertices.copy()
    v[2, 1] = np.nan
    v[3, 0] = np.inf
    with pytest.raises(ValueError, match="non-finite vertices: 2 of 8"):
        framing(v, m.faces)


def test_point_mesh_is_a_clear_error():
    with pytest.raises(ValueError, match="coincide"):
        framing(np.ones((3, 3)), np.array([[0, 1, 2]]))


def test_an_overflowing_size_is_named_as_such_not_as_coincident_vertices():
    with pytest.raises(ValueError, match="size overflows"):
        framing(np.array([[0, 0, 0], [1e200, 0, 0], [0, 1e200, 0]]), np.array([[0, 1, 2]]))
    with pytest.raises(ValueError, match="coincide"):
        framing(np.ones((3, 3)), np.array([[0, 1, 2]]))
