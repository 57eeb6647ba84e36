"""gielis.parallel: the one worker pool behind file scoring, evolution and the gallery.

Callers see an :class:`Executor`: ``map(fn, items, context=, on_crash=, progress=)`` yields
results in input order, ``submit(fn, item)`` returns a ``concurrent.futures.Future`` (for
work whose results are waited on one by one, such as the pictures of an interactive run),
``close()`` (or a ``with`` block) ends the workers. Backends:

- :class:`SerialExecutor` runs tasks in the calling process (``workers=1``);
- :class:`ProcessExecutor` runs them in spawned worker processes, each set up once
  (OpenGL platform, one thread per library) and keeping its renderer for its life; a task
  that kills its worker is retried alone, then reported through ``on_crash``; workers exit
  when their parent dies.

:func:`make_executor` picks one for a worker count. A third backend,
:class:`gielis.parallel.dask.DaskExecutor`, runs the same maps on a Dask cluster: inside
``with use_cluster("local:4")`` (or ``"tcp://HOST:8786"``) every :func:`make_executor` call
for more than one worker returns it, so callers stay as they are (``--dask`` on the
command line). Dask is an optional extra: ``pip install 'gielis[dask]'``. This package sits above
:mod:`gielis.render` (whose :func:`~gielis.render.worker_environment` it starts workers in)
and below everything that runs batches.
"""

from __future__ import annotations

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

import contextlib
import importlib
from collections.abc import Callable, Iterator

from .executor import Crashed, Executor, SerialExecutor, WorkersFailing
from .pool import MAX_DEATHS_IN_A_ROW, ProcessExecutor

__all__ = ["Crashed", "Executor", "MAX_DEATHS_IN_A_ROW", "ProcessExecutor", "SerialExecutor",
           "WorkersFailing", "make_executor", "use_cluster", "current_cluster", "DASK_HINT"]

#: What to install when ``--dask`` is asked for without Dask.
DASK_HINT = "Dask is not installed: pip install 'gielis[dask]' (or pip install distributed)"

_CLUSTER: list[str] = []


@contextlib.contextmanager
def use_cluster(spec: str | None) -> Iterator[None]:
    """Run every multi-worker map inside the block on the Dask cluster ``spec``.

    Parameters
    ----------
    spec : str or None
        ``local:N`` (a local cluster of N worker processes, started for each executor) or
        a scheduler address such as ``tcp://HOST:8786``; None changes nothing.

    Raises
    ------
    ValueError
        For a spec that is neither (checked on entry).
    """
    if spec is None:
        yield
        return
    _parse(spec)
    _CLUSTER.append(spec)
    try:
        yield
    finally:
        _CLUSTER.pop()


def current_cluster() -> str | None:
    """Return the Dask cluster of the innermost :func:`use_cluster` block, or None."""
    return _CLUSTER[-1] if _CLUSTER else None


def _parse(spec: str):
    # the same rules as gielis.parallel.dask.parse_address, without importing Dask
    spec = str(spec).strip()
    if spec.startswith("local:"):
        n = spec[len("local:"):]
        if n.isdigit() and int(n) >= 1:
            return
        raise ValueError(f"dask cluster {spec!r}: local:N needs a whole number N >= 1")
    if "://" in spec and spec.split("://", 1)[1]:
        return
    raise ValueError(f"dask cluster {spec!r} is not local:N or a scheduler address such as "
                     "tcp://HOST:8786")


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
    if _CLUSTER:
        try:
            # Dask is an optional extra: loaded only when a cluster was asked for
            dask = importlib.import_module("gielis.parallel.dask")
        except ImportError as e:
            raise WorkersFailing(DASK_HINT) from e
        return dask.DaskExecutor(_CLUSTER[-1], initializer=initializer, initargs=initargs)
    return ProcessExecutor(int(workers), initializer=initializer, initargs=initargs,
                           window=window)
