import math

import pytest
import trimesh
from aesthetics_testshapes import STAR, supershape

import gielis.aesthetics as aesthetics


def test_default_score_is_flat_floats(views):
    """score() is each default measure's own function, called with the inputs it needs, its
    outputs flattened under their names (each measure called here directly on a fresh mesh).

    Bug guarded: outputs put under each other's names (a multi-output measure's dict read in
    another order), a measure given the wrong input (another shape's views, no genome), or
    a cached value of one mesh reused for another; the old test checked names and types.
    """
    mesh = supershape(STAR)
    s = aesthetics.score(mesh, views=views["star"], genome=STAR)
    outs = [o for n in aesthetics.DEFAULT for o in aesthetics.get(n).outputs]
    assert list(s) == outs
    assert all(isinstance(v, float) and math.isfinite(v) for v in s.values())
    inputs = {"views": views["star"], "genome": STAR}
    for name in aesthetics.DEFAULT:
        m = aesthetics.get(name)
        got = m.func(**{k: supershape(STAR) if k == "mesh" else inputs[k] for k in m.needs})
        got = got if isinstance(got, dict) else {name: got}
        assert set(got) == set(m.outputs), name
        for out in m.outputs:
            assert s[out] == pytest.approx(float(got[out]), rel=1e-9, abs=1e-12), (name, out)
    # the same call on another shape's views gives other numbers where views are needed
    other = aesthetics.score(mesh, views=views["cube"], genome=STAR)
    view_outs = [o for n in aesthetics.DEFAULT if "views" in aesthetics.get(n).needs
                 for o in aesthetics.get(n).outputs]
    assert view_outs and all(other[o] != s[o] for o in view_outs)


def test_not_applicable_gives_nan_and_reason():
    s = aesthetics.score(trimesh.creation.box(),
                         measures=["paper_fitness", "faces", "axis_symmetry"], explain=True)
    assert math.isnan(s["paper_fitness"]) and math.isnan(s["faces"])
    assert "genome" in s.reasons["paper_fitness"]
    assert "axis_symmetry" not in s.reasons and s["axis_symmetry"] > 0.99


def test_reasons_empty_without_explain():
    s = aesthetics.score(trimesh.creation.box(), measures=["paper_fitness"])
    assert math.isnan(s["paper_fitness"]) and s.reasons == {}


def _count_renders(monkeypatch):
    import gielis.render as render

    calls = []
    real = render.Renderer.render
    monkeypatch.setattr(render.Renderer, "render",
                        lambda self, *a, **k: calls.append(k.get("cull")) or real(self, *a, **k))
    return calls


def test_views_rendered_only_when_needed(monkeypatch):
    calls = _count_renders(monkeypatch)
    box = trimesh.creation.box()
    aesthetics.score(box, measures=["axis_symmetry", "normal_hist"])
    assert aesthetics.render_views(box, ["axis_symmetry", "normal_hist"]) is None
    assert calls == []


def test_views_rendered_lazily_once(renderer, monkeypatch):
    calls = _count_renders(monkeypatch)
    s = aesthetics.score(trimesh.creation.box(),
                         measures=["view_complexity", "mirror_symmetry"])
    assert len(calls) == 1 and s["view_complexity"] > 0


def test_render_views_culls_only_closed_meshes_when_asked(renderer, monkeypatch):
    calls = _count_renders(monkeypatch)
    closed = trimesh.creation.box()
    opened = trimesh.Trimesh(closed.vertices, closed.faces[2:], process=False)
    for mesh in (closed, opened):
        vs = aesthetics.render_views(mesh, "view_complexity", cull="if-closed")
        assert vs.silhouette.any()
    assert calls == [True, False]


def test_options_reach_the_measure():
    box = trimesh.creation.box()
    a = aesthetics.score(box, measures=["thinnest_wall"],
                         options={"thinnest_wall": {"size_mm": 50}})
    b = aesthetics.score(box, measures=["thinnest_wall"],
                         options={"thinnest_wall": {"size_mm": 100}})
    assert a["thinnest_wall_mm"] == pytest.approx(b["thinnest_wall_mm"] / 2)
    with pytest.raises(ValueError, match="not requested"):
        aesthetics.score(box, measures=["axis_symmetry"], options={"faces": {}})


def test_bad_mesh_type_raises():
    with pytest.raises(ValueError, match="trimesh"):
        aesthetics.score("mesh.stl", measures=["axis_symmetry"])


def test_output_names_select_their_measure():
    s = aesthetics.score(trimesh.creation.box(), measures=["normal_hist_dfn", "normal_hist"])
    assert list(s) == ["normal_hist_dfn", "normal_hist_entropy"]
    assert aesthetics.get("normal_hist_entropy").direction_of("normal_hist_entropy") == "minimize"


def test_views_without_depth_give_nan_with_reason(views):
    import dataclasses

    sil_only = dataclasses.replace(views["star"], depth=None)
    s = aesthetics.score(None, views=sil_only, measures=["view_complexity", "mirror_symmetry"],
                         explain=True)
    assert math.isnan(s["view_complexity"]) and "depth" in s.reasons["view_complexity"]
    assert s["mirror_symmetry"] > 0.9
