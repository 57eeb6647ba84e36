"""``gielis interactive --rater`` end to end, and ``gielis evolve`` against the taste it left."""

from __future__ import annotations

import json

import pytest

from gielis.cli.main import main
from gielis.interactive import load_taste

from .conftest import stored_ratings


def test_bad_arguments_are_one_line_and_exit_2(tmp_path, capsys):
    assert main(["interactive", "--objectives", "faces:min", "--run", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert "leaves out 'rating'" in err and err.count("\n") == 1
    assert main(["interactive", "--rater", "nosuch", "--run", str(tmp_path / "r")]) == 2
    assert main(["interactive", "--resume", str(tmp_path / "missing")]) == 2
    assert "not a run folder" in capsys.readouterr().err


@pytest.mark.slow
def test_rater_run_then_evolve_against_its_taste(tmp_path, capsys):
    run = tmp_path / "sim"
    assert main(["interactive", "--rater", "faces", "--pop", "6", "--generations", "3",
                 "--run", str(run)]) == 0
    cur, _ = stored_ratings(run)
    assert len(cur) == 18 and {s for *_, s in cur} == {"rater"}
    taste = json.loads((run / "taste.json").read_text())
    assert taste["n"] == 18
    ev = tmp_path / "ev"
    # --require none: evolve requires print_ok by default, and random donuts rarely pass it
    # (every candidate was infeasible, the front empty: the test failed on the merged main)
    assert main(["evolve", "--genome", "donut", "--objectives", f"taste:{run},faces:min",
                 "--require", "none", "--pop", "6", "--generations", "1", "--workers", "2",
                 "--run", str(ev)]) == 0
    front = json.loads((ev / "summary.json").read_text())["front"]
    # each member's taste objective is what the saved taste predicts from its own measures
    # (bug guarded: the objective read from another member, another run's taste, or a
    # constant; the old check accepted anything in [-2, 13])
    taste_model = load_taste(run)
    assert front
    # the taste tells the members from a shape it knows nothing of (so a constant objective,
    # or one read from no measures, cannot pass the check below)
    assert any(abs(taste_model(m["measures"]) - taste_model({})) > 1e-3 for m in front)
    for m in front:
        assert m["objectives"][f"taste:{run}"] == pytest.approx(taste_model(m["measures"]),
                                                                rel=1e-6, abs=1e-6)
        assert m["objectives"]["faces"] == m["measures"]["faces"]
    if len(front) > 1:  # a front of two objectives: no member beats another on both
        pts = [(m["objectives"][f"taste:{run}"], -m["objectives"]["faces"]) for m in front]
        assert not any(a[0] >= b[0] and a[1] >= b[1] and a != b for a in pts for b in pts)
