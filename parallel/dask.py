"""The Dask backend: the same :class:`Executor` on a Dask cluster, local or remote.

``--dask local:N`` starts a local cluster of N worker processes; ``--dask tcp://HOST:PORT``
joins a scheduler people already run (``dask scheduler``, then ``dask worker`` on each
machine). Callers do not change: they get an :class:`Executor` from
:func:`gielis.parallel.make_executor` and map over it.

How it keeps the work light and the results true:

- Each Dask worker is set up once by a worker plugin: the render environment
  (``PYOPENGL_PLATFORM`` and one thread per library, :data:`gielis.render.WORKER_ENV`, values
  already set on the worker win) before anything imports OpenGL, then the caller's
  initializer. A worker runs one task at a time and keeps its renderer for its life
  (``gielis.render.get_renderer`` caches one per process).
- The plugin also takes back what a Dask worker costs beside its task
  (benchmarks/RESULTS.md, "Dask overhead"): the nanny starts workers with
  ``MALLOC_TRIM_THRESHOLD_=65536``, which fixes glibc's mmap threshold at 128 KiB, so every
  large array of a render is a fresh, zeroed mapping (+35 % CPU per evaluation); the plugin
  sets glibc's thresholds back to their grown values (:func:`malloc_defaults`; local clusters
  are started without the variable). And the worker's statistical profiler (a stack sample
  of the task thread every 10 ms) and event-loop tick (every 20 ms) take the GIL from the
  task: the plugin stops the one and slows the other (:data:`QUIET`).
- A map's ``context`` (the parameter space, the measure names) is scattered to every worker
  once per map; ``fn`` and items travel with the tasks, and items go in batches so that the
  per-task overhead of Dask (about a millisecond) stays small beside a render. Batches
  shrink towards the end of a map (each a quarter of the remaining items' share per worker,
  down to one item), so that no worker idles while another finishes a long last batch.
- Workers return numbers; results are yielded in input order.
- A worker that dies mid-task: Dask reruns its tasks on another worker (its nanny restarts
  it). A batch that kills workers again and again (``KilledWorker``) is split and each item
  run alone, so one bad item is reported through ``on_crash`` and the rest finish. Each
  item's result reaches the caller once, so nothing is stored twice.
- The scheduler going away ends the map with :class:`ClusterLost`, a
  :class:`~gielis.parallel.WorkersFailing` that names the address; a run continues later
  with ``--resume``.
"""

from __future__ import annotations

import ctypes
import logging
import math
import os
import sys
import uuid
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import CancelledError
from typing import Any

import dask
from distributed import Client, KilledWorker, LocalCluster
from distributed.diagnostics.plugin import WorkerPlugin

from gielis.render import WORKER_ENV, worker_environment
from gielis.shapes.errors import GielisError, ParameterError

from . import _parse
from .executor import Crashed, Executor, OnCrash, Progress, WorkersFailing, call

__all__ = ["DaskExecutor", "ClusterLost", "FilesNotShared", "parse_address", "batches",
           "malloc_defaults", "QUIET"]

#: Items per task at most; fewer when there are few items for the workers.
MAX_BATCH = 16
#: Seconds to wait for a scheduler to answer before saying it cannot be reached.
CONNECT_TIMEOUT = 10
#: A worker's periodic callbacks the plugin changes: name -> new period in ms (0: stopped).
#: The profiler samples the task thread's stack for the dashboard, which gielis never reads;
#: the tick only watches for a blocked event loop (it warns after 3 s, so 1 s is enough).
QUIET = {"profile": 0, "profile-cycle": 0, "tick": 1000}
#: What a local cluster is started with: no profiler, no ``MALLOC_TRIM_THRESHOLD_``.
_LOCAL_CONFIG = {"distributed.worker.profile.enabled": False,
                 "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
                 # a task that killed two workers is reported (then its items run alone), as
                 # the local pool does: Dask's default 3 retries restart four workers per
                 # crashing batch, and that churn once left a map waiting on a lost result
                 "distributed.scheduler.allowed-failures": 1}
#: What a map sees when the scheduler goes away: the connection's errors, or each pending
#: future cancelled by the client ("scheduler-connection-lost").
_LOST = (OSError, TimeoutError, CancelledError)
#: glibc's mallopt parameters, and the values its dynamic thresholds grow to on 64-bit.
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
_MMAP_MAX = 32 * 1024 * 1024


class ClusterLost(WorkersFailing, GielisError):
    """The Dask scheduler (or every worker) went away, or cannot be reached."""


class FilesNotShared(WorkersFailing, ParameterError):
    """The Dask workers cannot read the files they were asked to score."""


def parse_address(spec: str) -> tuple[str, int | str]:
    """Read a ``--dask`` value: ``local:N`` or a scheduler address.

    Parameters
    ----------
    spec : str
        ``local:N`` (N worker processes on this machine) or ``tcp://HOST:PORT`` (an address
        any Dask client accepts: ``tls://`` and ``ucx://`` too).

    Returns
    -------
    tuple
        ``("local", N)`` or ``("remote", address)``.

    Raises
    ------
    ValueError
        For anything else, naming the value.

    Examples
    --------
    >>> parse_address("local:2")
    ('local', 2)
    >>> parse_address("tcp://10.0.0.5:8786")
    ('remote', 'tcp://10.0.0.5:8786')
    """
    spec = str(spec).strip()
    _parse(spec)  # raises ValueError naming the value
    if spec.startswith("local:"):
        return "local", int(spec[len("local:"):])
    return "remote", spec


