"""The local backend: a pool of spawned worker processes, each with its own pipe.

Why not ``concurrent.futures`` or ``multiprocessing.Pool``: a task that crashes its worker
(a segfault in a C++ mesh loader or in OSMesa) breaks a whole ``ProcessPoolExecutor``, and
every task then in flight fails with it, while ``Pool`` waits forever for the lost task.
Here each worker has its own pipe, so the parent knows which task a dead worker was
running: that task alone is retried on a fresh worker while nothing else runs (the first
death may have been another process's fault, memory running out say); if it kills its
worker again it is reported through ``on_crash`` and the batch goes on. Only a bounded
window of tasks is in flight or waiting to be yielded, which keeps memory flat over
thousands of tasks and lets results come back in input order.

Workers are *spawned*, never forked: a process that created an OSMesa context deadlocks a
forked child. They start inside :func:`gielis.render.worker_environment`, so that the OpenGL
platform and single-threaded libraries are set before they import anything, and they live
as long as the executor, so each keeps its renderer (``gielis.render.get_renderer``) for
every task it runs. They exit when the parent dies (:func:`gielis.parallel.worker.watch_parent`).
"""

from __future__ import annotations

import hashlib
import itertools
import multiprocessing
import os
import pickle
import signal
import weakref
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from multiprocessing.connection import wait
from typing import Any

from gielis.render import worker_environment

from .executor import Crashed, Executor, OnCrash, Progress, WorkersFailing
from .worker import worker_main

__all__ = ["ProcessExecutor", "MAX_DEATHS_IN_A_ROW"]

#: Worker deaths in a row, with no result in between, before a map gives up: workers that
#: die whatever they run (a script without ``if __name__ == "__main__":``, a broken install)
#: would otherwise be restarted for every task.
MAX_DEATHS_IN_A_ROW = 6
#: Seconds :meth:`ProcessExecutor.close` waits for a worker to finish before killing it.
_CLOSE_WAIT = 5.0
#: Tasks queued on one worker: the one it runs and the next, already in its pipe, so it
#: never waits for a busy parent to hand it work. A worker runs its tasks in order, so the
#: first unanswered one is the one it was running when it died.
_PER_WORKER = 2


class _Worker:
    """One spawned process, the parent's end of its pipe and the jobs it was sent."""

    __slots__ = ("proc", "conn", "jobs")

    def __init__(self, proc, conn):
        self.proc = proc
        self.conn = conn
        self.jobs: set[bytes] = set()

    def stop(self, wait_s: float = 0.0) -> None:
        """Ask the worker to exit; kill it if it has not after ``wait_s`` seconds."""
        if wait_s > 0 and self.proc.is_alive():
            try:
                self.conn.send(None)
            except OSError:  # already gone
                pass
            self.proc.join(wait_s)
        if self.proc.is_alive():
            self.proc.kill()
        self.proc.join()
        self.conn.close()


def _shutdown(workers: list[_Worker], wait_s: float) -> None:
    for w in workers:
        try:
            w.conn.send(None)
        except OSError:  # already gone
            pass
    for w in workers:
        w.stop(wait_s)
    workers.clear()


