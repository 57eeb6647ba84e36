"""gielis.parallel: results in order, crashes retried alone then reported, workers that
keep dying stop the map, workers die with their parent, progress counts."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import parallel_tasks as tasks
import psutil
import pytest

from gielis.parallel import (
    Crashed,
    Executor,
    ProcessExecutor,
    SerialExecutor,
    WorkersFailing,
    make_executor,
)

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="module")
def pool():
    with ProcessExecutor(2) as ex:
        yield ex


def test_make_executor_picks_the_backend():
    assert isinstance(make_executor(1), SerialExecutor)
    with make_executor(3) as ex:
        assert isinstance(ex, ProcessExecutor) and isinstance(ex, Executor) and ex.workers == 3
        assert ex.pids() == []  # workers start on first use, not before
    with pytest.raises(ValueError, match="workers=0"):
        make_executor(0)


def test_results_come_in_input_order_and_match_serial(pool):
    items = list(range(40))
    got = list(pool.map(tasks.slow_square, items))
    assert got == [x * x for x in items] == list(SerialExecutor().map(tasks.slow_square, items))
    assert len(pool.pids()) == 2


@pytest.mark.parametrize("make", [SerialExecutor, lambda: ProcessExecutor(2)])
def test_progress_counts_each_result_once_in_order(make):
    calls = []
    with make() as ex:
        out = list(ex.map(tasks.square, range(7), progress=lambda d, n: calls.append((d, n))))
    assert out == [x * x for x in range(7)]
    assert calls == [(d, 7) for d in range(1, 8)]


def test_workers_are_kept_between_maps_and_the_context_is_sent_once_per_worker(pool, tmp_path):
    list(pool.map(tasks.square, range(4)))  # workers up, whichever test ran first
    before = set(pool.pids())
    assert len(before) == 2
    ctx = tasks.CountedContext(tmp_path, 100)
    for _ in range(3):
        assert list(pool.map(tasks.add_context, range(30), context=ctx)) == \
            [100 + x for x in range(30)]
    assert set(pool.pids()) == before
    unpickled = list(tmp_path.glob("unpickled-*"))
    assert 1 <= len(unpickled) <= 2  # once per worker for 90 tasks in three maps


def _runs(folder: Path, kind: str, n: int) -> list[tuple[int, float, float | None]]:
    out = []
    for f in sorted(folder.glob(f"{kind}-{n}-*")):
        lines = f.read_text().split()
        out.append((int(f.name.split("-")[3]), float(lines[0]),
                    float(lines[1]) if len(lines) > 1 else None))
    return out


@pytest.mark.parametrize("kind,how", [("exit", "exit code 3"), ("segv", "killed by SIGSEGV")])
def test_a_task_that_kills_its_worker_runs_twice_alone_then_is_reported(tmp_path, kind, how):
    items = [0, 1, 2, (kind, 3), 4, 5, 6, 7]
    crashes = []

    def on_crash(item, reason):
        crashes.append(item)
        return f"crashed: {reason}"

    with ProcessExecutor(2) as ex:
        got = list(ex.map(tasks.logged, items, context=str(tmp_path), on_crash=on_crash))
    assert got == [0, 1, 4, f"crashed: {how}", 16, 25, 36, 49]
    assert crashes == [(kind, 3)]
    runs = _runs(tmp_path, kind, 3)
    assert len(runs) == 2
    # the second run had the pool to itself: no other task ran while it did
    retry_start = runs[1][1]
    others = [r for n in (0, 1, 2, 4, 5, 6, 7) for r in _runs(tmp_path, "ok", n)]
    assert len(others) == 7  # every other task ran exactly once
    overlapping = [r for r in others if r[1] < retry_start + 0.01 and r[2] > retry_start]
    assert not overlapping


def test_a_task_that_kills_its_worker_once_gets_its_real_result(tmp_path):
    with ProcessExecutor(2) as ex:
        got = list(ex.map(tasks.logged, [1, ("once", 2), 3], context=str(tmp_path)))
    assert got == [1, 4, 9] and len(_runs(tmp_path, "once", 2)) == 2


def test_without_on_crash_a_crashed_item_yields_crashed(tmp_path):
    with ProcessExecutor(2) as ex:
        got = list(ex.map(tasks.logged, [1, ("exit", 2)], context=str(tmp_path)))
    assert got == [1, Crashed("exit code 3")]


@pytest.mark.slow
def test_workers_that_always_die_stop_the_map_with_a_clear_error():
    with ProcessExecutor(2, max_deaths=4) as ex:
        with pytest.raises(WorkersFailing, match=r"died 4 times in a row .*exit code 7.*"
                                                  r"one worker"):
            list(ex.map(tasks.always_dies, range(10)))
        # the executor is still usable afterwards
        assert list(ex.map(tasks.square, range(3))) == [0, 1, 4]


def test_a_task_exception_is_raised_in_its_turn(pool):
    got = []
    with pytest.raises(ValueError, match="bad item 3"):
        for x in pool.map(tasks.fails_on_three, range(8)):
            got.append(x)
    assert got == [0, 1, 2]
    assert list(pool.map(tasks.square, range(4))) == [0, 1, 4, 9]


def test_closed_executor_refuses_work():
    ex = ProcessExecutor(2)
    list(ex.map(tasks.square, range(4)))
    pids = ex.pids()
    ex.close()
    assert not any(psutil.pid_exists(p) and psutil.Process(p).status() != "zombie"
                   for p in pids)
    with pytest.raises(RuntimeError, match="closed"):
        ex.map(tasks.square, [1])


def _alive(procs: list[psutil.Process]) -> list[psutil.Process]:
    out = []
    for p in procs:
        try:
            if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


def _past_startup(p: psutil.Process) -> bool:
    # A worker starts its parent watch (a second thread) once Python and the modules its
    # parent's main script imports have loaded, which takes seconds on a loaded machine.
    try:
        return p.num_threads() >= 2
    except psutil.NoSuchProcess:
        return False


def _kill_and_watch(cmd: list[str], n_workers: int, cwd: Path, *, wait_ready: bool = True,
                    grace: float = 5.0, start_timeout: float = 180.0) -> list[psutil.Process]:
    """Start ``cmd``, wait for its workers, SIGKILL it; the descendants alive ``grace`` s on."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    everyone: list[psutil.Process] = []
    try:
        parent = psutil.Process(proc.pid)
        deadline = time.monotonic() + start_timeout
        while time.monotonic() < deadline:
            assert proc.poll() is None, proc.stderr.read().decode()
            workers = [c for c in parent.children(recursive=True)
                       if "spawn_main" in " ".join(c.cmdline())]
            if len(workers) >= n_workers and (
                    not wait_ready or all(_past_startup(w) for w in workers)):
                break
            time.sleep(0.05)
        else:
            pytest.fail("the workers never started")
        everyone = parent.children(recursive=True)  # the resource tracker too
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        deadline = time.monotonic() + grace
        while _alive(everyone) and time.monotonic() < deadline:
            time.sleep(0.1)
        return _alive(everyone)
    finally:
        for p in _alive(everyone):
            p.kill()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        proc.stderr.close()