def batches(n: int, workers: int, limit: int = MAX_BATCH) -> list[tuple[int, int]]:
    """Split ``n`` items into ``(start, stop)`` batches that shrink towards the end.

    Each batch takes a quarter of the remaining items' share per worker (at most ``limit``,
    at least one), so the first batches keep the per-task overhead small and the last ones
    are single items, handed to whichever worker is free first.

    Parameters
    ----------
    n : int
        Items in the map.
    workers : int
        Workers sharing them.
    limit : int
        Items per batch at most.

    Returns
    -------
    list of tuple
        Consecutive ``(start, stop)`` spans covering ``range(n)``.

    Examples
    --------
    >>> [stop - start for start, stop in batches(40, 2)]
    [5, 5, 4, 4, 3, 3, 2, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1, 1]
    """
    out, start = [], 0
    while start < n:
        size = max(1, min(int(limit), math.ceil((n - start) / (4 * max(1, workers)))))
        out.append((start, min(n, start + size)))
        start += size
    return out


def malloc_defaults() -> bool:
    """Give this process glibc's grown malloc thresholds (undo ``MALLOC_TRIM_THRESHOLD_``).

    A Dask nanny starts its worker with ``MALLOC_TRIM_THRESHOLD_=65536`` (to hand freed memory
    back to the system quickly). Setting it also stops glibc from raising its mmap threshold
    as large blocks are freed, so each array above 128 KiB (a view stack, a depth image) is
    mapped afresh and zero-filled page by page: an evaluation cost 35 % more CPU. This sets
    the mmap threshold to the largest value glibc would grow it to (32 MiB) and the trim
    threshold to twice that, as glibc itself would.

    Returns
    -------
    bool
        True when glibc took the values; False elsewhere (no glibc: nothing to undo).
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None)
        return bool(libc.mallopt(_M_MMAP_THRESHOLD, _MMAP_MAX)
                    and libc.mallopt(_M_TRIM_THRESHOLD, 2 * _MMAP_MAX))
    except (OSError, AttributeError):  # not glibc
        return False


def _quiet(worker) -> None:
    callbacks = getattr(worker, "periodic_callbacks", None) or {}
    for name, ms in QUIET.items():
        pc = callbacks.get(name)
        if pc is None:
            continue
        if ms:
            pc.callback_time = ms
        else:
            pc.stop()


def _worker_env() -> dict[str, str]:
    # what a spawned local worker starts with (values the user set win, as for the pool)
    with worker_environment():
        return {k: os.environ[k] for k in WORKER_ENV}


class _Setup(WorkerPlugin):
    """The worker plugin: render environment first, then the caller's initializer."""

    def __init__(self, env: dict[str, str], initializer: Callable | None, initargs: tuple):
        self.env, self.initializer, self.initargs = env, initializer, initargs

    def setup(self, worker=None) -> None:
        """Set the environment, quieten the worker, undo its malloc setting, initialize.

        Values the worker already has in its environment win; see the module's notes for
        the profiler, tick and ``MALLOC_TRIM_THRESHOLD_``.
        """
        for k, v in self.env.items():
            os.environ.setdefault(k, v)
        if worker is not None:
            _quiet(worker)
        if os.environ.get("MALLOC_TRIM_THRESHOLD_"):
            malloc_defaults()
        if self.initializer is not None:
            self.initializer(*self.initargs)

    def teardown(self, worker=None) -> None:
        """Nothing to free: the renderer ends with the worker process."""


class _Raised:
    """An exception an item's task raised, carried back in its batch's results."""

    __slots__ = ("error",)

    def __init__(self, error: BaseException):
        self.error = error


def _readable(paths: list[str]) -> list[bool]:
    return [os.access(p, os.R_OK) for p in paths]


def _run_batch(fn: Callable, context: Any, batch: list) -> list:
    out = []
    for item in batch:
        try:
            out.append(call(fn, context, item))
        except Exception as e:  # noqa: BLE001  (raised in the caller at this item's turn)
            out.append(_Raised(e))
    return out


