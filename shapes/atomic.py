"""Atomic, durable file writes with the user's umask: the one way gielis writes a file.

A reader, or a run killed at any instant, sees either the old file or the whole new one,
never a half-written file: the data goes to a temporary file beside the target, is flushed
and ``fsync``-ed, then renamed over the target (``os.replace`` is atomic on POSIX and
Windows). The new file gets the mode a plain ``open(path, "w")`` would give (0666 less the
umask), not ``mkstemp``'s private 0600, so others can read what gielis writes.
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

__all__ = ["atomic_write", "atomic_path", "umask_mode", "remove_leftovers"]


def umask_mode() -> int:
    """Return the mode a new regular file gets from ``open()``: 0o666 less the umask."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path`` durably.

    For writers that want a file name (trimesh's exporters, ``PIL.Image.save``). The
    temporary file is removed if the block raises, and ``path`` is left as it was.

    Parameters
    ----------
    path : str or Path
        The file to write. Its folder is created if missing.

    Yields
    ------
    Path
        Where to write; it keeps ``path``'s suffix so format-sniffing writers work.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        with open(tmp, "rb+") as f:  # the writer may have replaced the file: sync what is there
            os.fsync(f.fileno())
        os.chmod(tmp, umask_mode())
        os.replace(tmp, path)
        _fsync_dir(path.parent)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def atomic_write(path: str | Path, data: str | bytes | Callable[[object], None], *,
                 encoding: str = "utf-8") -> Path:
    """Write ``data`` to ``path`` atomically and durably, with the umask's mode.

    Parameters
    ----------
    path : str or Path
        The file to write; its folder is created if missing.
    data : str, bytes or callable
        The whole content, or a function that writes it to the open file object
        (text mode for ``str`` content is chosen by the caller: a callable gets a
        binary file).
    encoding : str
        The encoding of text content (newlines are written as given).

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "a.txt"
    >>> _ = atomic_write(p, "one"); _ = atomic_write(p, "two")
    >>> p.read_text()
    'two'
    """
    path = Path(path)
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        if callable(data):
            data(f)
        else:
            f.write(data.encode(encoding) if isinstance(data, str) else data)
        f.flush()
        os.fsync(f.fileno())
    return path


#: The temporary files :func:`atomic_path` makes: ``.NAME.XXXXXXXX.SUFFIX`` (mkstemp's 8).
_TEMPORARY = re.compile(r"\.(?P<name>.+)\.[a-z0-9_]{8}(?P<suffix>\.[^.]*)?")


def remove_leftovers(folder: str | Path) -> list[Path]:
    """Delete the temporary files of atomic writes a killed process left in ``folder``.

    A process killed (``kill -9``) in the middle of :func:`atomic_write` leaves its
    temporary file beside the target (the target itself is untouched). Call this only on
    a folder no other process writes now (a run folder under its lock).

    Parameters
    ----------
    folder : str or Path
        The folder to clean.

    Returns
    -------
    list of Path
        The files removed.
    """
    gone = []
    for p in Path(folder).glob(".*"):
        m = _TEMPORARY.fullmatch(p.name)
        if m and p.is_file() and Path(m["name"]).suffix == (m["suffix"] or ""):
            p.unlink(missing_ok=True)
            gone.append(p)
    return gone


def _fsync_dir(folder: Path) -> None:
    # the rename itself is durable only once the folder's entry is on disk (POSIX)
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
