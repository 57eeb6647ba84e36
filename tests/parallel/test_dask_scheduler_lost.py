"""A scheduler that goes away mid-run: one clear line, the store intact, --resume finishes."""

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip("distributed")

from gielis.cli.main import main  # noqa: E402
from gielis.evolve.store import RunStore  # noqa: E402

BIN = Path(sys.executable).parent
ARGS = ["--pop", "8", "--generations", "4", "--seed", "4", "--resolution", "24",
        "--objectives", "view_complexity,formula_symmetry"]
#: What a user gives `dask worker` (README, "On a Dask cluster").
WORKER_ENV = {"PYOPENGL_PLATFORM": "osmesa", "LP_NUM_THREADS": "0", "OMP_NUM_THREADS": "1"}


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.kill()
    proc.wait(30)


class _Cluster:
    """`dask scheduler` and one `dask worker`, as a user starts them."""

    def __init__(self, log_dir: Path, name: str):
        port = _free_port()
        self.address = f"tcp://127.0.0.1:{port}"
        self.scheduler = subprocess.Popen(
            [str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
             "--no-dashboard"], stdout=subprocess.DEVNULL,
            stderr=open(log_dir / f"{name}-scheduler.log", "w"))  # noqa: SIM115
        self.worker = subprocess.Popen(
            [str(BIN / "dask"), "worker", self.address, "--nworkers", "1", "--nthreads", "1",
             "--no-dashboard"], env={**os.environ, **WORKER_ENV}, stdout=subprocess.DEVNULL,
            stderr=open(log_dir / f"{name}-worker.log", "w"))  # noqa: SIM115
        with distributed.Client(self.address, timeout=60) as c:
            c.wait_for_workers(1, timeout=120)

    def stop(self) -> None:
        _stop(self.worker)
        _stop(self.scheduler)


def _rows(run_dir):
    with RunStore(run_dir / "run.sqlite") as st:
        return [(r["generation"], r["idx"], r["key"], r["valid"], r["objectives"],
                 tuple(sorted(r["measures"].items()))) for r in st.evaluations()]


def _gielis(*args) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "gielis", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


@pytest.mark.slow
def test_a_scheduler_that_goes_away_stops_the_run_and_resume_finishes(tmp_path):
    run = tmp_path / "run"
    first = _Cluster(tmp_path, "first")
    try:
        proc = _gielis("evolve", *ARGS, "--dask", first.address, "--run", str(run))
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and proc.poll() is None:
            if (run / "run.sqlite").exists() and len(_rows(run)) >= 8:
                break
            time.sleep(0.5)
        assert proc.poll() is None, "the run ended before the scheduler could be killed"
        stored_before = len(_rows(run))
        assert 8 <= stored_before < 40
        first.scheduler.send_signal(signal.SIGKILL)
        t0 = time.monotonic()
        out, err = proc.communicate(timeout=120)
        waited = time.monotonic() - t0
    finally:
        first.stop()
    assert proc.returncode != 0, out
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert "Traceback" not in err, err
    errors = [ln for ln in lines if ln.startswith("gielis evolve: error")]
    assert len(errors) == 1, err
    assert first.address in errors[0] and "--resume" in errors[0], errors[0]
    assert waited < 120
    # the store is intact: what was stored stays, each evaluation once
    rows = _rows(run)
    assert len(rows) >= stored_before
    assert len({(g, i) for g, i, *_ in rows}) == len(rows)

    second = _Cluster(tmp_path, "second")
    try:
        proc = _gielis("evolve", "--resume", str(run), "--dask", second.address)
        out, err = proc.communicate(timeout=600)
    finally:
        second.stop()
    assert proc.returncode == 0, err
    resumed = _rows(run)
    assert len(resumed) == 8 * 5  # the initial population and 4 generations, each once
    assert len({(g, i) for g, i, *_ in resumed}) == len(resumed)

    assert main(["evolve", *ARGS, "--workers", "2", "--run", str(tmp_path / "pool")]) == 0
    assert resumed == _rows(tmp_path / "pool")
