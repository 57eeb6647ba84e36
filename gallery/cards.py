"""What a card says at a glance: print verdict and size, slicer estimate, headline scores.

The headline scores get plain labels and whole values.

The print verdict reads the :func:`gielis.aesthetics.printability` report the gallery
already holds (``ok``, ``badges``, ``size_mm``). The slicer's estimate is read, when a
shape's data has it, from the ``slicer_*`` fields a scored file's record carries
(``gielis score --slicer``: ``slicer_ok``, ``slicer_minutes``, ``slicer_filament_g``,
``slicer_message``); a shape without them shows no estimate.
"""

from __future__ import annotations

import math
import re

from gielis.filescore.slicer import card_text

__all__ = ["print_badge", "slicer_line", "card_value", "size_text", "SLICER_FIELDS"]

#: The slicer fields the cards read (see the module docstring).
SLICER_FIELDS = ("slicer_ok", "slicer_minutes", "slicer_filament_g", "slicer_message")

#: A failing check's badge (as printability writes it) -> the words on a card.
_PLAIN = ((re.compile(r"mm wall$"), "walls too thin"),
          (re.compile(r"mm thick$"), "too thin for a layer"),
          (re.compile(r"^loses .* of its volume$"), "too slender to print whole"),
          (re.compile(r"^needs supports"), "needs supports"),
          (re.compile(r"^falls over$"), "falls over"),
          (re.compile(r"^too big$"), "too big for the printer"),
          (re.compile(r"^open mesh$"), "has holes"),
          (re.compile(r"^bad winding$"), "faces point both ways"),
          (re.compile(r"^inside-out$"), "inside out"),
          (re.compile(r"loose parts$"), "comes apart"),
          (re.compile(r"^part below nozzle$"), "parts too small"))


def size_text(size_mm) -> str:
    """``"60 × 58 × 44 mm"``: whole millimetres (one decimal under 10 mm).

    Parameters
    ----------
    size_mm : sequence of float
        The bounding-box sides, mm.

    Examples
    --------
    >>> size_text([60.0, 57.6, 4.26])
    '60 × 58 × 4.3 mm'
    """
    def one(x: float) -> str:
        return f"{x:.0f}" if x >= 9.95 else f"{x:.1f}".rstrip("0").rstrip(".")
    return " × ".join(one(float(x)) for x in size_mm) + " mm"


def print_badge(report: dict | None) -> dict | None:
    """Return the card's print badge: ``{"ok", "text", "size", "detail"}`` or None (no report).

    A shape that passes reads ``prints · 60 × 58 × 44 mm`` (``prints as 2 pieces · …``
    for bodies apart, each on the plate); one that fails names its
    failing checks in plain words (``walls too thin · needs supports``), the size apart.

    Parameters
    ----------
    report : dict or None
        A printability report (``ok``, ``badges``, ``size_mm``, ``reasons``).

    Examples
    --------
    >>> print_badge({"ok": True, "badges": [], "size_mm": [60, 58.2, 44]})["text"]
    'prints · 60 × 58 × 44 mm'
    >>> print_badge({"ok": False, "badges": ["0.044 mm wall", "needs supports on 38 %"],
    ...              "size_mm": [60, 60, 60]})["text"]
    'walls too thin · needs supports'
    """
    if not report:
        return None
    size = size_text(report["size_mm"]) if report.get("size_mm") else ""
    detail = "; ".join(report.get("reasons") or [])
    if report.get("ok"):
        prints = f"prints as {report['parts']} pieces" if report.get("parts", 1) > 1 \
            else "prints"
        return {"ok": True, "text": f"{prints} · {size}" if size else prints, "size": size,
                "detail": detail or "passes every print check"}
    words = []
    for b in report.get("badges") or ["does not pass the print checks"]:
        w = next((plain for pat, plain in _PLAIN if pat.search(b)), b)
        if w not in words:
            words.append(w)
    return {"ok": False, "text": " · ".join(words), "size": size, "detail": detail}


def slicer_line(fields: dict | None) -> str | None:
    """Return ``"≈ 45 min · 12 g"`` from a shape's slicer fields (None without them).

    The time and filament read as :func:`gielis.filescore.slicer.card_text` writes them; a
    shape the slicer refused reads ``"slicer refused"`` (its message is the title).

    Parameters
    ----------
    fields : dict or None
        The ``slicer_*`` fields (:data:`SLICER_FIELDS`).

    Examples
    --------
    >>> slicer_line({"slicer_ok": False, "slicer_message": "empty layers"})
    'slicer refused'
    """
    if not fields or "slicer_ok" not in fields:
        return None
    if not fields["slicer_ok"]:
        return "slicer refused"
    return card_text(fields) or None


def card_value(v) -> str:
    """Format a score as a card shows it: whole (no cut digits), at most about six characters.

    Up to three significant digits; thousands and millions as ``12.3k`` and ``4.1M``;
    tiny values in a short exponent. NaN and None read as —.

    Parameters
    ----------
    v : float or None

    Examples
    --------
    >>> [card_value(x) for x in (0.46213, 414.2, 12345.0, -7.3e6, 3e-5, float("nan"))]
    ['0.462', '414', '12.3k', '−7.3M', '3e−5', '—']
    """
    if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
        return "—"
    a = abs(v)
    sign = "−" if v < 0 else ""
    for scale, suffix in ((1e12, "T"), (1e9, "G"), (1e6, "M"), (1e3, "k")):
        if a >= scale * 0.9995 and a >= 1e4:
            return f"{sign}{_sig(a / scale)}{suffix}"
    if a and a < 1e-3:
        mant, exp = f"{a:.1e}".split("e")
        return f"{sign}{mant.rstrip('0').rstrip('.')}e−{int(exp[1:])}"
    return sign + _sig(a)


def _sig(a: float) -> str:
    if a >= 100:
        return f"{a:.0f}"
    return f"{a:.3g}"
