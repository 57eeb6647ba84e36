"""The JSON and CSV outputs of a scoring batch: written atomically, read back for resume.

Each write goes to a temporary file in the target's folder and is moved over the target
with ``os.replace``, which is atomic on POSIX and Windows: a reader (or a batch killed
mid-write) sees the old complete file or the new complete file, never half of one.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable
from pathlib import Path

from gielis.shapes.atomic import atomic_write
from gielis.shapes.jsonfile import dumps, loads

from .record import FileResult, escape_controls

__all__ = ["write_json", "write_csv", "read_results", "atomic_write_text", "FORMAT_VERSION"]

#: Bumped when the JSON layout changes incompatibly.
FORMAT_VERSION = 1

_CSV_HEAD = ("file", "error", "triangles", "simplified_from", "printable",
             "print_verdict", "print_checked_at", "printability_reasons")
_CSV_TAIL = ("notes", "seconds", "path", "size", "mtime_ns")


def atomic_write_text(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically and durably (:func:`gielis.shapes.atomic_write`)."""
    atomic_write(path, text)


def write_json(path: str | Path, results: Iterable[FileResult], *,
               score_names: Iterable[str], complete: bool) -> None:
    """Write every record as JSON; ``complete`` is False for a periodic partial save."""
    doc = {"format": "gielis-scores", "version": FORMAT_VERSION, "complete": bool(complete),
           "scores": list(score_names), "files": [r.as_dict() for r in results]}
    atomic_write_text(path, dumps(doc, indent=1) + "\n")


def write_csv(path: str | Path, results: Iterable[FileResult], *,
              score_names: Iterable[str]) -> None:
    """Write one row per file: its error, printability and every score (empty for NaN)."""
    names = list(score_names)
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow([*_CSV_HEAD, *names, *_CSV_TAIL])
    for r in results:
        pr = r.printability or {}
        row = [r.file, r.error or "", _cell(r.triangles), _cell(r.simplified_from),
               "" if not pr else ("yes" if pr.get("ok") else "no"),
               pr.get("verdict", ""), pr.get("checked_at", ""),
               "; ".join(pr.get("reasons", []))]
        row += [_cell(r.scores.get(n)) for n in names]
        row += ["; ".join(r.notes), f"{r.seconds:.3f}", r.path, r.size, r.mtime_ns]
        # One line per file, whatever a file name or parser message holds (the JSON keeps
        # the exact text).
        w.writerow([escape_controls(c) if isinstance(c, str) else c for c in row])
    atomic_write_text(path, buf.getvalue())


def _cell(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    return repr(float(v)) if isinstance(v, float) else str(v)


def read_results(path: str | Path) -> list[FileResult]:
    """Read the records of an earlier JSON or CSV output (by extension), for ``--resume``.

    A missing file gives an empty list (nothing to resume yet).

    Raises
    ------
    ValueError
        When the file exists but is not an output of this command.
    """
    path = Path(path)
    if not path.exists():
        return []
    text = path.read_text(encoding="utf-8")
    if path.suffix.lower() == ".csv":
        return _read_csv(text, path)
    try:
        doc = loads(text)
        return [FileResult.from_dict(d) for d in doc["files"]]
    except (ValueError, KeyError, TypeError) as e:
        raise ValueError(f"{path} is not a 'gielis score' JSON output ({e})") from None


def _read_csv(text: str, path: Path) -> list[FileResult]:
    rows = list(csv.DictReader(io.StringIO(text)))
    if rows and not {"file", "path", "size", "mtime_ns"} <= set(rows[0]):
        raise ValueError(f"{path} is not a 'gielis score' CSV output (columns missing)")
    fixed = set(_CSV_HEAD) | set(_CSV_TAIL)
    out = []
    for row in rows:
        scores = {k: (float(v) if v != "" else math.nan)
                  for k, v in row.items() if k not in fixed}
        pr = None
        if row["printable"]:
            reasons = [s for s in row["printability_reasons"].split("; ") if s]
            pr = {"ok": row["printable"] == "yes", "reasons": reasons}
            for k in ("verdict", "checked_at"):
                if row.get(f"print_{k}"):
                    pr[k] = row[f"print_{k}"]
        out.append(FileResult(
            file=row["file"], path=row["path"], size=int(row["size"]),
            mtime_ns=int(row["mtime_ns"]), scores=scores, printability=pr,
            error=row["error"] or None,
            triangles=int(row["triangles"]) if row["triangles"] else None,
            simplified_from=int(row["simplified_from"]) if row["simplified_from"] else None,
            notes=[s for s in row["notes"].split("; ") if s],
            seconds=float(row["seconds"] or 0.0)))
    return out