def test_kill_9_of_the_parent_leaves_no_worker_alive(tmp_path):
    """Workers in the middle of a task exit within a few seconds of their parent's death."""
    left = _kill_and_watch([sys.executable, str(HERE / "orphan_parent.py"), str(tmp_path)],
                           2, HERE)
    assert len(list(tmp_path.glob("started-*"))) >= 1  # they were running tasks
    assert not left, [p.cmdline() for p in left]


@pytest.mark.slow
def test_a_worker_still_starting_when_its_parent_dies_exits_once_started(tmp_path):
    left = _kill_and_watch([sys.executable, str(HERE / "orphan_parent.py"), str(tmp_path)],
                           2, HERE, wait_ready=False, grace=60.0)
    assert not left, [p.cmdline() for p in left]


@pytest.mark.slow
def test_kill_9_of_gielis_score_leaves_no_worker_alive(tmp_path):
    import gielis

    star = gielis.preset("star").mesh(120)
    for i in range(40):
        gielis.export_mesh(star, tmp_path / f"s{i:02d}.stl")
    gielis_cmd = str(Path(sys.executable).with_name("gielis"))
    left = _kill_and_watch([gielis_cmd, "score", str(tmp_path), "--workers", "2", "--quiet"],
                           2, tmp_path)
    assert not left, [p.cmdline() for p in left]
