"""run_all: a run whose process dies stops the experiment with a clear error and resumes."""

from __future__ import annotations

import pytest

from gielis.evolve import RunConfig
from gielis.papers import runs
from gielis.shapes.errors import GielisError

from .dying_run import run_or_die


def _specs():
    return [runs.RunSpec(f"s{seed}", RunConfig(algorithm="ep", objectives=["fitness_eq2_p000"],
                                               range="0-20", pop=4, generations=1, seed=seed,
                                               workers=1))
            for seed in (1, 2)]


@pytest.mark.slow
def test_a_run_whose_process_dies_is_named_and_resumed_next_time(tmp_path, monkeypatch):
    (tmp_path / "die-for").write_text("s1")
    monkeypatch.setattr(runs, "_run_task", run_or_die)  # pickled by reference to workers
    lines: list[str] = []
    with pytest.raises(GielisError, match=r"1 run\(s\) stopped .*\(s1\); run the same command"):
        runs.run_all(_specs(), tmp_path, workers=2, say=lines.append)
    assert any("s1's process died" in line for line in lines)
    assert runs.is_finished(tmp_path / "runs" / "s2") and \
        not runs.is_finished(tmp_path / "runs" / "s1")
    (tmp_path / "die-for").unlink()
    lines.clear()
    out = runs.run_all(_specs(), tmp_path, workers=2, say=lines.append)
    assert [o.spec.name for o in out] == ["s1", "s2"] and all(o.front for o in out)
    assert lines[0].startswith("1 of 2 runs already finished")
