"""Executor.submit: futures on every backend, errors and crashes in the future, cancels."""

from __future__ import annotations

import time

import parallel_tasks as tasks
import pytest

from gielis.parallel import Crashed, ProcessExecutor, SerialExecutor


@pytest.fixture(scope="module")
def pool():
    with ProcessExecutor(2) as ex:
        yield ex


@pytest.mark.parametrize("backend", ["serial", "process"])
def test_submitted_tasks_give_their_results_and_errors(backend, pool):
    ex = SerialExecutor() if backend == "serial" else pool
    futs = [ex.submit(tasks.square, x) for x in range(7)]
    bad = ex.submit(tasks.fails_on_three, 3)
    assert [f.result(timeout=300) for f in futs] == [x * x for x in range(7)]
    with pytest.raises(ValueError, match="bad item 3"):
        bad.result(timeout=300)


def test_a_task_that_kills_its_worker_gives_a_crashed_result(tmp_path, pool):
    ex = pool
    dead = ex.submit(tasks.logged, ("exit", 1), context=str(tmp_path))
    fine = ex.submit(tasks.logged, 4, context=str(tmp_path))
    assert fine.result(timeout=300) == 16
    assert dead.result(timeout=300) == Crashed("exit code 3")
    assert list(tmp_path.glob("exit-1-*"))  # it did run (map retries it alone first)


def test_a_task_cancelled_before_it_starts_never_runs(tmp_path, pool):
    ex = pool
    ex.submit(tasks.square, 0).result(timeout=300)  # workers up
    running = [ex.submit(tasks.logged, n, context=str(tmp_path)) for n in (1, 2)]
    time.sleep(0.01)
    waiting = [ex.submit(tasks.logged, n, context=str(tmp_path)) for n in (3, 4, 5)]
    cancelled = [f.cancel() for f in waiting]
    assert [f.result(timeout=300) for f in running] == [1, 4]
    assert [f.result(timeout=300) for f, c in zip(waiting, cancelled, strict=True) if not c] \
        == [n * n for n, c in zip((3, 4, 5), cancelled, strict=True) if not c]
    ran = {int(p.name.split("-")[1]) for p in tmp_path.glob("ok-*")}
    for n, c in zip((3, 4, 5), cancelled, strict=True):
        assert (n in ran) != c  # cancelled ones did not run; the others did


def test_close_cancels_what_has_not_started():
    ex = ProcessExecutor(1)
    first = ex.submit(tasks.slow_square, 4)
    rest = [ex.submit(tasks.square, x) for x in range(5)]
    first.result(timeout=300)
    ex.close()
    assert all(f.cancelled() or f.done() for f in rest)


def test_workers_started_for_submits_outlive_the_round():
    """Bug guarded (CI, 2026-12-18): the thread that ran submitted tasks ended when nothing
    waited, and the kernel killed every worker it had started (workers die with the thread
    that started them), so the next task met a dead pool: "killed by SIGKILL"."""
    with ProcessExecutor(2) as ex:
        assert [ex.submit(tasks.square, x).result(timeout=300) for x in (2, 3)] == [4, 9]
        pids = ex.pids()
        time.sleep(1.5)  # the old thread ended here, idle
        assert ex.pids() == pids and len(pids) >= 1
        assert ex.submit(tasks.square, 5).result(timeout=300) == 25
        assert ex.pids() == pids  # the same workers ran it: none had died
