"""The executor interface, and the serial backend that runs tasks in the calling process.

An :class:`Executor` maps a picklable function over items and yields the results in input
order. Callers (file scoring, evolution, the gallery) only use this interface, so a backend
(the local spawned pool of :mod:`gielis.parallel.pool`, or a cluster one) can be swapped in
without touching them.
"""

from __future__ import annotations

import threading
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future
from typing import Any

__all__ = ["Executor", "SerialExecutor", "WorkersFailing", "call"]

#: ``on_crash(item, how)``: the result to give an item whose task killed its worker twice;
#: ``how`` says how the worker died ("killed by SIGSEGV", "exit code 3").
OnCrash = Callable[[Any, str], Any]
#: ``progress(done, total)``: called as each result is yielded.
Progress = Callable[[int, int], None]


_FEEDERS_LOCK = threading.Lock()


class WorkersFailing(RuntimeError):
    """Worker processes keep dying before finishing any task: not one task's fault."""


def call(fn: Callable, context: Any, item: Any) -> Any:
    """Run one task: ``fn(item)``, or ``fn(context, item)`` when a context is given.

    Parameters
    ----------
    fn : callable
        The task function.
    context : object or None
        Shared, read-only data for every task of one :meth:`Executor.map`; ``None`` for none.
    item : object
        This task's input.
    """
    return fn(item) if context is None else fn(context, item)


class Executor(ABC):
    """Runs one function over many items; results come back in input order.

    Use as a context manager (or call :meth:`close`) so that worker processes end with the
    work. One executor may run many :meth:`map` calls (an evolution maps once per
    generation over the same workers).
    """

    #: How many tasks run at once.
    workers: int = 1

    @abstractmethod
    def map(self, fn: Callable, items: Iterable[Any], *, context: Any = None,
            on_crash: OnCrash | None = None, progress: Progress | None = None
            ) -> Iterator[Any]:
        """Yield ``fn(item)`` (or ``fn(context, item)``) for each item, in input order.

        Parameters
        ----------
        fn : callable
            A module-level function (or a ``functools.partial`` of one): backends that run
            tasks elsewhere pickle it by name. It should return plain data (numbers, dicts,
            small dataclasses), never meshes or renderers.
        items : iterable
            The tasks' inputs; each is sent to a worker, so keep them light (a path, a
            genome).
        context : object, optional
            Heavy, read-only data every task needs (a parameter space, the measure names):
            sent to each worker once per map, not with every task, and passed as ``fn``'s
            first argument.
        on_crash : callable, optional
            ``on_crash(item, how)`` gives the result for an item whose task killed its
            worker, alone, twice. Without it such an item yields a :class:`Crashed`.
        progress : callable, optional
            ``progress(done, total)``, called as each result is yielded.

        Raises
        ------
        WorkersFailing
            When workers die many times in a row without finishing a task.
        Exception
            Whatever ``fn`` raised for an item, when that item's turn comes.
        """

    def submit(self, fn: Callable, item: Any, *, context: Any = None) -> Future:
        """Run ``fn(item)`` (or ``fn(context, item)``) on a worker; a Future of its result.

        Tasks submitted while others run wait their turn, first come first served, and
        run as :meth:`map` runs them (one worker each, a task that kills its worker
        retried alone; its result is then a :class:`Crashed`). A future cancelled before
        its task starts never runs. Use either ``submit`` or ``map`` at one time, not both
        from two threads.

        Parameters
        ----------
        fn : callable
            A module-level function, as for :meth:`map`.
        item : object
            The task's input.
        context : object, optional
            Passed as ``fn``'s first argument (it travels with the task here).

        Returns
        -------
        concurrent.futures.Future
            Its ``result()`` is what ``fn`` returned; its ``exception()`` what it raised.

        Examples
        --------
        >>> with SerialExecutor() as ex:
        ...     ex.submit(abs, -4).result()
        4
        """
        with _FEEDERS_LOCK:
            if getattr(self, "_feeder", None) is None:
                self._feeder = _Feeder(self)
        return self._feeder.submit(fn, context, item)

    def _end_submits(self) -> None:
        """Cancel the submitted tasks that have not started; wait for those running."""
        feeder = getattr(self, "_feeder", None)
        if feeder is not None:
            feeder.stop()

    def close(self) -> None:
        """End the workers; the executor cannot be used afterwards."""
        self._end_submits()  # a backend without workers has only the submit thread to end

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _run_packed(packed: tuple) -> tuple[bool, Any]:
    """Run one submitted task ``(fn, context, item)``; ``(ok, result or exception)``."""
    fn, context, item = packed
    try:
        return True, call(fn, context, item)
    except Exception as e:  # noqa: BLE001  (handed to the task's future)
        return False, e


