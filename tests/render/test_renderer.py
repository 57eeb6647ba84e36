import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

import gielis.render as render
from gielis.render import Renderer, RenderError, ViewSet


def _radius_px(sil):
    """Radius of a disc from its area, and the farthest covered pixel centre from the middle."""
    n = sil.shape[-1]
    yy, xx = np.mgrid[:n, :n] + 0.5 - n / 2
    far = np.sqrt(xx**2 + yy**2)[sil].max()
    return np.sqrt(sil.sum() / np.pi), far


def test_render_returns_the_viewset_contract(renderer, star):
    vs = renderer.render(star)
    assert isinstance(vs, ViewSet)
    assert vs.directions.shape == (42, 3) and vs.up.shape == (42, 3)
    assert vs.silhouette.shape == (42, 64, 64) and vs.silhouette.dtype == bool
    assert vs.depth.shape == (42, 64, 64) and vs.depth.dtype == np.float32
    assert vs.color is None and vs.normals is None
    assert vs.projection == "orthographic"
    assert np.array_equal(vs.depth > 0, vs.silhouette)
    covered = vs.depth[vs.silhouette]
    assert covered.min() >= 1.0 - 1e-3 and covered.max() <= 3.0 + 1e-3
    assert np.allclose((vs.up * vs.directions).sum(axis=1), 0, atol=1e-12)


def test_sphere_is_a_disc_of_half_the_frame_in_every_view(renderer, sphere):
    vs = renderer.render(sphere)
    for sil in vs.silhouette:
        r_area, r_far = _radius_px(sil)
        assert r_area == pytest.approx(32, abs=0.6)
        assert r_far <= 32
        assert sil[32, 0] and sil[32, 63] and sil[0, 32] and sil[63, 32]


def test_cube_seen_along_an_axis_is_a_centred_square():
    cube = trimesh.creation.box(extents=(2, 2, 2))
    axes = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1.0]])
    with Renderer(size=96, views=axes) as r:
        vs = r.render(cube, ("depth",))
    side = 96 / np.sqrt(3)  # the half-diagonal sqrt(3) is scaled to 1
    for sil, depth in zip(vs.silhouette, vs.depth, strict=True):
        rows, cols = np.nonzero(sil)
        h, w = np.ptp(rows) + 1, np.ptp(cols) + 1
        assert abs(h - side) <= 1.5 and abs(w - side) <= 1.5
        assert sil.sum() == h * w  # filled: a square, not a diamond or disc
        assert abs((rows.min() + rows.max()) / 2 - 47.5) <= 0.5
        # a face seen square-on sits at one depth: 2 - 1/sqrt(3)
        assert np.allclose(depth[sil], 2 - 1 / np.sqrt(3), atol=2e-3)


def test_antipodal_silhouettes_mirror_each_other(renderer, lump):
    vs = renderer.render(lump)
    d = vs.directions
    opposite = np.argmin(d @ -d.T * -1, axis=1)
    for i, j in enumerate(opposite):
        assert np.allclose(d[j], -d[i])
        mirrored = vs.silhouette[j][:, ::-1]
        assert (mirrored != vs.silhouette[i]).mean() < 0.003


def test_depth_is_nearer_where_the_surface_is_nearer(renderer, sphere):
    vs = renderer.render(sphere)
    n = 64
    yy, xx = (np.mgrid[:n, :n] + 0.5 - n / 2) / (n / 2)
    rr = xx**2 + yy**2
    inside = rr < 0.9
    expected = 2 - np.sqrt(1 - rr[inside])  # a unit sphere seen from distance 2
    for depth in vs.depth:
        assert np.abs(depth[inside] - expected).max() < 0.02
        # the middle of the sphere is its nearest point
        assert depth[31:33, 31:33].max() < depth[inside].mean()


def test_depth_orders_two_boxes_by_distance():
    near = trimesh.creation.box(extents=(0.5, 0.5, 0.5))
    near.apply_translation([0.5, 0, 0.6])
    far = trimesh.creation.box(extents=(0.5, 0.5, 0.5))
    far.apply_translation([-0.5, 0, -0.6])
    scene = trimesh.util.concatenate([near, far])
    with Renderer(size=64, views=np.array([[0, 0, 1.0]])) as r:
        vs = r.render(scene)
    d = vs.depth[0]
    cols = np.nonzero(vs.silhouette[0].any(axis=0))[0]
    left, right = d[:, cols.min() + 2], d[:, cols.max() - 2]
    # +x is on the right of a camera looking down from +z with +y up
    assert right[right > 0].mean() < left[left > 0].mean()


def test_translating_and_scaling_leave_views_unchanged(renderer, star):
    a = renderer.render(star)
    moved = star.copy()
    moved.apply_scale(37.0)
    moved.apply_translation([120.0, -40.0, 7.5])
    b = renderer.render(moved)
    assert (a.silhouette != b.silhouette).mean() < 1e-4
    both = a.silhouette & b.silhouette
    assert np.abs(a.depth[both] - b.depth[both]).max() < 1e-3


