import numpy as np
import pytest
from aesthetics_testshapes import rotated

from gielis.aesthetics import view_complexity
from gielis.aesthetics.complexity import mds_spread, pairwise_distances


def vc(vs, **kw):
    return view_complexity(vs, **kw)


def test_sphere_is_zero_and_simplest(views):
    c = {k: vc(v) for k, v in views.items()}
    assert c["sphere"] < 0.01
    assert all(c["sphere"] < 0.05 * v for k, v in c.items() if k != "sphere")


def test_ellipsoid_below_cube(views):
    assert vc(views["ellipsoid"]) < vc(views["cube"])
    assert vc(views["ellipsoid"]) < vc(views["box"])


def test_silhouette_reading_is_an_option(views):
    sil = {k: vc(v, descriptor="silhouette") for k, v in views.items()}
    assert sil["sphere"] < 0.01 < sil["ellipsoid"]
    assert sil != {k: vc(v) for k, v in views.items()}
    with pytest.raises(ValueError, match="descriptor"):
        vc(views["box"], descriptor="hu")


def test_invariant_to_camera_roll(shapes, renderer):
    rng = np.random.default_rng(5)
    d = renderer.directions
    up = np.cross(d, rng.normal(size=d.shape))
    up /= np.linalg.norm(up, axis=1)[:, None]
    for name in ("ellipsoid", "cube", "star"):
        a = vc(renderer.render(shapes[name]))
        b = vc(renderer.render(shapes[name], directions=d, up=up))
        assert b == pytest.approx(a, rel=0.02), name


@pytest.mark.parametrize("scale", [1e-3, 0.5, 40.0, 1e4])
def test_invariant_to_uniform_scale(shapes, renderer, scale):
    m = shapes["star"].copy()
    m.apply_scale(scale)
    m.apply_translation((3.0, -1.0, 2.0))
    assert vc(renderer.render(m)) == pytest.approx(vc(renderer.render(shapes["star"])),
                                                   rel=0.01)


@pytest.mark.parametrize("name", ["ellipsoid", "heart", "cube", "box", "star"])
def test_rotations_at_the_default_42_views(shapes, renderer, name):
    # score()'s 42 views (fibonacci-42, no antipodal pairs): the original pose and eight
    # random rotations all lie within 5 % of their mean
    poses = [shapes[name]] + [rotated(shapes[name], seed) for seed in range(1, 9)]
    vals = np.array([vc(renderer.render(m)) for m in poses])
    assert np.all(np.abs(vals / vals.mean() - 1) < 0.05), vals


def test_antipodal_view_pairs_are_why_icosphere_42_is_not_the_default(shapes):
    import gielis.render as render
    # an orthographic view from -d mirrors the one from d: the icosphere's 42 views hold
    # only 21 distinct silhouettes, the Fibonacci set's 42 are all distinct directions
    ico, fib = render.viewpoints("icosphere-42"), render.viewpoints("fibonacci-42")
    assert np.isclose(ico @ ico.T, -1).any(axis=1).all()
    assert not np.isclose(fib @ fib.T, -1).any()


@pytest.mark.slow
@pytest.mark.parametrize("name", ["cube", "box", "star"])
def test_rotations_at_162_views(shapes, name):
    import gielis.render as render
    r = render.get_renderer(128, "icosphere-162")
    vals = np.array([vc(r.render(rotated(shapes[name], s) if s else shapes[name]))
                     for s in range(6)])
    assert np.all(np.abs(vals / vals[0] - 1) < 0.05), vals


def test_distance_helpers():
    """Classical MDS of Euclidean distances recovers the points up to a rigid motion: for
    points in 3-D the spread is their RMS distance from their centroid, and for points in
    more dimensions it is that of their projection on the top three principal components
    (recomputed here from an SVD of the centred points).

    Bug guarded: a spread that is merely positive (the sum or mean of the distances, the
    eigenvalues taken smallest first, the squared distances not double-centred, a missing
    1/N or square root): each passes "spread > 0" and fails these equalities.
    """
    rng = np.random.default_rng(0)
    x = rng.normal(size=(10, 4)) * [3.0, 2.0, 1.0, 0.5]
    d = pairwise_distances(x)
    assert np.allclose(d, np.linalg.norm(x[:, None] - x[None], axis=-1), atol=1e-6)
    c = x - x.mean(axis=0)
    s = np.linalg.svd(c, compute_uv=False)
    assert mds_spread(d) == pytest.approx(np.sqrt((s[:3] ** 2).sum() / len(x)), rel=1e-9)
    x3 = rng.normal(size=(12, 3)) + 5.0
    rms = np.sqrt(((x3 - x3.mean(axis=0)) ** 2).sum(axis=1).mean())
    assert mds_spread(pairwise_distances(x3)) == pytest.approx(rms, rel=1e-9)
    assert mds_spread(pairwise_distances(x3), n_components=1) < rms
    assert mds_spread(np.zeros((5, 5))) == 0


def _orders(renderer, shapes, names, seeds):
    out = []
    for seed in seeds:
        c = [vc(renderer.render(rotated(shapes[n], seed) if seed else shapes[n]))
             for n in names]
        out.append(all(a < b for a, b in zip(c, c[1:], strict=False)))
    return out


def test_documented_order_holds_in_every_pose_at_42_views(shapes, renderer):
    # score()'s views: sphere < ellipsoid 1:1:2 < cube preset in every pose tested (the
    # cube and the star differ by 1-2 %, under the 42-view rotation noise)
    assert all(_orders(renderer, shapes, ["sphere", "ellipsoid", "cube"], range(6)))


@pytest.mark.slow
def test_documented_order_with_star_holds_in_every_pose_at_64_views(shapes):
    import gielis.render as render  # OSMesa: only for the tests that render
    r = render.get_renderer(128, "fibonacci-64")
    assert all(_orders(r, shapes, ["sphere", "ellipsoid", "cube", "star"], range(8)))


@pytest.mark.slow
def test_documented_order_holds_in_every_pose_on_the_meshes_the_views_draw(shapes):
    # the one mesh per genome, at its print size, as evaluation and its file draw it
    import gielis.render as render  # OSMesa: only for the tests that render
    from gielis.aesthetics import shape_mesh
    from gielis.shapes import preset

    drawn = dict(shapes)
    for name in ("sphere", "cube", "star"):
        drawn[name] = shape_mesh(preset(name))
    r = render.get_renderer(128, "fibonacci-64")
    assert all(_orders(r, drawn, ["sphere", "ellipsoid", "cube", "star"], range(8)))
