"""The scores gallery ranks files best first by the sort score's own direction: maximized
scores high to low, minimized ones low to high, target scores by their distance from the
target, and files without a value last. Each order is recomputed here from the values.

Bug guarded: every score sorted as maximized (the rank of a minimized score reversed: the
worst file shown first as "best"), a target score sorted by its value, NaN ranked first.
"""

import math

import pytest

import gielis.aesthetics as aesthetics
from gielis.aesthetics import registry
from gielis.filescore.record import FileResult
from gielis.gallery.scores_source import load_scores
from gielis.shapes import ParameterError

VALUES = [0.31, 0.92, math.nan, 0.05, 0.48, 0.77, 0.5]


def _records(tmp_path, name):
    out = []
    for i, v in enumerate(VALUES):
        f = tmp_path / f"shape{i}.stl"
        f.write_text("solid x\nendsolid x\n")
        out.append(FileResult(file=str(f), path=str(f), scores={name: v, "other": float(i)}))
    return out


def _ranked(tmp_path, name):
    entries, failed, info = load_scores(_records(tmp_path, name), sort=name, turntables=3)
    assert not failed and info["sort"] == name
    assert [e.rank for e in entries] == list(range(1, len(VALUES) + 1))
    assert [e.featured for e in entries] == [True] * 3 + [False] * (len(VALUES) - 3)
    return [e.measures[name] for e in entries]


def _expected(key):
    finite = sorted((v for v in VALUES if math.isfinite(v)), key=key)
    return finite + [v for v in VALUES if not math.isfinite(v)]


def _same(got, want):
    return len(got) == len(want) and all(
        (math.isnan(a) and math.isnan(b)) or a == b for a, b in zip(got, want, strict=True))


def test_a_maximized_score_ranks_high_first(tmp_path):
    assert aesthetics.get("view_complexity").direction_of("view_complexity") == "maximize"
    got = _ranked(tmp_path, "view_complexity")
    assert _same(got, _expected(lambda v: -v)), got


def test_a_minimized_score_ranks_low_first(tmp_path):
    name = "normal_hist_entropy"  # an output of normal_hist, minimized
    m = next(m for m in aesthetics.measures().values() if name in m.outputs)
    assert m.direction_of(name) == "minimize"
    got = _ranked(tmp_path, name)
    assert _same(got, _expected(lambda v: v)), got
    assert got[0] == min(v for v in VALUES if math.isfinite(v))


def test_a_target_score_ranks_nearest_the_target_first(tmp_path, monkeypatch):
    # no registered measure has a target today: register one for the test
    monkeypatch.setattr(registry, "_REGISTRY", dict(registry._REGISTRY))
    registry.register("closeness_test", direction="target", target=0.45, range=(0.0, 1.0),
                      needs=("mesh",))(lambda mesh: 0.45)
    got = _ranked(tmp_path, "closeness_test")
    assert _same(got, _expected(lambda v: abs(v - 0.45))), got
    assert got[:3] == [0.48, 0.5, 0.31]


def test_an_unknown_sort_score_is_refused(tmp_path):
    with pytest.raises(ParameterError, match="nosuch"):
        load_scores(_records(tmp_path, "view_complexity"), sort="nosuch")
