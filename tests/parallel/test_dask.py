"""The Dask backend: the same results as the local pool, and no loss when a worker dies."""

import os
import signal
import threading
import time
from pathlib import Path

import pytest

distributed = pytest.importorskip("distributed")

from gielis.parallel import Crashed, make_executor, use_cluster  # noqa: E402
from gielis.parallel.dask import ClusterLost, DaskExecutor, parse_address  # noqa: E402


def _square(x):
    return x * x


def _slow_square(x):
    time.sleep(0.05)
    return (x * x, os.getpid())


def _with_context(ctx, x):
    return ctx["k"] * x


def _env(_):
    return os.environ.get("PYOPENGL_PLATFORM"), os.environ.get("LP_NUM_THREADS")


def _boom(x):
    if x == 3:
        raise ValueError("three is bad")
    return x


def _die_on_7(x):
    if x == 7:
        os._exit(3)
    return x


@pytest.fixture(scope="module")
def cluster():
    with DaskExecutor("local:2") as ex:
        yield ex


def test_parse_address_names_the_bad_value():
    assert parse_address("local:3") == ("local", 3)
    for bad in ("local:0", "local:x", "8786", "tcp://"):
        with pytest.raises(ValueError, match="dask cluster"):
            parse_address(bad)


def test_use_cluster_routes_make_executor_to_dask():
    with use_cluster("local:1"):
        ex = make_executor(2)
        try:
            assert isinstance(ex, DaskExecutor)
            assert list(ex.map(_square, [1, 2, 3])) == [1, 4, 9]
        finally:
            ex.close()
        assert not isinstance(make_executor(1), DaskExecutor)  # in-process stays so
    assert not isinstance(make_executor(2), DaskExecutor)


def test_an_unreachable_scheduler_is_one_clear_error():
    with pytest.raises(ClusterLost, match="tcp://127.0.0.1:9"):
        DaskExecutor("tcp://127.0.0.1:9")


def test_results_in_order_equal_the_local_pool(cluster):
    items = list(range(50))
    with make_executor(2) as pool:
        local = list(pool.map(_with_context, items, context={"k": 3}))
    assert list(cluster.map(_with_context, items, context={"k": 3})) == local
    assert cluster.workers == 2


def test_workers_get_the_render_environment(cluster):
    got = set(cluster.map(_env, range(8)))
    assert got == {("osmesa", "0")}


def test_a_task_error_is_raised_at_its_turn(cluster):
    it = cluster.map(_boom, range(6))
    assert [next(it) for _ in range(3)] == [0, 1, 2]
    with pytest.raises(ValueError, match="three is bad"):
        next(it)


def test_progress_counts_every_item(cluster):
    seen = []
    list(cluster.map(_square, range(10), progress=lambda d, n: seen.append((d, n))))
    assert seen == [(i, 10) for i in range(1, 11)]


@pytest.mark.slow
def test_an_item_that_kills_its_worker_is_reported_and_the_rest_finish(cluster):
    out = list(cluster.map(_die_on_7, range(10), on_crash=lambda item, how: ("crashed", item)))
    assert out == [0, 1, 2, 3, 4, 5, 6, ("crashed", 7), 8, 9]
    out = list(cluster.map(_die_on_7, [7]))
    assert isinstance(out[0], Crashed)


def _marked(folder, x):
    """Square ``x`` slowly, leaving a file when it starts and another when it ends."""
    mark = f"{x}-{os.getpid()}-{time.monotonic_ns()}"
    (Path(folder) / f"start-{mark}").touch()
    time.sleep(0.1)
    (Path(folder) / f"end-{mark}").touch()
    return x * x, os.getpid()


@pytest.mark.slow
def test_killing_a_worker_mid_map_loses_nothing_and_repeats_nothing(tmp_path):
    """Bug guarded: a worker's death losing its items, or repeating items that had already
    finished on a surviving worker (an item finished twice). The marks each task leaves show
    that the kill landed (the killed worker had started items and is gone) and that every
    item finished once on a live worker, the one whose answer came back.
    """
    with DaskExecutor("local:2", batch=2) as ex:
        pids = sorted(ex._client.run(os.getpid).values())
        victim = pids[0]

        def kill_one():
            deadline = time.monotonic() + 120
            while not list(tmp_path.glob(f"end-*-{victim}-*")) and time.monotonic() < deadline:
                time.sleep(0.02)  # kill it once it has finished an item and is on the next
            os.kill(victim, signal.SIGKILL)

        t = threading.Thread(target=kill_one)
        t.start()
        out = list(ex.map(_marked, range(60), context=str(tmp_path)))
        t.join()
    assert [v for v, _ in out] == [x * x for x in range(60)]  # every item once, in order
    assert len(out) == 60
    with pytest.raises(ProcessLookupError):
        os.kill(victim, 0)  # the kill landed
    started = [f.name.split("-")[1:3] for f in tmp_path.glob("start-*")]
    ended = [f.name.split("-")[1:3] for f in tmp_path.glob("end-*")]
    assert any(pid == str(victim) for _, pid in started)  # it was working when it died
    per_item = {}
    for x, pid in ended:
        per_item.setdefault(int(x), []).append(int(pid))
    assert sorted(per_item) == list(range(60))
    # an item may finish twice only when its first run was on the killed worker, whose
    # held results die with it (Dask recomputes them: seen here for item 0); nothing a
    # surviving worker finished runs again, and each answer is from that item's last run
    for x, ran_on in per_item.items():
        assert ran_on.count(out[x][1]) == 1, (x, ran_on)
        assert all(pid == victim for pid in ran_on if pid != out[x][1]), (x, ran_on, victim)
