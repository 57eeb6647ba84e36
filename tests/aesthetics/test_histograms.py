import numpy as np
import trimesh
from aesthetics_testshapes import CUBE, supershape
from gielis.aesthetics import area_differences, area_hist, dihedral_angles, normal_hist
from gielis.aesthetics.histograms import ANGLE_EDGES


def test_box_dihedral_histogram_sits_at_plus_90():
    a = dihedral_angles(trimesh.creation.box())
    counts = np.histogram(a, ANGLE_EDGES)[0]
    mode = ANGLE_EDGES[np.argmax(counts)]
    assert 85 <= mode < 95
    assert np.all((np.isclose(a, 90)) | (np.isclose(a, 0, atol=1e-6)))


def test_supershape_cube_edges_are_convex_near_90():
    a = dihedral_angles(supershape(CUBE))
    assert np.all(a > -1e-3)  # a convex shape: no concave edge (flat ones are 0 ± rounding)
    sharp = a[a > 5]
    assert sharp.size > 0 and sharp.max() < 91


def test_concave_edges_are_negative():
    m = trimesh.creation.icosphere(2)
    m.vertices[0] *= 0.3  # push a vertex in: a dent
    assert dihedral_angles(m).min() < -5


def test_angles_in_half_open_range_and_one_per_interior_edge():
    m = supershape(CUBE)
    a = dihedral_angles(m)
    assert a.shape == (len(m.face_adjacency),)
    assert np.all((a > -180) & (a <= 180))


def test_area_differences_bounded_and_zero_for_equal_faces():
    d = area_differences(trimesh.creation.box())
    assert np.allclose(d, 0)
    d = area_differences(trimesh.creation.uv_sphere())
    assert np.all(np.abs(d) <= 1) and np.abs(d).max() > 0.1


def test_histogram_tests_ranges():
    for m in (trimesh.creation.box(), supershape(CUBE), trimesh.creation.icosphere(3)):
        s = normal_hist(m) | area_hist(m)
        assert s["normal_hist_dfn"] >= 0 and s["area_hist_dfn"] >= 0
        assert 0 <= s["normal_hist_entropy"] <= 1 and 0 <= s["area_hist_entropy"] <= 1
