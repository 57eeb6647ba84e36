import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from gielis.cli import main

CHEAP = ["--objectives", "formula_symmetry,radius_differential", "--resolution", "24",
         "--workers", "1"]


@pytest.mark.parametrize("argv,needle", [
    (["--objectives", "nope"], "unknown objective 'nope'"),
    (["--algorithm", "nope"], "invalid choice"),
    (["--range", "0-abc"], "range '0-abc' is malformed"),
    (["--objectives", "formula_symmetry:up"], "must be max or min"),
    (["--pop", "0"], "--pop 0 is out of range"),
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
    before = {p.name: p.stat().st_mtime_ns for p in run.iterdir()}
    assert main(["evolve", "--run", str(run), "--pop", "6", "--generations", "1", *CHEAP]) == 2
    assert "already exists" in capsys.readouterr().err
    assert {p.name: p.stat().st_mtime_ns for p in run.iterdir()} == before
    assert main(["runs", str(tmp_path)]) == 0
    assert main(["show", str(run)]) == 0
    out = capsys.readouterr().out
    assert "complete" in out and "Final set" in out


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
