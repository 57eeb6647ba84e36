import numpy as np
import pytest
import trimesh
from aesthetics_testshapes import CUBE, HEART, SPHERE, STAR, lopsided, rotated, supershape
from scipy.stats import wasserstein_distance

from gielis.aesthetics import axis_symmetry, formula_symmetry
from gielis.aesthetics.registry import NotApplicable
from gielis.aesthetics.symmetry import mirror_distance


@pytest.mark.parametrize("genes", [CUBE, STAR])
def test_axis_symmetry_of_mirror_symmetric_supershapes(genes):
    """Every spherical product is mirror-symmetric about z = 0 (and its m-fold planes), so
    every supershape scores 1: the old assertion (> 0.999) held for any genome. Here the
    upper half is stretched 2x along z, which breaks the z = 0 mirror only; the mean over
    the axes must then lose exactly a third of the z axis's asymmetry, recomputed outside
    the library from 400 000 points sampled on the surface (SciPy's 1-Wasserstein distance
    between the heights and their mirror image).

    Bug guarded: the CDF compared with itself rather than its mirror (always 1), a wrong
    normalisation of W (the loss doubled or halved), the mirror taken about the origin
    rather than the centroid, or the degenerate xy-plane scored by the z axis.
    """
    m = supershape(genes)
    m.vertices[m.vertices[:, 2] > 0, 2] *= 2.0
    s = axis_symmetry(m)
    p, _ = trimesh.sample.sample_surface(m, 400_000, seed=1)
    t = p[:, 2] - p[:, 2].mean()
    loss_z = wasserstein_distance(t, -t) / (2 * np.abs(t).mean())
    assert s["axis_symmetry"] == pytest.approx(1, abs=1e-6)  # the planes through z remain
    assert 1 - s["axis_symmetry_mean"] == pytest.approx(loss_z / 3, rel=0.1)
    assert loss_z > 0.005  # the stretch is visible at all


def test_axis_symmetry_of_boxes_and_ellipsoids_is_one():
    for m in (trimesh.creation.box(extents=(1, 2, 3)), trimesh.creation.icosphere(3)):
        s = axis_symmetry(m)
        assert s["axis_symmetry"] == pytest.approx(1, abs=1e-3)  # 1024-bin CDFs
        assert s["axis_symmetry_mean"] == pytest.approx(1, abs=1e-3)


def test_lopsided_clearly_less():
    s = axis_symmetry(lopsided())
    assert s["axis_symmetry"] < 0.95 and s["axis_symmetry_mean"] < 0.9


def test_axis_symmetry_invariant_to_pose_and_scale():
    m = lopsided()
    s = axis_symmetry(m)
    m2 = rotated(m, 3)
    m2.apply_scale(7.0)
    m2.apply_translation((5, -2, 1))
    s2 = axis_symmetry(m2)
    assert s2["axis_symmetry"] == pytest.approx(s["axis_symmetry"], rel=1e-6)
    assert s2["axis_symmetry_mean"] == pytest.approx(s["axis_symmetry_mean"], rel=1e-6)


def test_mirror_distance_exact():
    t = np.array([0.0, 1.0])  # mass 1/2 at 0 and 1; mirror at 0 and -1
    assert mirror_distance(t, np.ones(2)) == pytest.approx(1.0)  # W1 = 1/2 * 2


def test_formula_symmetry_reading():
    # r(0) = 1 always; r(π/m) = (2^(-n2/2) + 2^(-n3/2))^(-1/n1)
    g = dict(STAR)
    s = formula_symmetry(g)
    r1 = (2 ** (-10 / 2) + 2 ** (-10 / 2)) ** (-1 / 5)
    assert s["formula_symmetry_r1"] == pytest.approx(1 / r1)
    assert s["formula_symmetry"] == pytest.approx(
        0.5 * (s["formula_symmetry_r1"] + s["formula_symmetry_r2"]))
    assert formula_symmetry(SPHERE)["formula_symmetry"] == 1.0
    # n1 = n2 = n3 = 2, m = 4: the circle
    circle = dict(m1=4, n11=2, n12=2, n13=2, m2=4, n21=2, n22=2, n23=2)
    assert formula_symmetry(circle)["formula_symmetry"] == pytest.approx(1.0)


