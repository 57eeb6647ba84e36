"""The loop a spawned worker process runs, and its watch on the parent.

A worker reads messages from its own pipe: a *job* (the task function and the map's
context, pickled once by the parent and kept here under a key), then tasks naming that key.
It answers each task with its result, or with the exception the task raised. It ends on
``None``, when the pipe closes, or as soon as its parent dies.
"""

from __future__ import annotations

import ctypes
import os
import pickle
import signal
import sys
import threading
import time
from typing import Any

from .executor import call

__all__ = ["worker_main", "watch_parent", "PARENT_POLL_SECONDS"]

#: How often a worker checks that its parent is alive (where the kernel cannot tell it).
PARENT_POLL_SECONDS = 0.5
#: Jobs a worker keeps (function + context), newest last: an evolution maps the same job
#: every generation, so it is sent once per worker for the whole run.
_JOBS_KEPT = 4
_PR_SET_PDEATHSIG = 1


def _die_with_parent_linux() -> None:
    """Ask the kernel to SIGKILL this process when the thread that started it exits."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):  # no prctl: the polling thread still watches
        pass


def _poll_parent(parent_pid: int, every: float) -> None:
    while True:
        if os.getppid() != parent_pid:
            os._exit(1)
        time.sleep(every)


def watch_parent(parent_pid: int, every: float = PARENT_POLL_SECONDS) -> None:
    """Make this process exit when ``parent_pid`` (its parent) dies, even mid-task.

    On Linux the kernel kills it at once (``PR_SET_PDEATHSIG``); everywhere a daemon thread
    also checks every ``every`` seconds that the parent is still its parent (an orphan is
    re-parented), which covers systems without ``prctl`` and a parent that died before the
    request was made. The kernel's signal comes when the parent *thread* that started the
    worker ends, so an executor should be used from the thread that created it (the
    callers here start and use theirs in one thread).

    Parameters
    ----------
    parent_pid : int
        The process id of the parent that started this worker.
    every : float
        Seconds between checks of the polling thread.
    """
    if sys.platform.startswith("linux"):
        _die_with_parent_linux()
    if os.getppid() != parent_pid:
        os._exit(1)
    threading.Thread(target=_poll_parent, args=(parent_pid, every), daemon=True,
                     name="gielis-parent-watch").start()


def _answer(conn, tid: int, job, item: Any) -> None:
    if isinstance(job, BaseException):
        err: BaseException = job
    else:
        try:
            conn.send((tid, True, call(job[0], job[1], item)))
            return
        except Exception as e:  # noqa: BLE001  (the task's error goes back to the parent)
            err = e
    try:
        conn.send((tid, False, err))
    except Exception:  # noqa: BLE001  (an exception that does not pickle: send its text)
        conn.send((tid, False, RuntimeError(f"{type(err).__name__}: {err}")))


def worker_main(conn, parent_pid: int, initializer=None, initargs: tuple = ()) -> None:
    """Serve tasks from ``conn`` until told to stop, the pipe closes or the parent dies.

    Parameters
    ----------
    conn : multiprocessing.connection.Connection
        This worker's end of its pipe to the parent.
    parent_pid : int
        The parent's process id (see :func:`watch_parent`).
    initializer : callable, optional
        Called once, with ``initargs``, before the first task.
    initargs : tuple
        Arguments of ``initializer``.
    """
    watch_parent(parent_pid)
    # Ctrl-C is the parent's to handle (it saves what was done and stops the workers);
    # a worker printing its own KeyboardInterrupt traceback would only add noise.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if initializer is not None:
        initializer(*initargs)
    jobs: dict[bytes, tuple] = {}
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):  # the parent closed the pipe, or died
            break
        if msg is None:
            break
        if msg[0] == "job":
            _, key, blob = msg
            try:
                jobs[key] = pickle.loads(blob)
            except Exception as e:  # noqa: BLE001  (e.g. a function this process cannot
                jobs[key] = e  # import: each task of the job reports it)
            while len(jobs) > _JOBS_KEPT:
                del jobs[next(iter(jobs))]
        else:
            _, tid, key, item = msg
            _answer(conn, tid, jobs[key], item)
    conn.close()
