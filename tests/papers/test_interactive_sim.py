"""Paper 000's Experiment 3 with simulated persons: the --quick report, resumption, figures."""

from __future__ import annotations

import json
import math
import re
import sqlite3
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from gielis.cli.main import main
from gielis.interactive import Session, SessionConfig
from gielis.papers.interactive_report import run_facts
from gielis.papers.interactive_sim import InteractiveSettings

SETTINGS = ("faces", "faces --assist", "view_complexity", "view_complexity --assist")
QUICK = InteractiveSettings.quick()
KILLED = "faces-plain-seed1"


def _run(out: Path) -> str:
    assert main(["experiment", "interactive-sim", "--quick", "--workers", "2", "--out",
                 str(out)]) == 0
    return (out / "report.md").read_text()


def _kill_after_first_generation(run_dir: Path) -> None:
    """A session of the experiment's own kind, stopped while its second generation waits.

    Generation 1 is rated and told, generation 2 asked: what a kill between two
    generations leaves in the run folder (config.json, run.sqlite, no summary.json).
    """
    cfg = SessionConfig(pop=QUICK.pop, generations=QUICK.generations, seed=1, rater="faces",
                        assist=False, assist_min=QUICK.assist_min)
    with Session(run_dir, cfg, workers=1, gallery=False) as s:
        s.rate_with_rater()
        s.advance()
        assert s.generation == 2 and not s.finished


def _table(text: str, heading: str) -> list[list[str]]:
    section = text.split(heading)[1].split("\n## ")[0]
    return [[c.strip() for c in r.strip().strip("|").split("|")]
            for r in section.splitlines() if r.startswith("| ") and not r.startswith("| ---")][1:]


def _numbers(cell: str) -> list[float]:
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", cell)]


@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    out = tmp_path_factory.mktemp("interactive-sim")
    _kill_after_first_generation(out / "runs" / KILLED)
    started = time.time()
    return out, _run(out), started


@pytest.mark.slow
def test_report_states_the_papers_setting_and_every_setting(sim):
    _, text, _ = sim
    for phrase in ("**donut**", "**13 evolved**", "wrap flags fixed", "**10 generations**",
                   "U + V", "default 9", "`faces`", "`view_complexity`"):
        assert phrase in text
    for heading in ("## Does the simulated person's rating rise?", "## The trade-off with faces",
                    "## The learned taste"):
        names = {r[0] for r in _table(text, heading)}
        assert names == set(SETTINGS), heading
    assist = _table(text, "## What `--assist` saves")
    assert {r[0] for r in assist} == {"faces", "view_complexity"}
    for r in assist:  # questions, best and last-generation mean: finite, with and without
        for cell in (r[1], r[2], r[4], r[5], r[7], r[8]):
            assert _numbers(cell) and all(math.isfinite(x) for x in _numbers(cell))


@pytest.mark.slow
def test_ratings_and_faces_match_a_recomputation_from_the_genomes(sim):
    out, text, _ = sim
    rise = {r[0]: r for r in _table(text, "## Does the simulated person's rating rise?")}
    faces = {r[0]: r for r in _table(text, "## The trade-off with faces")}
    for name in SETTINGS:
        first, last = _numbers(rise[name][2])[0], _numbers(rise[name][3])[0]
        assert 1 <= first <= 10 and 1 <= last <= 10
        assert 16 <= _numbers(faces[name][2])[0] <= 192  # U, V are 8..96
    # the faces rater, recomputed from the stored genomes: U + V on the first generation's
    # scale (lowest 1, highest 10)
    db = sqlite3.connect(out / "runs" / "faces-assist-seed1" / "run.sqlite")
    rows = db.execute("SELECT generation, genome, valid FROM evaluations").fetchall()
    db.close()
    uv = {}
    for g, genome, valid in rows:
        if valid:
            d = json.loads(genome)
            uv.setdefault(g, []).append(d["U"] + d["V"])
    lo, hi = min(uv[1]), max(uv[1])
    rating = {g: [int(np.clip(np.rint(1 + 9 * (v - lo) / (hi - lo)), 1, 10)) for v in vs]
              for g, vs in uv.items()}
    assert _numbers(rise["faces --assist"][2])[0] == pytest.approx(np.mean(rating[1]), abs=5e-3)
    assert _numbers(rise["faces --assist"][3])[0] == pytest.approx(
        np.mean(rating[QUICK.generations]), abs=5e-3)
    assert _numbers(faces["faces --assist"][2])[0] == pytest.approx(np.mean(uv[1]), rel=5e-3)