def _how(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            return f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"killed by signal {-exitcode}"
    return f"exit code {exitcode}"


class ProcessExecutor(Executor):
    """Tasks in ``workers`` spawned processes, started on first use and kept until closed.

    Parameters
    ----------
    workers : int
        Processes to run at once (>= 1).
    initializer : callable, optional
        Called in each worker, with ``initargs``, when it starts (a restarted worker too).
    initargs : tuple
        Arguments for ``initializer``; must pickle.
    window : int, optional
        Tasks in flight or finished but not yet yielded, at most (results come in input
        order, so one slow task holds back those after it); default ``16 * workers``.
    max_deaths : int
        Worker deaths in a row before :class:`WorkersFailing` is raised.

    Examples
    --------
    >>> import math
    >>> with ProcessExecutor(2) as ex:                       # doctest: +SKIP
    ...     list(ex.map(math.sqrt, [1, 4, 9]))
    [1.0, 2.0, 3.0]
    """

    def __init__(self, workers: int, *, initializer: Callable | None = None,
                 initargs: tuple = (), window: int | None = None,
                 max_deaths: int = MAX_DEATHS_IN_A_ROW):
        if int(workers) < 1:
            raise ValueError(f"workers={workers} must be >= 1")
        self.workers = int(workers)
        self.window = max(int(window or 16 * self.workers), self.workers)
        self.max_deaths = int(max_deaths)
        self._initializer = initializer
        self._initargs = tuple(initargs)
        self._ctx = multiprocessing.get_context("spawn")
        self._pool: list[_Worker] = []
        self._ids = itertools.count()
        self._closed = False
        # Workers end with the executor even if it is dropped without close().
        self._finalizer = weakref.finalize(self, _shutdown, self._pool, 0.0)

    # -- workers -------------------------------------------------------------------------
    def _start(self) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        proc = self._ctx.Process(target=worker_main, daemon=True, name="gielis-worker",
                                 args=(child, os.getpid(), self._initializer, self._initargs))
        with worker_environment():  # read by the child when it starts, before any import
            proc.start()
        child.close()
        w = _Worker(proc, parent)
        self._pool.append(w)
        return w

    def _free(self, queued: dict[_Worker, deque[int]], depth: int) -> _Worker | None:
        """Return a worker with fewer than ``depth`` tasks queued, started if need be."""
        for w in self._pool:
            if len(queued.get(w, ())) < depth:
                return w
        return self._start() if len(self._pool) < self.workers else None

    def _drop(self, w: _Worker) -> None:
        if w in self._pool:
            self._pool.remove(w)
        w.stop()

    def pids(self) -> list[int]:
        """Process ids of the live workers (for tests and diagnostics)."""
        return [w.proc.pid for w in self._pool if w.proc.is_alive()]

    # -- the map -------------------------------------------------------------------------
    def map(self, fn: Callable, items: Iterable[Any], *, context: Any = None,
            on_crash: OnCrash | None = None, progress: Progress | None = None
            ) -> Iterator[Any]:
        """Yield each item's result in input order (see :meth:`Executor.map`).

        Parameters
        ----------
        fn, items, context, on_crash, progress
            As for :meth:`Executor.map`. ``fn`` and ``context`` are pickled once here (an
            error pickling them is raised now) and sent once to each worker.
        """
        if self._closed:
            raise RuntimeError("this executor is closed")
        blob = pickle.dumps((fn, context), protocol=pickle.HIGHEST_PROTOCOL)
        key = hashlib.blake2b(blob, digest_size=16).digest()
        return _Run(self, list(items), key, blob, on_crash, progress).results()

    def close(self) -> None:
        """Ask the workers to exit, wait a little for each, then kill what is left.

        Submitted tasks that have not started are cancelled; running ones are waited for.
        """
        self._end_submits()
        self._closed = True
        _shutdown(self._pool, _CLOSE_WAIT)
        self._finalizer.detach()


class _Run:
    """The state of one map: what waits, what runs where, what is done but not yielded."""

    def __init__(self, ex: ProcessExecutor, items: list, key: bytes, blob: bytes,
                 on_crash: OnCrash | None, progress: Progress | None):
        self.ex, self.items, self.key, self.blob = ex, items, key, blob
        self.on_crash = on_crash or (lambda item, how: Crashed(how))
        self.progress = progress
        self.todo = deque(range(len(items)))
        self.retry: deque[int] = deque()  # killed its worker once: run again, alone
        self.retried: set[int] = set()
        self.queued: dict[_Worker, deque[int]] = {}  # per worker, in the order sent
        self.done: dict[int, tuple[bool, Any]] = {}
        self.deaths = 0

    def in_flight(self) -> int:
        return sum(len(q) for q in self.queued.values())

    def results(self) -> Iterator[Any]:
        n, nxt, finished = len(self.items), 0, False
        try:
            while nxt < n:
                self._dispatch()
                if self.queued:
                    self._collect()
                while nxt in self.done:
                    ok, value = self.done.pop(nxt)
                    nxt += 1
                    if not ok:
                        raise value
                    if self.progress is not None:
                        self.progress(nxt, n)
                    yield value
            finished = True
        finally:
            if not finished:
                # Interrupted (Ctrl-C, a task's exception, the caller stopped reading): do
                # not wait for the running tasks, whose results nobody will read.
                for w in list(self.queued):
                    self.ex._drop(w)

    def _send(self, w: _Worker, i: int) -> None:
        self.queued.setdefault(w, deque()).append(i)
        try:
            if self.key not in w.jobs:
                w.conn.send(("job", self.key, self.blob))
                w.jobs.add(self.key)
            w.conn.send(("task", next(self.ex._ids), self.key, self.items[i]))
        except OSError:  # the worker is already dead: _collect sees it
            pass

    def _dispatch(self) -> None:
        if self.retry:
            if not self.queued:
                self._send(self.ex._free(self.queued, 1), self.retry.popleft())
            return
        while self.todo and self.in_flight() + len(self.done) < self.ex.window:
            # Every worker gets a task before any gets a second one, and near the end no
            # task is queued behind another: it goes to whichever worker is free first.
            w = self.ex._free(self.queued, 1)
            if w is None and len(self.todo) > self.ex.workers:
                w = self.ex._free(self.queued, _PER_WORKER)
            if w is None:
                return
            self._send(w, self.todo.popleft())

    def _collect(self) -> None:
        ends = {}
        for w in self.queued:
            ends[w.conn] = w
            ends[w.proc.sentinel] = w
        for ready in wait(list(ends)):
            w = ends[ready]
            if w not in self.queued:
                continue  # both its pipe and its sentinel were ready
            while w in self.queued:  # read all it sent before it died, if it did
                if not w.conn.poll():
                    if not w.proc.is_alive():
                        self._died(w)
                    break
                try:
                    _, ok, value = w.conn.recv()
                except (EOFError, OSError):  # its end closed: it died
                    self._died(w)
                    break
                q = self.queued[w]
                self.done[q.popleft()] = (ok, value)
                if not q:
                    del self.queued[w]
                self.deaths = 0

    def _died(self, w: _Worker) -> None:
        q = self.queued.pop(w)
        i = q.popleft()  # the task it was running; the others never started
        self.todo.extendleft(reversed(q))
        w.proc.join(2.0)  # its pipe may close a moment before it has an exit code
        how = _how(w.proc.exitcode)
        self.ex._drop(w)
        self.deaths += 1
        if self.deaths >= self.ex.max_deaths:
            raise WorkersFailing(
                f"worker processes died {self.deaths} times in a row without finishing a "
                f"task (last: {how}); run with one worker to see the error (a script using "
                "workers needs an `if __name__ == \"__main__\":` guard)")
        if i in self.retried:
            self.done[i] = (True, self.on_crash(self.items[i], how))
        else:
            self.retried.add(i)
            self.retry.append(i)