def _crashed_packed(packed: tuple, how: str) -> tuple[bool, Any]:
    return True, Crashed(how)


class _Feeder:
    """Runs an executor's submitted tasks, in rounds of one task per worker, in a thread.

    Each round is one :meth:`Executor.map` over the tasks waiting (at most one per worker,
    so a task cancelled while others run is still dropped), so every backend's map gives
    ``submit`` its crash handling; the thread lives until the executor closes.
    """

    def __init__(self, ex: Executor):
        self.ex = ex
        self.lock = threading.Condition()
        self.waiting: deque = deque()
        self.thread: threading.Thread | None = None
        self.stopped = False

    def submit(self, fn: Callable, context: Any, item: Any) -> Future:
        fut: Future = Future()
        with self.lock:
            if self.stopped:
                raise RuntimeError("this executor is closed")
            self.waiting.append(((fn, context, item), fut))
            if self.thread is None:
                # One thread for the executor's life: a worker it starts is killed by the
                # kernel when the thread that started it ends (worker.watch_parent).
                self.thread = threading.Thread(target=self._run, daemon=True,
                                               name="gielis-submit")
                self.thread.start()
            self.lock.notify()
        return fut

    def _take(self) -> list:
        with self.lock:
            while not self.waiting and not self.stopped:
                self.lock.wait()
            batch = []
            while self.waiting and len(batch) < max(1, self.ex.workers):
                packed, fut = self.waiting.popleft()
                if fut.set_running_or_notify_cancel():
                    batch.append((packed, fut))
            return batch

    def _run(self) -> None:
        while True:
            batch = self._take()
            if not batch:
                if self.stopped:
                    return
                continue
            try:
                results = self.ex.map(_run_packed, [p for p, _ in batch],
                                      on_crash=_crashed_packed)
                for (_, fut), (ok, value) in zip(batch, results, strict=True):
                    if ok:
                        fut.set_result(value)
                    else:
                        fut.set_exception(value)
            except BaseException as e:  # noqa: BLE001  (the workers failed: every future hears it)
                for _, fut in batch:
                    if not fut.done():
                        fut.set_exception(e)

    def stop(self) -> None:
        with self.lock:
            self.stopped = True
            while self.waiting:
                self.waiting.popleft()[1].cancel()
            thread = self.thread
            self.lock.notify_all()
        if thread is not None and thread is not threading.current_thread():
            thread.join()


class Crashed:
    """The result of an item whose task killed its worker, when no ``on_crash`` was given.

    Parameters
    ----------
    how : str
        How the worker died, e.g. ``"killed by SIGSEGV"``.
    """

    __slots__ = ("how",)

    def __init__(self, how: str):
        self.how = how

    def __repr__(self) -> str:
        return f"Crashed({self.how!r})"

    def __eq__(self, other) -> bool:
        return isinstance(other, Crashed) and other.how == self.how

    def __hash__(self) -> int:
        return hash(("Crashed", self.how))


class SerialExecutor(Executor):
    """Runs every task in the calling process, one after another (``workers=1``).

    The process's own cached renderer is reused across tasks, so there is no start-up cost;
    a task that crashes the process ends it, as any in-process call would.
    """

    workers = 1

    def map(self, fn: Callable, items: Iterable[Any], *, context: Any = None,
            on_crash: OnCrash | None = None, progress: Progress | None = None
            ) -> Iterator[Any]:
        """Yield ``fn(item)`` for each item, in order (see :meth:`Executor.map`).

        Parameters
        ----------
        fn, items, context, on_crash, progress
            As for :meth:`Executor.map`; ``on_crash`` is never called here.
        """
        items = list(items)
        for done, item in enumerate(items, 1):
            result = call(fn, context, item)
            if progress is not None:
                progress(done, len(items))
            yield result

    def submit(self, fn: Callable, item: Any, *, context: Any = None) -> Future:
        """Run ``fn(item)`` now, in this process; a finished Future of its result.

        Parameters
        ----------
        fn, item, context
            As for :meth:`Executor.submit`.
        """
        fut: Future = Future()
        try:
            fut.set_result(call(fn, context, item))
        except Exception as e:  # noqa: BLE001  (handed to the future, as a worker's would be)
            fut.set_exception(e)
        return fut
