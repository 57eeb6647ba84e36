"""gielis.parallel: the one worker pool behind file scoring, evolution and the gallery.

Callers see an :class:`Executor`: ``map(fn, items, context=, on_crash=, progress=)`` yields
results in input order, ``close()`` (or a ``with`` block) ends the workers. Backends:

- :class:`SerialExecutor` runs tasks in the calling process (``workers=1``);
- :class:`ProcessExecutor` runs them in spawned worker processes, each set up once
  (OpenGL platform, one thread per library) and keeping its renderer for its life; a task
  that kills its worker is retried alone, then reported through ``on_crash``; workers exit
  when their parent dies.

:func:`make_executor` picks one for a worker count. A new backend (a Dask cluster, say)
implements :class:`Executor` and callers stay as they are. This package sits above
:mod:`gielis.render` (whose :func:`~gielis.render.worker_environment` it starts workers in)
and below everything that runs batches.
"""

from __future__ import annotations

from collections.abc import Callable

from .executor import Crashed, Executor, SerialExecutor, WorkersFailing
from .pool import MAX_DEATHS_IN_A_ROW, ProcessExecutor

__all__ = ["Crashed", "Executor", "MAX_DEATHS_IN_A_ROW", "ProcessExecutor", "SerialExecutor",
           "WorkersFailing", "make_executor"]


def make_executor(workers: int, *, initializer: Callable | None = None,
                  initargs: tuple = (), window: int | None = None) -> Executor:
    """Return the executor for ``workers``: this process for 1, spawned processes for more.

    Parameters
    ----------
    workers : int
        How many tasks to run at once (>= 1).
    initializer : callable, optional
        Called once in each spawned worker with ``initargs`` (not for ``workers=1``: the
        calling process is already set up).
    initargs : tuple
        Arguments for ``initializer``.
    window : int, optional
        For spawned workers: tasks in flight or done but not yet yielded, at most (see
        :class:`ProcessExecutor`).

    Returns
    -------
    Executor

    Raises
    ------
    ValueError
        For ``workers < 1``.

    Examples
    --------
    >>> with make_executor(1) as ex:
    ...     list(ex.map(abs, [-1, 2, -3]))
    [1, 2, 3]
    """
    if int(workers) < 1:
        raise ValueError(f"workers={workers} must be >= 1")
    if int(workers) == 1:
        return SerialExecutor()
    return ProcessExecutor(int(workers), initializer=initializer, initargs=initargs,
                           window=window)
