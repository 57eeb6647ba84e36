"""Errors a user can cause: each carries a message fit to print as one line."""

from __future__ import annotations

__all__ = ["BusyError", "GielisError", "InvalidShape", "MeshError", "OptionError",
           "ParameterError", "escaped"]


class GielisError(Exception):
    """Base class: the CLI prints ``str(err)`` as one line and exits non-zero."""


class InvalidShape(GielisError, ValueError):
    """A genome whose surface cannot be meshed (non-finite or absurd radii).

    Evolution treats it as an infeasible candidate; ``reason`` says why.
    """

    def __init__(self, reason: str, genome: dict | None = None):
        super().__init__(reason)
        self.reason = reason
        self.genome = dict(genome) if genome else None


class ParameterError(GielisError, ValueError):
    """A parameter value or name a user gave that is not allowed."""


class OptionError(ParameterError):
    """A bad value of one named option, in the library's own name for it.

    ``parameter`` is the keyword or field name (``size_mm``), ``problem`` the rest of the
    sentence (``-1 is out of range: give a positive length in mm``). Library code names
    parameters, never command-line flags: the CLI swaps the name for its flag
    (``--size-mm -1 is out of range ...``).
    """

    def __init__(self, parameter: str, problem: str):
        super().__init__(f"{parameter} {problem}")
        self.parameter = parameter
        self.problem = problem


class MeshError(GielisError, ValueError):
    """A mesh file that cannot be used: names the file and the fault."""

    def __init__(self, path, fault: str):
        super().__init__(f"{path}: {fault}")
        self.path = str(path)
        self.fault = fault


class BusyError(GielisError):
    """Another process holds the write lock of ``path``.

    Attributes
    ----------
    path : str
        The folder or file being written.
    pid : int or None
        The process holding it (None when it could not be read).
    command : str
        Its command line, as it wrote it ("" when unknown).
    """

    def __init__(self, path, pid: int | None, command: str = ""):
        who = f"process {pid}" if pid else "another process"
        what = f" ({command})" if command else ""
        super().__init__(f"{path} is being written by {who}{what}; wait for it to end, or "
                         "stop it, then try again")
        self.path, self.pid, self.command = str(path), pid, command


def escaped(text: str) -> str:
    r"""Return ``text`` with everything but printable ASCII written as ``\xNN``/``\uNNNN``.

    For the bytes a parser quotes from a broken file: escaped, they cannot break a line
    or repaint a terminal, and the reason shows what they were.

    Parameters
    ----------
    text : str
        Any text.

    Examples
    --------
    >>> escaped('Invalid group code "\x1b[31m\x00\xff"')
    'Invalid group code "\\x1b[31m\\x00\\xff"'
    """
    return "".join(c if " " <= c <= "~" else ascii(c)[1:-1] for c in text)
