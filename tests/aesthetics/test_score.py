import math

import gielis.aesthetics as aesthetics
import pytest
import trimesh
from aesthetics_testshapes import STAR, supershape


def test_default_score_is_flat_floats(views):
    mesh = supershape(STAR)
    s = aesthetics.score(mesh, views=views["star"], genome=STAR)
    outs = [o for n in aesthetics.DEFAULT for o in aesthetics.get(n).outputs]
    assert list(s) == outs
    assert all(isinstance(v, float) and math.isfinite(v) for v in s.values())


def test_not_applicable_gives_nan_and_reason():
    s = aesthetics.score(trimesh.creation.box(),
                         measures=["paper_fitness", "faces", "axis_symmetry"], explain=True)
    assert math.isnan(s["paper_fitness"]) and math.isnan(s["faces"])
    assert "genome" in s.reasons["paper_fitness"]
    assert "axis_symmetry" not in s.reasons and s["axis_symmetry"] > 0.99


def test_reasons_empty_without_explain():
    s = aesthetics.score(trimesh.creation.box(), measures=["paper_fitness"])
    assert math.isnan(s["paper_fitness"]) and s.reasons == {}


def test_views_rendered_only_when_needed(monkeypatch):
    from gielis.aesthetics import scoring as score_mod

    calls = []
    monkeypatch.setattr(score_mod, "_render", lambda mesh: calls.append(1))
    aesthetics.score(trimesh.creation.box(), measures=["axis_symmetry", "normal_hist"])
    assert calls == []


def test_views_rendered_lazily_once(renderer, monkeypatch):
    from gielis.aesthetics import scoring as score_mod

    calls = []
    real = score_mod._render
    monkeypatch.setattr(score_mod, "_render", lambda mesh: calls.append(1) or real(mesh))
    s = aesthetics.score(trimesh.creation.box(),
                         measures=["view_complexity", "mirror_symmetry"])
    assert calls == [1] and s["view_complexity"] > 0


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
