"""Running one function over many items in spawned worker processes, results in input order.

Why not ``Pool.imap``: a file that crashes its worker (a segfault in a C++ loader or in
OSMesa) breaks a whole ``concurrent.futures`` pool, and every file then in flight fails with
it. Here a broken pool is rebuilt and the files that were in flight are re-run one at a
time, so only the file that really crashes is reported, and the rest of the batch goes on.
Only a bounded window of tasks is in flight, which keeps memory flat for thousands of files
and lets results come back in input order without holding them all.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

__all__ = ["ordered_map", "CRASH_REASON", "WorkersFailing"]

CRASH_REASON = "the worker process crashed while scoring this file"

#: Pools broken in a row with no result in between before giving up: workers that die
#: whatever they run (a main module without ``if __name__ == "__main__"``, a broken
#: install) would otherwise be respawned for every file.
_MAX_BROKEN_IN_A_ROW = 6


class WorkersFailing(RuntimeError):
    """The worker processes die before finishing any task: not one file's fault."""


def _init_worker() -> None:
    # The OpenGL and thread settings came with the environment (render.worker_environment).
    # Ctrl-C is the parent's to handle (it saves what was scored); workers just stop when
    # the pool shuts down, instead of each printing a traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _new_pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_init_worker)


def ordered_map(func: Callable[[Any], Any], items: Iterable[Any], *, workers: int,
                on_crash: Callable[[Any, str], Any], window: int | None = None
                ) -> Iterator[Any]:
    """Yield ``func(item)`` for each item, in input order, computed in ``workers`` processes.

    ``func`` must be picklable (a module-level function or a ``functools.partial`` of one).
    Processes are *spawned*: a process that created an OSMesa context deadlocks a forked
    pool (DESIGN.md). ``on_crash(item, reason)`` gives the result for an item whose worker
    died while running it alone. At most ``window`` (default ``4 * workers``) items are in
    flight or waiting to be yielded.
    """
    from gielis.render import worker_environment

    with worker_environment():
        yield from _ordered_map(func, list(items), workers, on_crash, window or 4 * workers)


def _ordered_map(func, items: list, workers: int, on_crash, window: int) -> Iterator[Any]:
    queue = deque(range(len(items)))
    solo: deque[int] = deque()  # in flight when a worker died: re-run alone to find which
    results: dict[int, Any] = {}
    nxt = 0
    pool = _new_pool(workers)
    inflight: dict[Future, int] = {}
    finished = False
    broken_in_a_row = 0
    try:
        while nxt < len(items):
            if solo:
                if not inflight:
                    i = solo.popleft()
                    inflight[pool.submit(func, items[i])] = i
            else:
                while queue and len(inflight) + len(results) < window:
                    i = queue.popleft()
                    inflight[pool.submit(func, items[i])] = i
            if inflight:
                alone = len(inflight) == 1
                done, _ = wait(inflight, return_when=FIRST_COMPLETED)
                crashed = []
                for f in done:
                    i = inflight.pop(f)
                    try:
                        results[i] = f.result()
                        broken_in_a_row = 0
                    except BrokenProcessPool:
                        crashed.append(i)
                if crashed:
                    broken_in_a_row += 1
                    if broken_in_a_row >= _MAX_BROKEN_IN_A_ROW:
                        raise WorkersFailing(
                            f"worker processes died {broken_in_a_row} times in a row without "
                            "finishing a file; run with one worker to see the error (a script "
                            "using workers needs an `if __name__ == \"__main__\":` guard)")
                    crashed += list(inflight.values())
                    inflight.clear()
                    if alone:
                        results[crashed[0]] = on_crash(items[crashed[0]], CRASH_REASON)
                    else:
                        solo.extend(sorted(crashed))
                    pool.shutdown(wait=False, cancel_futures=True)
                    pool = _new_pool(workers)
            while nxt in results:
                yield results.pop(nxt)
                nxt += 1
        finished = True
    finally:
        # After an interruption do not wait for running files: the caller wants to save
        # what it has and stop.
        pool.shutdown(wait=finished, cancel_futures=True)
