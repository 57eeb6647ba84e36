import json
import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from gielis.cli import main
from gielis.evolve import RunConfig, run_evolution
from gielis.evolve.algorithms import ALGORITHMS

FORMULA = ("formula_symmetry", "radius_differential")
CHEAP = ["--objectives", ",".join(FORMULA), "--resolution", "24", "--workers", "1"]


@pytest.mark.parametrize("argv,needle", [
    (["--objectives", "nope"], "unknown objective 'nope'"),
    (["--algorithm", "nope"], "--algorithm 'nope' is unknown; choose from"),
    (["--range", "0-abc"], "range '0-abc' is malformed"),
    (["--objectives", "formula_symmetry:up"], "must be max or min"),
    (["--pop", "0"], "--pop 0 is out of range"),
    (["--pop", "3"], "--pop 3 is too small for nsga2 (needs >= 4)"),
    (["--workers", "0"], "--workers 0 is out of range"),
    (["--algorithm", "paper-moea", "--crossover-rate", "2"],
     "--crossover-rate 2.0 is out of range [0, 1]"),
    (["--algorithm", "ep", "--mutation-reading", "times"],
     "--mutation-reading 'times' is unknown"),
    (["--resume", "nowhere"], "--resume nowhere is not a run folder"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, argv, needle):
    p = subprocess.run([sys.executable, "-m", "gielis.cli", "evolve", "--run",
                        str(tmp_path / "r"), *argv], capture_output=True, text=True)
    assert p.returncode == 2, p.stderr
    assert needle in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "r" / "run.sqlite").exists()


def test_existing_run_folder_is_not_overwritten(tmp_path, capsys):
    run = tmp_path / "r"
    assert main(["evolve", "--run", str(run), "--pop", "6", "--generations", "1", *CHEAP]) == 0
    before = {p.name: p.stat().st_mtime_ns for p in run.iterdir() if p.name != ".lock"}
    assert main(["evolve", "--run", str(run), "--pop", "6", "--generations", "1", *CHEAP]) == 2
    assert "already exists" in capsys.readouterr().err
    assert {p.name: p.stat().st_mtime_ns for p in run.iterdir() if p.name != ".lock"} == before
    assert main(["runs", str(tmp_path)]) == 0
    assert main(["show", str(run)]) == 0
    out = capsys.readouterr().out
    assert "complete" in out and "Final set" in out


def test_resume_extends_a_finished_run_and_keeps_its_options(tmp_path, capsys, table):
    cfg = dict(algorithm="paper-moea", pop=4, crossover_reading="gene",
               mutation_reading="multiplicative", seed=3, objectives=FORMULA, resolution=24,
               workers=1)
    run, full = tmp_path / "r", tmp_path / "full"
    run_evolution(RunConfig(generations=4, **cfg), full, export=False, progress=print)
    run_evolution(RunConfig(generations=2, **cfg), run, export=False, progress=print)
    assert main(["evolve", "--resume", str(run), "--pop", "9"]) == 2
    assert "--pop cannot change on --resume" in capsys.readouterr().err
    assert main(["evolve", "--resume", str(run), "--generations", "1"]) == 2
    assert "--generations 1 is fewer than the 2" in capsys.readouterr().err
    assert main(["evolve", "--resume", str(run), "--generations", "4", "--workers", "1"]) == 0
    assert "to 4 generations" in capsys.readouterr().out
    assert table(run) == table(full)
    cfg = json.loads((run / "config.json").read_text())["config"]
    assert (cfg["crossover_reading"], cfg["mutation_reading"]) == ("gene", "multiplicative")
    assert main(["show", str(run)]) == 0
    out = capsys.readouterr().out
    assert "crossover gene 0.5, mutation multiplicative rate 0.1" in out
    assert "4/4 generations" in out


@pytest.mark.slow
def test_kill_9_mid_generation_then_resume_equals_uninterrupted(tmp_path, table):
    args = ["--pop", "10", "--generations", "4", "--seed", "2", "--objectives",
            "view_complexity,mirror_symmetry", "--resolution", "32", "--workers", "1"]
    full = tmp_path / "full"
    assert main(["evolve", "--run", str(full), *args]) == 0
    run = tmp_path / "killed"
    p = subprocess.Popen([sys.executable, "-m", "gielis.cli", "evolve", "--run", str(run),
                          *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    db = run / "run.sqlite"
    deadline = time.time() + 120
    n = 0
    while time.time() < deadline:  # kill inside generation 2 (rows 15..19 of 40)
        if db.exists():
            try:
                with sqlite3.connect(db) as c:
                    n = c.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0]
            except sqlite3.OperationalError:
                n = 0
            if n >= 15:
                break
        time.sleep(0.01)
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    assert 15 <= n < 40, n
    assert main(["evolve", "--resume", str(run), "--workers", "1"]) == 0
    assert table(run) == table(full)
    assert (run / "summary.json").read_text() == (full / "summary.json").read_text()


def test_help_states_the_registered_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["evolve", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for name, a in ALGORITHMS.items():
        assert f"{name}: {a.summary}" in text
        assert f"{name} {a.pop}" in text and f"{name} {a.generations}" in text
        assert f"{name} {','.join(a.objectives)}" in text
    assert "--crossover-rate" in text and "default 0.5; nsga2, ep refuse it" in text


def test_an_option_the_algorithm_ignores_is_refused_up_front(tmp_path, capsys):
    assert main(["evolve", "--crossover-rate", "0.9", "--run", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--crossover-rate 0.9 is not used by nsga2" in err[0]
    assert not (tmp_path / "r").exists()


def test_best_files_default_is_the_exporter_s():
    from gielis.cli import evolve as cli_evolve
    from gielis.evolve.export import BEST_FILES

    assert cli_evolve._BEST_FILES == BEST_FILES
