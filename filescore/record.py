"""One scored file as a record: what :func:`gielis.filescore.batch.score_file` returns.

Records hold numbers and short strings only, so they pickle cheaply from a worker process
and round-trip through the JSON and CSV outputs (which is how ``--resume`` reads them back).
"""

from __future__ import annotations

import math
import os
import stat
from dataclasses import asdict, dataclass, field
from pathlib import Path

__all__ = ["FileResult", "file_key", "is_regular_file", "escape_controls"]

_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def escape_controls(text: str) -> str:
    r"""Return ``text`` with control and bidi-format characters written as escapes.

    File names and parser messages may hold newlines, terminal escape sequences or
    right-to-left overrides; printed raw they break a table row or a CSV line, or repaint
    the terminal. ``\\n``, ``\\r``, ``\\t`` and ``\\xNN``/``\\uNNNN`` stand in for them.

    Parameters
    ----------
    text : str
    """
    if text.isprintable():
        return text
    out = []
    for ch in text:
        if ch.isprintable() or ch == " ":
            out.append(ch)
        elif ch in _NAMED:
            out.append(_NAMED[ch])
        else:
            code = ord(ch)
            out.append(f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}")
    return "".join(out)


def file_key(path: str | Path) -> tuple[str, int, int]:
    """Return ``(resolved path, size, mtime_ns)``, identifying one version of a file.

    ``--resume`` keeps a record only when all three still match, so an edited or replaced
    file is scored again. A path that cannot be stat'ed gets size and mtime -1.
    """
    p = Path(path)
    # os.path.realpath never raises: a symlink loop or a missing file keeps the path it has.
    resolved = os.path.realpath(p)
    try:
        st = os.stat(p)
        return resolved, int(st.st_size), int(st.st_mtime_ns)
    except OSError:
        return resolved, -1, -1


def is_regular_file(path: Path) -> bool:
    """Tell whether ``path`` is a regular file.

    Not a folder, FIFO, socket or device, which would block or make no sense to read as a
    mesh.

    Parameters
    ----------
    path : Path
    """
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except OSError:
        return False


@dataclass
class FileResult:
    """The outcome of scoring one mesh file.

    Attributes
    ----------
    file : str
        The path as given (or as found in a folder).
    path : str
        The resolved absolute path; with ``size`` and ``mtime_ns`` the resume key.
    size, mtime_ns : int
        File size in bytes and modification time, -1 when the file could not be stat'ed.
    scores : dict of str to float
        Every score name the chosen measures yield; NaN where a measure does not apply.
    reasons : dict of str to str
        Why a score is NaN, keyed by score name.
    printability : dict or None
        The :func:`aesthetics.printability.printability` report (``ok``, ``reasons``,
        ``watertight``, ...), None when the file was not loaded.
    slicer : dict or None
        PrusaSlicer's verdict as ``slicer_*`` fields
        (:func:`gielis.filescore.slicer.card_fields`), None when it was not asked for.
    error : str or None
        One line saying why the file could not be scored; None when it was.
    triangles : int or None
        Triangles scored (after any simplification).
    simplified_from : int or None
        The file's own triangle count when it was simplified to the limit.
    notes : list of str
        What loading noticed or did (zero-area faces, simplification).
    seconds : float
        Wall time spent on this file in its worker.
    """

    file: str
    path: str = ""
    size: int = -1
    mtime_ns: int = -1
    scores: dict[str, float] = field(default_factory=dict)
    reasons: dict[str, str] = field(default_factory=dict)
    printability: dict | None = None
    slicer: dict | None = None
    error: str | None = None
    triangles: int | None = None
    simplified_from: int | None = None
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        """True when the file was scored (its scores may still hold NaN with reasons)."""
        return self.error is None

    @property
    def key(self) -> tuple[str, int, int]:
        """The resume key ``(path, size, mtime_ns)`` (see :func:`file_key`)."""
        return self.path, self.size, self.mtime_ns

    def as_dict(self) -> dict:
        """Return a JSON-ready dict; NaN scores become None (JSON has no NaN)."""
        d = asdict(self)
        d["scores"] = {k: (None if _isnan(v) else v) for k, v in self.scores.items()}
        if self.printability is not None:
            d["printability"] = {k: (None if _isnan(v) else v)
                                 for k, v in self.printability.items()}
        return d

    @classmethod
    def from_dict(cls, d: dict) -> FileResult:
        """Inverse of :meth:`as_dict` (None scores become NaN); unknown keys are ignored."""
        known = {f for f in cls.__dataclass_fields__}
        kw = {k: v for k, v in d.items() if k in known}
        kw["scores"] = {k: (math.nan if v is None else float(v))
                        for k, v in (d.get("scores") or {}).items()}
        kw["notes"] = list(d.get("notes") or [])
        kw["reasons"] = dict(d.get("reasons") or {})
        return cls(**kw)


def _isnan(v) -> bool:
    return isinstance(v, float) and math.isnan(v)