def test_formula_symmetry_needs_genome():
    with pytest.raises(NotApplicable):
        formula_symmetry(None)
    with pytest.raises(NotApplicable, match="n21"):
        formula_symmetry({k: v for k, v in STAR.items() if k != "n21"})


def test_twelve_triangle_box_scores_one_in_every_pose():
    # its covariance is isotropic (a cube) and its triangle centroids are not centrally
    # symmetric: both once made it drop to 0.89-0.95 under rotation
    box = trimesh.creation.box()
    for seed in range(12):
        s = axis_symmetry(rotated(box, seed) if seed else box)
        assert s["axis_symmetry"] == pytest.approx(1, abs=1e-9)
        assert s["axis_symmetry_mean"] == pytest.approx(1, abs=1e-9)


def test_surface_cdf_matches_sampled_surface():
    from gielis.aesthetics.symmetry import surface_cdf
    for m in (lopsided(), supershape(HEART)):
        d = np.array([0.3, -0.5, 0.81]) / np.linalg.norm([0.3, -0.5, 0.81])
        tv = (np.asarray(m.vertices) @ d)[None, :]
        top = float(np.abs(tv).max())
        f = surface_cdf(tv, np.asarray(m.faces), m.area_faces, top)[0]
        pts = trimesh.sample.sample_surface(m, 200_000, seed=3)[0] @ d
        u = np.linspace(-top, top, f.size)
        empirical = np.searchsorted(np.sort(pts), u) / pts.size
        assert np.abs(f - empirical).max() < 0.006  # Kolmogorov-Smirnov, ~3/sqrt(n)


def test_isotropic_shape_scores_alike_in_every_pose():
    # a regular tetrahedron: isotropic covariance, mirror planes but no centre of symmetry
    tet = trimesh.Trimesh([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]],
                          [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    vals = np.array([list(axis_symmetry(rotated(tet, s) if s else tet).values())
                     for s in range(6)])
    assert np.ptp(vals, axis=0).max() < 0.01, vals
    assert vals[:, 0].min() > 0.99  # its mirror planes' normals: symmetric projections


def _twisted(mesh, turn):
    """Each vertex turned about z by ``turn`` radians per unit of height: chiral."""
    m = mesh.copy()
    v = np.asarray(m.vertices)
    a = turn * v[:, 2]
    c, s = np.cos(a), np.sin(a)
    m.vertices = np.stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1], v[:, 2]], 1)
    return m


def test_threefold_axis_plane_directions_turn_with_the_shape():
    # a triangular prism: two equal eigenvalues; its in-plane mirror normals score 1 each
    prism = trimesh.creation.cylinder(radius=1.0, height=1.0, sections=3)
    for seed in range(5):
        s = axis_symmetry(rotated(prism, seed) if seed else prism)
        assert s["axis_symmetry_mean"] == pytest.approx(1, abs=1e-6)
    # twisted, it has no mirror plane but the same degenerate eigenplane: every pose alike
    # (its 2-fold axes across z still make some projections symmetric)
    chiral = _twisted(trimesh.creation.cylinder(radius=1.0, height=2.0, sections=3).subdivide(),
                      0.6)
    vals = np.array([list(axis_symmetry(rotated(chiral, s) if s else chiral).values())
                     for s in range(5)])
    assert np.ptp(vals, axis=0).max() < 1e-6, vals


def test_second_moment_is_the_surface_integral():
    from gielis.aesthetics.symmetry import _second_moment
    m = lopsided()
    f, v, a = np.asarray(m.faces), np.asarray(m.vertices), m.area_faces
    exact = _second_moment(v, f, a, v[f].mean(axis=1)) / a.sum()
    pts = trimesh.sample.sample_surface(m, 400_000, seed=7)[0]
    assert np.allclose(exact, pts.T @ pts / len(pts), atol=5e-3)