def test_rotating_a_sphere_leaves_views_unchanged(renderer):
    ball = trimesh.creation.icosphere(subdivisions=5)
    a = renderer.render(ball)
    spun = ball.copy()
    spun.apply_transform(trimesh.transformations.random_rotation_matrix(np.random.default_rng(1)
                                                                       .random(3)))
    spun.apply_translation([5, 5, 5])
    b = renderer.render(spun)
    assert (a.silhouette != b.silhouette).mean() < 0.002


def test_rotating_a_shape_rotates_its_framing(renderer, lump):
    R = Rotation.from_euler("zyx", [0.4, 1.0, -0.3]).as_matrix()
    turned = trimesh.Trimesh(lump.vertices @ R.T + 3.0, lump.faces, process=False)
    a, b = renderer.render(lump), renderer.render(turned)
    assert np.allclose(b.meta["centre"], R @ a.meta["centre"] + 3.0)
    assert b.meta["radius"] == pytest.approx(a.meta["radius"])


def test_same_mesh_gives_identical_arrays_every_run(renderer, star):
    a = renderer.render(star, ("depth", "color"))
    b = renderer.render(star, ("depth", "color"))
    with Renderer(size=64, views="icosphere-42") as fresh:   # the fixture's settings
        c = fresh.render(star, ("depth", "color"))
    for x in (b, c):
        assert np.array_equal(a.silhouette, x.silhouette)
        assert np.array_equal(a.depth, x.depth)
        assert np.array_equal(a.color, x.color)


def test_color_and_normals_channels(renderer, sphere):
    vs = renderer.render(sphere, ("color", "normals"))
    assert vs.depth is None
    assert vs.color.shape == (42, 64, 64, 3) and vs.color.dtype == np.uint8
    assert vs.normals.shape == (42, 64, 64, 3) and vs.normals.dtype == np.float32
    bg = vs.color[:, 0, 0]
    assert (bg == bg[0]).all() and bg[0].min() > 200  # light neutral background
    assert np.abs(vs.color[:, 32, 32].astype(int) - bg).sum(axis=1).min() > 30
    assert np.allclose(vs.normals[:, 32, 32], [0, 0, 1], atol=0.05)
    assert (vs.normals[~vs.silhouette] == 0).all()
    # a normal right of the centre leans right (+x), one above leans up (+y)
    assert (vs.normals[:, 32, 52, 0] > 0.5).all() and (vs.normals[:, 12, 32, 1] > 0.5).all()


def test_unculled_render_matches_for_a_closed_mesh(renderer, star):
    a = renderer.render(star)
    b = renderer.render(star, cull=False)
    assert np.array_equal(a.silhouette, b.silhouette)
    # back faces can only tie with front ones along the rim, within depth precision
    assert np.abs(a.depth - b.depth).max() < 3e-3


def test_open_mesh_keeps_its_faces_without_culling(renderer):
    bowl = trimesh.creation.icosphere(subdivisions=3)
    bowl.update_faces(bowl.triangles_center[:, 2] < 0.3)
    bowl.faces = bowl.faces[:, ::-1]  # wound inwards: culling would drop the near faces
    assert renderer.render(bowl, cull=False).silhouette.sum() > \
        renderer.render(bowl, cull=True).silhouette.sum()


def test_perspective_sphere_fits_the_frame(sphere):
    with Renderer(size=64, views="dodecahedron-20", projection="perspective") as r:
        vs = r.render(sphere)
    for sil in vs.silhouette:
        r_area, r_far = _radius_px(sil)
        assert 28 < r_area <= 32.5 and r_far <= 32.5
    covered = vs.depth[vs.silhouette]
    assert covered.min() == pytest.approx(1.0, abs=0.01)


def test_custom_directions_per_call(renderer, star):
    dirs = np.array([[0, 0, 1.0], [1, 0, 0]])
    vs = renderer.render(star, directions=dirs)
    assert vs.silhouette.shape == (2, 64, 64)
    assert np.allclose(vs.directions, dirs)


@pytest.mark.parametrize("fault", ["empty", "nan", "inf"])
def test_unusable_meshes_are_clear_errors(renderer, fault):
    if fault == "empty":
        mesh, match = trimesh.Trimesh(), "empty mesh"
    else:
        m = trimesh.creation.box()
        v = m.vertices.copy()
        v[0, 0] = np.nan if fault == "nan" else np.inf
        mesh, match = trimesh.Trimesh(v, m.faces, process=False), "non-finite"
    with pytest.raises(ValueError, match=match):
        renderer.render(mesh)


def test_bad_arguments_are_clear_errors(renderer, star):
    with pytest.raises(ValueError, match="unknown channel"):
        renderer.render(star, ("colour",))
    with pytest.raises(ValueError, match="unknown projection"):
        Renderer(projection="fisheye")
    with pytest.raises(ValueError, match="unknown viewpoint set"):
        Renderer(views="cube-6")


