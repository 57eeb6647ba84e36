"""The ask-and-tell loop: ratings are the tell, stored at once, resumable to the same run."""

from __future__ import annotations

import json
import math
import sqlite3

import numpy as np
import pytest

from gielis.interactive import RatingError, Session, SessionConfig
from gielis.shapes import ParameterError, donut_space

from .conftest import stored_ratings


def _evaluations(run_dir):
    db = sqlite3.connect(str(run_dir / "run.sqlite"))
    try:
        return db.execute("SELECT generation, idx, genome, measures, objectives FROM "
                          "evaluations ORDER BY generation, idx").fetchall()
    finally:
        db.close()


def _play(session, ratings_for):
    while not session.finished:
        for i in session.to_rate():
            session.rate(i, ratings_for(session.generation, i), generation=session.generation)
        session.advance()


def _plain(g, i):
    return 1 + (3 * g + 5 * i) % 10


def test_default_is_paper_000_experiment_3():
    cfg = SessionConfig()
    assert (cfg.genome, cfg.generations, cfg.objectives) == ("donut", 10, ("rating", "faces:min"))
    sp = donut_space()
    assert len(sp.names) == 13 and dict(sp.fixed) == {"u_wrap": True, "v_wrap": True}


@pytest.mark.parametrize("objectives", [("faces:min",), ("rating", "nosuch"),
                                        ("rating", "rating"), ("rating:min",)])
def test_bad_objectives_are_refused(objectives):
    with pytest.raises(ParameterError):
        SessionConfig(objectives=objectives)


@pytest.mark.slow
def test_ratings_are_the_tell_and_every_one_is_stored(tmp_path, small_config):
    d = tmp_path / "run"
    with Session(d, small_config(), workers=1) as s:
        assert s.generation == 1 and len(s.shapes) == 4
        with pytest.raises(RatingError):
            s.advance()  # nothing rated yet
        s.rate(0, 3)
        s.rate(0, 8)  # a changed mind: the last counts, both are logged
        _play(s, _plain)
        assert s.finished
    cur, log = stored_ratings(d)
    assert len(cur) == 8 and log[:2] == [(1, 0, 3, "person"), (1, 0, 8, "person")]
    expect = {(g, i): (8 if (g, i) == (1, 0) else _plain(g, i)) for g in (1, 2)
              for i in range(4)}
    assert {(g, i): r for g, i, r, _ in cur} == expect
    # The stored objectives are the rating (maximized: negated) and U + V (minimized),
    # recomputed here from the stored genome.
    for g, i, genome, measures, objectives in _evaluations(d):
        genome, measures = json.loads(genome), json.loads(measures)
        assert json.loads(objectives) == [-expect[(g, i)], genome["U"] + genome["V"]]
        assert measures["rating"] == expect[(g, i)]
    summary = json.loads((d / "summary.json").read_text())
    front = summary["front"]
    assert front and all(set(m["objectives"]) == {"rating", "faces"} for m in front)
    # the front is non-dominated among all rated shapes
    allpts = [(expect[(g, i)], json.loads(gn)["U"] + json.loads(gn)["V"])
              for g, i, gn, _, _ in _evaluations(d)]
    for m in front:
        r, f = m["objectives"]["rating"], m["objectives"]["faces"]
        assert not any(r2 >= r and f2 <= f and (r2, f2) != (r, f) for r2, f2 in allpts)
    assert (d / "gallery" / "index.html").is_file()


def test_children_come_from_the_ratings(tmp_path, small_config):
    """Generation 2 is bred from generation 1: its genes stay in the space's grid."""
    d = tmp_path / "run"
    sp = donut_space()
    with Session(d, small_config(generations=3), workers=1) as s:
        s2 = None
        for i in s.to_rate():
            s.rate(i, 10 if i == 0 else 1)
        first = s.genomes
        s.advance()
        s2 = s.genomes
    assert s2 != first and len(s2) == 4
    for g in s2:
        x = sp.to_array(g)
        assert np.array_equal(sp.quantize(x)[0], x) and sp.contains(g)


@pytest.mark.slow
def test_resume_returns_to_the_same_generation_and_run(tmp_path, small_config):
    """Closing after every single rating and reopening gives exactly the uninterrupted run."""
    a, b = tmp_path / "a", tmp_path / "b"
    with Session(a, small_config(), workers=1, gallery=False) as s:
        _play(s, _plain)
    s = Session(b, small_config(), workers=1, gallery=False)
    while not s.finished:
        todo = s.to_rate()
        if todo:
            g, i = s.generation, todo[0]
            s.rate(i, _plain(g, i), generation=g)
            s.close()
            s = Session(b, resume=True, workers=1, gallery=False)
            assert s.generation == g and s.current_ratings()[i] == (_plain(g, i), "person")
        else:
            s.advance()
    s.close()
    strip = [(g, i, gn, obj) for g, i, gn, _, obj in _evaluations(a)]
    assert strip == [(g, i, gn, obj) for g, i, gn, _, obj in _evaluations(b)]
    assert stored_ratings(a)[0] == stored_ratings(b)[0]


def test_a_new_run_never_overwrites_a_folder(tmp_path, small_config):
    d = tmp_path / "run"
    d.mkdir()
    (d / "keep.txt").write_text("mine")
    with pytest.raises(ParameterError, match="already exists"):
        Session(d, small_config(), workers=1)
    with pytest.raises(ParameterError, match="not a run folder"):
        Session(tmp_path / "nothing", resume=True, workers=1)
    assert (d / "keep.txt").read_text() == "mine"


def test_rater_rates_through_the_same_path(tmp_path, small_config):
    d = tmp_path / "run"
    with Session(d, small_config(rater="view_complexity"), workers=1) as s:
        vals = [s.shapes[i]["measures"]["view_complexity"] for i in range(4)]
        lo, hi = min(vals), max(vals)
        s.rate_with_rater()
        got = s.current_ratings()
    # First generation: lowest value rates 1, highest 10, linear between (recomputed here).
    for i, v in enumerate(vals):
        assert got[i] == (int(np.rint(1 + 9 * (v - lo) / (hi - lo))), "rater")
    assert {got[i][0] for i in range(4)} >= {1, 10}


def test_assist_rates_only_what_the_taste_is_sure_of(tmp_path, small_config):
    d = tmp_path / "run"
    cfg = small_config(pop=6, generations=4, rater="view_complexity", assist=True,
                       assist_min=6, assist_std=5.0, assist_rho=-1.0)
    with Session(d, cfg, workers=1) as s:
        s.rate_with_rater()
        s.advance()
        # the model, fitted on 6 ratings, was sure enough (std < 5 points) about some
        model = {i: r for i, (r, src) in s.current_ratings().items() if src == "model"}
        assert model and all(1 <= r <= 10 for r in model.values())
        assert set(s.to_rate()) == set(range(6)) - set(model)
        s.rate_with_rater()
        s.advance()
    _, log = stored_ratings(d)
    assert sum(src == "rater" for *_, src in log) < 12
    assert not math.isnan(s.taste.spearman)
