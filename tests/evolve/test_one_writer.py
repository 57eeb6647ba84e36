"""Two processes never write one run: the second exits 2 naming the first; readers read."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

import pytest

from gielis.cli import main
from gielis.evolve import RunConfig, run_evolution

CFG = dict(algorithm="nsga2", objectives=("formula_symmetry", "radius_differential"),
           pop=12, generations=4, seed=5, workers=1, resolution=24, range="0-60")

#: The first writer: a run that pauses after each generation, so others find it going.
WRITER = f"""
import sys, time
from gielis.evolve import Callback, RunConfig, run_evolution

class Slow(Callback):
    def notify(self, run):
        print("generation", run.generation, flush=True)
        time.sleep(float(sys.argv[2]))

if __name__ == "__main__":
    run_evolution(RunConfig(**{CFG!r}), sys.argv[1], callbacks=(Slow(),), export=False,
                  progress=lambda s: None)
    print("done", flush=True)
"""


def _writer(run_dir: Path, pause: float) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", WRITER, str(run_dir), str(pause)],
                            stdout=subprocess.PIPE, text=True)


@pytest.mark.slow
def test_a_second_writer_exits_2_and_the_first_run_is_undisturbed(tmp_path, capsys, table):
    run_evolution(RunConfig(**CFG), tmp_path / "alone", export=False, progress=lambda s: None)
    run_dir = tmp_path / "run"
    first = _writer(run_dir, 2.0)
    try:
        assert first.stdout.readline().startswith("generation 0")
        assert main(["evolve", "--resume", str(run_dir)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"is being written by process {first.pid}" in err
        assert main(["evolve", "--run", str(run_dir), "--objectives",
                     "formula_symmetry"]) == 2
        assert f"process {first.pid}" in capsys.readouterr().err
        assert main(["show", str(run_dir)]) == 0  # readers take no lock
        assert first.poll() is None  # (still going)
        assert main(["gallery", str(run_dir), "-o", str(tmp_path / "site"), "-q",
                     "--workers", "1", "--max-shapes", "4", "--turntables", "0"]) == 0
        assert (tmp_path / "site" / "index.html").is_file()
        capsys.readouterr()
        rest = first.communicate(timeout=300)[0]
    finally:
        first.kill()
    assert first.returncode == 0 and rest.rstrip().endswith("done")
    assert table(run_dir) == table(tmp_path / "alone")


@pytest.mark.slow
def test_a_killed_writers_run_resumes_at_once(tmp_path, capsys, table):
    run_dir = tmp_path / "run"
    first = _writer(run_dir, 30.0)
    assert first.stdout.readline().startswith("generation 0")
    first.send_signal(signal.SIGKILL)
    first.wait()
    assert main(["evolve", "--resume", str(run_dir), "--workers", "1",
                 "--best-files", "0"]) == 0
    capsys.readouterr()
    run_evolution(RunConfig(**CFG), tmp_path / "alone", export=False, progress=lambda s: None)
    assert table(run_dir) == table(tmp_path / "alone")