def _next_program_id(renderer) -> int:
    """The id OpenGL hands the next program: it grows if renders leave programs behind."""
    from OpenGL import GL

    renderer._ctx.make_current()
    probe = GL.glCreateProgram()
    GL.glDeleteProgram(probe)
    return int(probe)


def test_shader_program_cache_stays_at_its_first_size(star):
    # pyrender as it comes compiles and keeps a program per render under OSMesa (DESIGN.md);
    # here each pass compiles one, once, whatever is rendered.
    few = render.viewpoints("dodecahedron-20")[:2]
    with Renderer(size=32, views="dodecahedron-20") as r:
        r.render(star, ("color",), directions=few)
        first, probe = r.program_cache_size, _next_program_id(r)
        ball = trimesh.creation.icosphere(2)
        for i in range(300):
            mesh = star if i % 2 else ball
            r.render(mesh, ("color",) if i % 3 == 0 else ("depth",), directions=few)
        assert r.program_cache_size == first == 2
        # (Mesa may not hand a freed id out again at once: the probe itself can count one)
        assert _next_program_id(r) - probe <= 1


def test_context_cache_key_is_an_integer(renderer):
    from OpenGL import contextdata

    renderer._ctx.make_current()
    a, b = contextdata.getContext(), contextdata.getContext()
    assert isinstance(a, int) and a == b


def test_get_renderer_is_cached_per_settings():
    a = render.get_renderer(32, "dodecahedron-20")
    assert render.get_renderer(32, "dodecahedron-20") is a
    assert render.get_renderer(48, "dodecahedron-20") is not a


def test_missing_osmesa_is_one_line_saying_what_to_install(monkeypatch):
    from gielis.render import backend

    monkeypatch.setattr(backend, "_osmesa_library_present", lambda: False)
    monkeypatch.setenv("PYOPENGL_PLATFORM", "osmesa")
    with pytest.raises(RenderError) as err:
        backend.load_pyrender()
    msg = str(err.value)
    assert "apt-get install libosmesa6" in msg and "\n" not in msg
    import gielis

    assert isinstance(err.value, gielis.GielisError)


def test_views_drawn_in_batches_match_views_drawn_alone(star):
    # 60 colour views of 2 x 32 px do not fit one 256 x 256 buffer: four batches.
    with Renderer(size=32, views="fibonacci-60") as r:
        vs = r.render(star, ("depth", "color"))
        for k in (0, 17, 59):
            one = r.render(star, ("depth", "color"), directions=vs.directions[k : k + 1],
                           up=vs.up[k : k + 1])
            assert np.array_equal(one.silhouette[0], vs.silhouette[k])
            assert np.allclose(one.depth[0], vs.depth[k], atol=1e-4)  # poses round alike
            assert np.array_equal(one.color[0], vs.color[k])


@pytest.mark.slow
def test_memory_stays_flat_over_many_candidates(star, sphere):
    psutil = pytest.importorskip("psutil")
    proc = psutil.Process()
    with Renderer(size=64, views="icosphere-42") as r:
        for i in range(50):
            r.render(star if i % 2 else sphere)
        base = proc.memory_info().rss
        for i in range(500):
            r.render(star if i % 2 else sphere)
        growth = (proc.memory_info().rss - base) / 2**20
    assert growth < 5, f"RSS grew {growth:.1f} MB over 500 candidates"


def test_closed_renderers_say_so_and_the_cache_replaces_them(star):
    r = render.get_renderer(24, "dodecahedron-20")
    r.close()
    with pytest.raises(RenderError, match="closed"):
        r.render(star)
    fresh = render.get_renderer(24, "dodecahedron-20")
    assert fresh is not r and fresh.render(star).silhouette.any()


def test_colour_supersampling_is_the_rounded_block_mean():
    from gielis.render.renderer import _downsample

    big = np.random.default_rng(0).integers(0, 256, (3, 40, 40, 3), dtype=np.uint8)
    mean = big.reshape(3, 20, 2, 20, 2, 3).mean(axis=(2, 4))
    assert np.array_equal(_downsample(big, 2), np.floor(mean + 0.5).astype(np.uint8))


def test_the_inside_of_an_open_mesh_is_lit_not_black():
    # Back faces seen through a hole are lit as if they faced the camera.
    box = trimesh.creation.box()
    top = box.face_normals[:, 2] > 0.5
    cup = trimesh.Trimesh(box.vertices, box.faces[~top], process=False)
    with Renderer(size=48, views=np.array([[0.0, 0.0, 1.0]])) as r:
        vs = r.render(cup, ("color",), cull=False)
    inside = vs.color[0, 20:28, 20:28].astype(float)
    ambient_only = 255 * (0.78 * 0.12) ** (1 / 2.2)  # the red channel without any light
    assert inside[..., 0].mean() > ambient_only + 60
