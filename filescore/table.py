"""The plain-text table ``gielis score`` prints: one row per file, best first when sorted."""

from __future__ import annotations

import math
from collections.abc import Sequence

from .record import FileResult, escape_controls
from .slicer import card_text

__all__ = ["format_table", "fit_columns", "sort_results", "printability_label",
           "slicer_label"]

_FILE_WIDTH = 40


def printability_label(rec: FileResult) -> str:
    """Give the printability verdict with the size checked, or ``-``.

    ``passes at 20 × 20 × 20 mm``, or the failing checks with their numbers
    (``0.1 mm wall at 60 × 22 × 0.1 mm``).
    """
    pr = rec.printability
    if not pr:
        return "-"
    if "verdict" in pr:
        return pr["verdict"]
    return "passes" if pr.get("ok") else "no"  # an older output without a verdict


def sort_results(results: Sequence[FileResult], key: str, direction: str,
                 target: float | None = None) -> list[FileResult]:
    """Best first by score ``key``; files without that score (failed, NaN) go last."""
    def rank(r: FileResult) -> tuple[int, float]:
        v = r.scores.get(key, math.nan) if r.ok else math.nan
        if math.isnan(v):
            return 1, 0.0
        if direction == "maximize":
            return 0, -v
        if direction == "target" and target is not None:
            return 0, abs(v - target)
        return 0, v

    return sorted(results, key=rank)


def _fmt(v: float | None) -> str:
    if v is None or math.isnan(v):
        return "-"
    if v != 0 and (abs(v) >= 1e5 or abs(v) < 1e-3):
        return f"{v:.3e}"
    return f"{v:.4f}"


def _short(name: str, width: int = _FILE_WIDTH) -> str:
    # Keep the end of a long path: the file name tells files apart, the folders do not.
    return name if len(name) <= width else "…" + name[-(width - 1):]


def slicer_label(rec: FileResult) -> str:
    """``"slicer: ≈ 45 min · 12 g"``, ``"slicer refused: <its message>"``, or ``""``.

    Parameters
    ----------
    rec : FileResult
    """
    if not rec.slicer:
        return ""
    if rec.slicer.get("slicer_ok"):
        return f"slicer: {card_text(rec.slicer)}"
    return f"slicer refused: {rec.slicer.get('slicer_message') or 'no reason given'}"


def _file_width(width: int | None) -> int:
    # In a fitted table the file name gets a quarter of the line (its end: see _short).
    return _FILE_WIDTH if width is None else max(12, min(_FILE_WIDTH, width // 4))


def _cells(results: Sequence[FileResult], score_names: Sequence[str],
           file_width: int = _FILE_WIDTH) -> list[list[str]]:
    rows = []
    for r in results:
        if r.ok:
            note = "; ".join([*r.notes, *([slicer_label(r)] if r.slicer else [])])
            cells = [_fmt(r.scores.get(n)) for n in score_names]
        else:
            note = f"FAILED: {r.error}"
            cells = ["-"] * len(score_names)
        # Names and parser messages may hold newlines or terminal escapes: never raw.
        rows.append([_short(escape_controls(r.file), file_width), *cells,
                     printability_label(r), escape_controls(note)])
    return rows


#: In a table fitted to a width: the fewest characters left for the printability verdict
#: and the note, before score columns are left out.
_MIN_VERDICT, _MIN_NOTE = 20, 10


def fit_columns(results: Sequence[FileResult], score_names: Sequence[str], width: int,
                first: str | None = None) -> list[str]:
    """Choose the score columns that fit a table ``width`` characters wide.

    The file name, the printability verdict and the note always stay (cut to fit); score
    columns join in order, ``first`` (the one sorted by) before the others, while room is
    left for at least part of the verdict and the note.

    Parameters
    ----------
    results : sequence of FileResult
    score_names : sequence of str
        Every score, in the order of the outputs.
    width : int
        The terminal's width in characters.
    first : str, optional
        The score to keep before any other.
    """
    order = ([first] if first in score_names else []) + [n for n in score_names
                                                          if n != first]
    rows = _cells(results, order, _file_width(width))
    file_w = max([4, *(len(r[0]) for r in rows)])
    room = width - file_w - 2 * 2 - _MIN_VERDICT - _MIN_NOTE
    chosen = []
    for i, name in enumerate(order, start=1):
        w = max([len(name), *(len(r[i]) for r in rows)]) + 2
        if w > room:
            break
        chosen.append(name)
        room -= w
    return chosen


def format_table(results: Sequence[FileResult], score_names: Sequence[str], *,
                 width: int | None = None) -> str:
    """Rows of file, every score, printability and a note (the error for failed files).

    Parameters
    ----------
    results : sequence of FileResult
    score_names : sequence of str
        The score columns (:func:`fit_columns` chooses those that fit a terminal).
    width : int, optional
        Cut every line to this many characters (the verdict and the note first, each
        ending in "…"); None keeps every line whole.
    """
    head = ["file", *score_names, "printability", "note"]
    rows = _cells(results, score_names, _file_width(width))
    widths = [max(len(h), *(len(row[i]) for row in rows)) if rows else len(h)
              for i, h in enumerate(head)]
    widths[-1] = len(head[-1])  # the note is last: never pad it
    if width is not None:
        # The verdict gets what the columns before it leave, less the note's share.
        before = sum(widths[:-2]) + 2 * (len(widths) - 2)
        widths[-2] = max(min(widths[-2], width - before - 2 - _MIN_NOTE), 8)

    def cut(text: str, w: int) -> str:
        return text if len(text) <= w else text[:max(w - 1, 0)] + "…"

    def line(cells: list[str], ok: bool = True) -> str:
        first = cells[0].ljust(widths[0])
        if not ok and width is not None:  # a failure's reason takes the whole line
            return cut(f"{first}  {cells[-1]}", width)
        mid = [c.rjust(w) for c, w in zip(cells[1:-2], widths[1:-2], strict=True)]
        verdict = cut(cells[-2], widths[-2]).ljust(widths[-2])
        text = "  ".join([first, *mid, verdict, cells[-1]]).rstrip()
        return text if width is None else cut(text, width)

    return "\n".join([line(head), *(line(row, r.ok)
                                    for row, r in zip(rows, results, strict=True))])