class DaskExecutor(Executor):
    """Tasks on a Dask cluster: a local one started here, or a running scheduler.

    Parameters
    ----------
    spec : str
        ``local:N`` or a scheduler address (see :func:`parse_address`).
    initializer : callable, optional
        Called once in each worker (a restarted one too), with ``initargs``.
    initargs : tuple
        Arguments of ``initializer``; must pickle.
    batch : int, optional
        Items per task; default: shrinking batches (:func:`batches`), at most
        :data:`MAX_BATCH`.

    Raises
    ------
    WorkersFailing
        When the scheduler cannot be reached (the message names the address).
    """

    def __init__(self, spec: str, *, initializer: Callable | None = None,
                 initargs: tuple = (), batch: int | None = None):
        kind, where = parse_address(spec)
        self.spec, self.batch = spec, batch
        self._cluster = None
        self._gone = False  # the scheduler went away: close without its reconnect noise
        env = _worker_env()
        try:
            if kind == "local":
                # the nanny reads its config here, in this process, and keeps it
                with dask.config.set(_LOCAL_CONFIG):
                    self._cluster = LocalCluster(
                        n_workers=int(where), threads_per_worker=1, processes=True,
                        env=env, dashboard_address=None, silence_logs=logging.ERROR)
                self._client = Client(self._cluster, set_as_default=False)
            else:
                self._client = Client(where, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError) as e:
            raise ClusterLost(f"cannot reach the Dask scheduler at {spec} ({e}); start it "
                              "with `dask scheduler`, or check the address") from e
        self._client.register_plugin(_Setup(env, initializer, tuple(initargs)),
                                     name="gielis-setup")
        self.workers = max(1, len(self._client.scheduler_info()["workers"]))

    def _batches(self, n: int) -> list[tuple[int, int]]:
        if self.batch:
            size = max(1, int(self.batch))
            return [(s, min(n, s + size)) for s in range(0, n, size)]
        return batches(n, self.workers)

    def map(self, fn: Callable, items: Iterable[Any], *, context: Any = None,
            on_crash: OnCrash | None = None, progress: Progress | None = None
            ) -> Iterator[Any]:
        """Yield each item's result in input order (see :meth:`Executor.map`).

        Parameters
        ----------
        fn, items, context, on_crash, progress
            As for :meth:`Executor.map`.
        """
        items = list(items)
        return self._results(fn, items, context, on_crash or (lambda i, how: Crashed(how)),
                             progress)

    def _results(self, fn, items, context, on_crash, progress) -> Iterator[Any]:
        n = len(items)
        if n == 0:
            return
        tag = uuid.uuid4().hex[:12]
        try:
            ctx = (self._client.scatter(context, broadcast=True, hash=False)
                   if context is not None else None)
            spans = self._batches(n)
            futures = [self._client.submit(_run_batch, fn, ctx, items[s:e],
                                           key=f"gielis-{tag}-{s}", pure=False)
                       for s, e in spans]
        except _LOST as e:
            raise ClusterLost(self._lost(e)) from e
        done = 0
        try:
            for (s, e), fut in zip(spans, futures, strict=True):
                try:
                    values = fut.result()
                except KilledWorker:
                    values = self._one_by_one(fn, ctx, items[s:e], on_crash, tag, s)
                for v in values:
                    done += 1
                    if isinstance(v, _Raised):
                        raise v.error
                    if progress is not None:
                        progress(done, n)
                    yield v
        except _LOST as e:
            raise ClusterLost(self._lost(e)) from e
        finally:
            if self._client.status == "running":
                self._client.cancel(futures)

    def _one_by_one(self, fn, ctx, batch, on_crash, tag, start) -> list:
        out = []
        for j, item in enumerate(batch):
            fut = self._client.submit(_run_batch, fn, ctx, [item],
                                      key=f"gielis-{tag}-{start}-alone-{j}", pure=False)
            try:
                out += fut.result()
            except KilledWorker:
                out.append(on_crash(item, "killed its Dask worker repeatedly"))
        return out

    def _lost(self, err: BaseException) -> str:
        self._gone = True
        why = str(err).splitlines()[0] if str(err) else type(err).__name__
        return (f"the Dask scheduler at {self.spec} went away ({why}); start it (and its "
                "workers) again and continue with --resume")

    def run_on_workers(self, fn: Callable, *args) -> dict[str, Any]:
        """Run ``fn(*args)`` once on every worker; returns ``{worker address: result}``.

        Parameters
        ----------
        fn : callable
            A module-level function.
        *args
            Its arguments.
        """
        return self._client.run(fn, *args)

    def check_readable(self, paths: list) -> None:
        """Raise :class:`FilesNotShared` unless every worker can read each of ``paths``.

        Parameters
        ----------
        paths : list of path
            Absolute paths (a few are enough: the first files of a batch).
        """
        seen = self.run_on_workers(_readable, [str(p) for p in paths])
        for addr, ok in sorted(seen.items()):
            missing = [p for p, good in zip(paths, ok, strict=True) if not good]
            if missing:
                raise FilesNotShared(
                    f"the Dask worker at {addr} cannot read {missing[0]}: put the files on "
                    "a path every worker reads (a shared folder mounted at the same place), "
                    "or score them without --dask")

    def close(self) -> None:
        """Disconnect; a local cluster started here is shut down."""
        logs = [logging.getLogger(n) for n in ("distributed", "distributed.client")]
        levels = [log.level for log in logs]
        if self._gone:  # the client's reconnect, cancelled, logs a traceback: not news
            for log in logs:
                log.setLevel(logging.CRITICAL)
        try:
            self._client.close()
        finally:
            for log, level in zip(logs, levels, strict=True):
                log.setLevel(level)
            if self._cluster is not None:
                self._cluster.close()

