"""One writer at a time: an OS file lock on a run folder or an output file.

Two processes writing one run folder (or one ``gielis score`` JSON) would interleave
their evaluations, checkpoints and exports. A writer takes an exclusive
:func:`fcntl.flock` lock first; a second writer is refused at once with
:class:`BusyError`, which names the process holding it. The kernel drops the lock when
its holder's file is closed, so it is released when the process ends in any way,
``kill -9`` included: nothing stale is left to clean up. Readers take no lock.

The lock lives in a small file: ``RUN/.lock`` for a run folder, ``.NAME.lock`` beside an
output file (removed again when the writer is done). It holds the writer's process id
and command line, for the message a second writer prints.
"""

from __future__ import annotations

import fcntl
import os
import sys
import time
from pathlib import Path

from .errors import BusyError, escaped

__all__ = ["BusyError", "WriteLock", "lock_folder", "lock_file", "check_free",
           "FOLDER_LOCK"]

#: The lock file of a run folder.
FOLDER_LOCK = ".lock"


class WriteLock:
    """An exclusive lock on ``target`` through the lock file ``lock_path``.

    Use :func:`lock_folder` or :func:`lock_file`. A context manager; :meth:`release` is
    safe to call twice.

    Parameters
    ----------
    target : path
        What is protected (named in the message to a second writer).
    lock_path : path
        The lock file.
    remove : bool
        Delete the lock file on release (for files beside a user's output).
    """

    def __init__(self, target, lock_path, *, remove: bool = False):
        self.target, self.lock_path, self.remove = Path(target), Path(lock_path), remove
        self._fd: int | None = None

    def acquire(self) -> WriteLock:
        """Take the lock, or raise :class:`BusyError` at once; returns self."""
        while True:
            fd = os.open(self.lock_path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                pid, command = _holder(fd)
                os.close(fd)
                raise BusyError(self.target, pid, command) from None
            # A holder that removes its lock file on release may have done so between our
            # open and our lock: then we hold a lock on a file nobody else will open.
            try:
                same = os.path.samestat(os.fstat(fd), os.stat(self.lock_path))
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n{_command()}\n{time.time():.0f}\n".encode(), 0)
        self._fd = fd
        return self

    def release(self) -> None:
        """Let the next writer in (and remove the lock file when asked to)."""
        if self._fd is None:
            return
        if self.remove:
            try:
                os.unlink(self.lock_path)
            except OSError:
                pass
        os.close(self._fd)  # closing drops the flock
        self._fd = None

    @property
    def held(self) -> bool:
        """True while this object holds the lock."""
        return self._fd is not None

    def __enter__(self) -> WriteLock:
        return self.acquire() if self._fd is None else self

    def __exit__(self, *exc) -> None:
        self.release()


def lock_folder(folder) -> WriteLock:
    """Take the write lock of a run folder (``folder/.lock``; the folder must exist).

    Parameters
    ----------
    folder : path
        The run folder.

    Raises
    ------
    BusyError
        Another process is writing it.

    Examples
    --------
    >>> import tempfile
    >>> d = tempfile.mkdtemp()
    >>> with lock_folder(d):
    ...     try:
    ...         lock_folder(d)
    ...     except BusyError as e:
    ...         print(e.pid == os.getpid())
    True
    """
    return WriteLock(folder, Path(folder) / FOLDER_LOCK).acquire()


def lock_file(path) -> WriteLock:
    """Take the write lock of an output file (``.NAME.lock`` beside it, removed after).

    Parameters
    ----------
    path : path
        The output file (it need not exist yet; its folder is created).

    Raises
    ------
    BusyError
        Another process is writing it.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return WriteLock(path, path.parent / f".{path.name}.lock", remove=True).acquire()


def check_free(folder) -> None:
    """Raise :class:`BusyError` if a process is writing the run folder ``folder`` now.

    For messages: a folder in use is said to be in use, not merely "already exists".

    Parameters
    ----------
    folder : path
        A folder that may hold a run.
    """
    if (Path(folder) / FOLDER_LOCK).is_file():
        lock_folder(folder).release()


def _command() -> str:
    name = os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "python"
    argv = ["gielis" if name == "__main__.py" else name, *sys.argv[1:]]
    text = " ".join(argv)
    return text if len(text) <= 200 else text[:197] + "..."


def _holder(fd: int) -> tuple[int | None, str]:
    try:
        lines = os.pread(fd, 4096, 0).decode("utf-8", "replace").splitlines()
    except OSError:
        return None, ""
    pid = int(lines[0]) if lines and lines[0].strip().isdigit() else None
    command = lines[1].strip() if len(lines) > 1 else ""
    return pid, escaped(command)
