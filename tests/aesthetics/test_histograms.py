import numpy as np
import pytest
import trimesh
from aesthetics_testshapes import CUBE, supershape
from scipy.special import ndtr

from gielis.aesthetics import area_differences, area_hist, dihedral_angles, normal_hist
from gielis.aesthetics.histograms import HIST_BINS, HIST_SPAN, hist_noise, scaled_histogram


def test_box_dihedral_angles_are_90_or_flat():
    a = dihedral_angles(trimesh.creation.box())
    assert np.all((np.isclose(a, 90)) | (np.isclose(a, 0, atol=1e-6)))


def test_a_single_value_is_far_from_normal():
    # a box's creases are all 90° (flat diagonals left out): one bin, not a near-perfect DFN
    s = normal_hist(trimesh.creation.box())
    half = HIST_SPAN / HIST_BINS  # the middle bin spans ± half a bin, in sd units
    assert s["normal_hist_dfn"] == pytest.approx(-np.log(ndtr(half) - ndtr(-half)), rel=1e-3)
    assert s["normal_hist_dfn"] > 2 and s["normal_hist_entropy"] == 0


def test_noise_is_not_rewarded_by_both_outputs():
    ball = trimesh.creation.icosphere(4)
    noisy = ball.copy()
    noisy.vertices *= (1 + 0.03 * np.random.default_rng(0).normal(size=len(ball.vertices)))[
        :, None]
    for measure in (normal_hist, area_hist):
        a, b = measure(ball), measure(noisy)
        better = [b[k] < a[k] for k in a]  # both outputs are minimized
        assert better.count(True) == 1, (a, b)


def test_area_hist_independent_of_pair_order():
    m = trimesh.creation.uv_sphere(count=[12, 12])
    d = area_differences(m)
    assert np.allclose(np.sort(d), np.sort(-d))  # each pair both ways
    rng = np.random.default_rng(3)
    f = np.asarray(m.faces)[rng.permutation(len(m.faces))]
    m2 = trimesh.Trimesh(m.vertices, f, process=False)
    assert area_hist(m2) == pytest.approx(area_hist(m), abs=1e-12)


def test_bins_follow_the_data():
    x = np.random.default_rng(1).normal(5.0, 0.01, size=4000)
    counts, edges, mu, sd = scaled_histogram(x)
    assert mu == pytest.approx(x.mean()) and sd == pytest.approx(x.std())
    assert edges[0] == pytest.approx(mu - HIST_SPAN * sd) and len(counts) == HIST_BINS
    # the same values scaled by 1000 give the same histogram
    assert np.array_equal(scaled_histogram(x * 1000)[0], counts)


def test_hist_noise_reads_a_1_over_rank_histogram_as_zero():
    from gielis.aesthetics.distribution import rank_slope
    assert rank_slope(1.0 / np.arange(1, 40)) == pytest.approx(-1.0)
    assert rank_slope(np.ones(40)) == pytest.approx(0.0)
    s = hist_noise(trimesh.creation.box())
    assert s == {"normal_hist_1f": 1.0, "area_hist_1f": 1.0}  # point masses: no slope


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
    assert np.allclose(d, 0) and len(d) == 2 * 18
    d = area_differences(trimesh.creation.uv_sphere())
    assert np.all(np.abs(d) <= 1) and np.abs(d).max() > 0.1


def test_histogram_tests_ranges():
    for m in (trimesh.creation.box(), supershape(CUBE), trimesh.creation.icosphere(3)):
        s = normal_hist(m) | area_hist(m)
        assert s["normal_hist_dfn"] >= 0 and s["area_hist_dfn"] >= 0
        assert 0 <= s["normal_hist_entropy"] <= 1 and 0 <= s["area_hist_entropy"] <= 1


def test_hist_noise_tells_shapes_apart():
    from aesthetics_testshapes import HEART, STAR
    star, heart = hist_noise(supershape(STAR)), hist_noise(supershape(HEART))
    assert star["normal_hist_1f"] < 0.2 < 0.5 < heart["normal_hist_1f"]