@pytest.mark.slow
def test_plots_and_gallery_are_written(sim):
    out, text, _ = sim
    for png in ("rating-faces.png", "rating-view_complexity.png", "faces.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert f"({png})" in text
    page = (out / "gallery.html").read_text()
    for name in SETTINGS:
        assert f"{name}: final Pareto front" in page
    pictures = re.findall(r"src='(pictures/[^']+)'", page)
    assert pictures and all((out / p).stat().st_size > 0 for p in pictures)


@pytest.mark.slow
def test_a_killed_run_resumes_where_it_stopped(sim):
    out, _, started = sim
    run = out / "runs" / KILLED
    db = sqlite3.connect(run / "run.sqlite")
    log = db.execute("SELECT generation, idx, created FROM rating_log").fetchall()
    db.close()
    # every shape rated exactly once, generation 1's ratings from before the experiment ran
    assert len(log) == len({(g, i) for g, i, _ in log})
    assert {g for g, _, _ in log} == set(range(1, QUICK.generations + 1))
    assert max(c for g, _, c in log if g == 1) < started
    rows = json.loads((run / "sim-generations.json").read_text())
    assert [r["generation"] for r in rows] == list(range(2, QUICK.generations + 1))


@pytest.mark.slow
def test_a_second_invocation_redoes_nothing(sim, capsys):
    out, _, _ = sim
    kept = sorted((out / "runs").glob("*/summary.json")) + \
        sorted((out / "runs").glob("*/sim-generations.json"))
    assert len(kept) == 2 * 4
    before = {p: p.stat().st_mtime_ns for p in kept}
    _run(out)
    assert "4 of 4 runs already finished" in capsys.readouterr().err
    assert {p: p.stat().st_mtime_ns for p in kept} == before


def test_run_facts_against_hand_computed_figures():
    rows = [
        {"generation": 1, "idx": [0, 1, 2, 3], "genomes": [{}] * 4, "value": [1, 2, 3, 4],
         "rating": [1, 4, 7, 10], "faces": [40, 20, 60, 80], "predicted": None, "model": {}},
        {"generation": 2, "idx": [0, 1, 2, 3], "genomes": [{}] * 4, "value": [2, 3, 4, 5],
         "rating": [4, 7, 10, 10], "faces": [50, 60, 70, 90],
         "predicted": [3.0, 6.0, 8.0, 9.0], "model": {}},
        {"generation": 3, "idx": [0, 2, 3], "genomes": [{}] * 3, "value": [5, 6, 7],
         "rating": [10, 10, 10], "faces": [90, 95, 96],
         "predicted": [9.0, 8.0, 7.0], "model": {"2": 8}},
    ]
    summary = {"ratings_asked": 10, "front": [],
               "taste": [{"generation": 1, "n": 4, "spearman": None, "asked": 4},
                         {"generation": 2, "n": 8, "spearman": 0.5, "asked": 8},
                         {"generation": 3, "n": 10, "spearman": 0.7, "asked": 10}]}
    run = SimpleNamespace(rows=rows, summary=summary, seconds=1.0)
    f = run_facts(run, (4, 8, 12))
    assert f["first"] == 5.5 and f["last"] == 10.0  # (1 + 4 + 7 + 10) / 4
    assert f["faces_first"] == 50.0 and f["faces_last"] == pytest.approx(281 / 3)
    assert f["best"] == 7 and f["last_value"] == 6.0
    assert f["asked"] == 10 and f["model_rated"] == 1
    assert f["model_err"] == 2.0  # the model said 8 where the rater says 10
    # after 4 ratings: no cross-validated figure yet; the predictions for generation 2 rank
    # its shapes as the ratings do (ties 10, 10 against 8, 9: rho = 0.949)
    assert math.isnan(f["taste"][4]["cv"])
    assert f["taste"][4]["ahead"] == pytest.approx(0.9486833, abs=1e-6)
    # after 8: rho 0.5, and generation 3's ratings are all 10: no rank to compare
    assert f["taste"][8]["cv"] == 0.5 and math.isnan(f["taste"][8]["ahead"])
    # the last milestone is the run's end when it is not reached (here 10 ratings)
    assert f["taste"][12]["n"] == 10 and f["taste"][12]["cv"] == 0.7
    assert math.isnan(f["taste"][12]["ahead"])  # no generation follows
    assert math.isnan(run_facts(run, (11, 12, 13))["taste"][11]["n"])  # never reached
