"""The plain-text table ``gielis score`` prints: one row per file, best first when sorted."""

from __future__ import annotations

import math
from collections.abc import Sequence

from .record import FileResult, escape_controls
from .slicer import card_text

__all__ = ["format_table", "sort_results", "printability_label", "slicer_label"]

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


def format_table(results: Sequence[FileResult], score_names: Sequence[str]) -> str:
    """Rows of file, every score, printability and a note (the error for failed files)."""
    head = ["file", *score_names, "printability", "note"]
    rows = []
    for r in results:
        if r.ok:
            note = "; ".join([*r.notes, *([slicer_label(r)] if r.slicer else [])])
            cells = [_fmt(r.scores.get(n)) for n in score_names]
        else:
            note = f"FAILED: {r.error}"
            cells = ["-"] * len(score_names)
        # Names and parser messages may hold newlines or terminal escapes: never raw.
        rows.append([_short(escape_controls(r.file)), *cells, printability_label(r),
                     escape_controls(note)])
    widths = [max(len(h), *(len(row[i]) for row in rows)) if rows else len(h)
              for i, h in enumerate(head)]
    widths[-1] = len(head[-1])  # the note is last: never pad it

    def line(cells: list[str]) -> str:
        first = cells[0].ljust(widths[0])
        mid = [c.rjust(w) for c, w in zip(cells[1:-2], widths[1:-2], strict=True)]
        return "  ".join([first, *mid, cells[-2].ljust(widths[-2]), cells[-1]]).rstrip()

    return "\n".join([line(head), *(line(row) for row in rows)])
