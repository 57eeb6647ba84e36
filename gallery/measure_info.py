"""What each score means, in a line people can read, and which way is better."""

from __future__ import annotations

import re

__all__ = ["describe", "direction_word", "short_label", "ARROWS"]

#: How a direction reads in a table header and beside a value.
ARROWS = {"maximize": "↑", "minimize": "↓", "target": "◎"}

#: Plain words for the outputs whose measure docstring speaks for a group. ``{name}``
#: fields are filled from the measures' own constants (:func:`_note_values`).
_OUTPUT_NOTES = {
    "view_complexity": "How much the outline changes from one view to another (Saleem et "
                       "al. 2011), not how much detail the surface has: a flat disc or a "
                       "cube scores above a bunny or a teapot. For detail, see intricacy.",
    "intricacy": "Surface detail: how much the surface bends both ways (total absolute "
                 "curvature, 1 for any convex shape such as a sphere or a cube); bumps, "
                 "dents, saddles, spikes and handles raise it.",
    "normal_hist_dfn": "How far the folds' angle histogram is from a bell curve (Bergen & "
                       "Ross; bins scaled to the data are ours).",
    "normal_hist_entropy": "How evenly the folds' angles spread over the bins (Bergen & "
                           "Ross; lower, more ordered, is better here: ours).",
    "area_hist_dfn": "How far the neighbouring-face size histogram is from a bell curve "
                     "(Bergen & Ross; bins scaled to the data are ours).",
    "area_hist_entropy": "How evenly neighbouring-face size differences spread (Bergen & "
                         "Ross; lower is better here: ours).",
    "normal_hist_1f": "How close the folds' angle histogram falls off as 1/rank (Bergen & "
                      "Ross's 1/f noise, in our reading).",
    "area_hist_1f": "The same 1/f reading for the neighbouring-face size differences.",
    "print_ok": "1 when the shape passes every print check at its print size (see "
                "Printability).",
    "wall_mm": "The thinnest wall at the print size, in mm; under the {nozzle_mm:g} mm "
               "nozzle it cannot be printed.",
    "support_share": "The share of the surface that needs supports (overhangs past "
                     "{overhang_deg:g}°) in the best orientation on the plate.",
    "stable": "1 when the part stands on the plate in that orientation.",
    "parts": "The number of separate bodies; more than 1 prints as that many pieces, each "
             "of which must rest on the plate.",
    "printable_basic": "1 when the surface is closed, consistently wound and encloses "
                       "positive volume.",
    "watertight": "1 when the surface has no holes or open edges.",
    "winding_consistent": "1 when every face's normal points the same way (outward).",
    "volume_positive": "1 when the enclosed volume is positive (not inside out).",
    "axis_symmetry_mean": "The mean over the three principal axes, not the best one.",
    "formula_symmetry_r1": "The same, for the first (longitude) superformula only.",
    "formula_symmetry_r2": "The same, for the second (latitude) superformula only.",
    "paper_fitness_factor": "Old name of fitness_eq5_p001 (paper 001 eq. 5 as printed: "
                            "the |n22 − n23| term as a factor).",
    "paper_fitness_power_log10": "Old name of fitness_eq3_p000_log10 (paper 000 eq. 3: "
                                 "the |n22 − n23| term as a power, in log10).",
}


def _note_values() -> dict[str, float]:
    """Return the constants the notes quote, from the measures that define them."""
    # the measures are heavy (scipy, OpenCV): loaded only when descriptions are wanted
    from gielis.aesthetics.printability import NOZZLE_MM, OVERHANG_DEG

    return {"nozzle_mm": NOZZLE_MM, "overhang_deg": OVERHANG_DEG}


#: A card's label for a score: a few plain words (the score's name stays on its page).
_SHORT = {
    "view_complexity": "view variety", "intricacy": "detail", "mirror_symmetry": "mirror",
    "axis_symmetry": "balance", "axis_symmetry_mean": "balance (mean)",
    "formula_symmetry": "symmetry", "formula_symmetry_r1": "symmetry (r1)",
    "formula_symmetry_r2": "symmetry (r2)", "radius_differential": "radius spread",
    "faces": "faces", "rating": "rating",
    "fitness_eq5_p001": "fitness", "fitness_eq2_p000": "fitness (eq. 2)",
    "fitness_eq3_p000_log10": "fitness (log)", "fitness_eq5_p001_print": "fitness, printed",
    "fitness_eq2_p000_print": "fitness (eq. 2), printed",
    "fitness_eq3_p000_log10_print": "fitness (log), printed",
    "paper_fitness": "fitness (old)", "paper_fitness_factor": "fitness (old)",
    "paper_fitness_power_log10": "fitness (old, log)",
    "normal_hist_dfn": "fold shape", "normal_hist_entropy": "fold spread",
    "area_hist_dfn": "size shape", "area_hist_entropy": "size spread",
    "normal_hist_1f": "fold 1/f", "area_hist_1f": "size 1/f",
    "print_ok": "prints", "wall_mm": "thinnest wall", "thinnest_wall_mm": "thinnest wall",
    "support_share": "supports", "stable": "stands", "parts": "parts",
}


def short_label(name: str) -> str:
    """Return a score's card label, a few plain words (``view_complexity``: ``view variety``).

    Parameters
    ----------
    name : str
        The score's output name (or an objective such as ``taste:RUN``).

    Examples
    --------
    >>> short_label("view_complexity"), short_label("some_new_score")
    ('view variety', 'some new score')
    """
    if name in _SHORT:
        return _SHORT[name]
    kind, _, _ = name.partition(":")
    return _SHORT.get(kind, kind.replace("_", " "))


def _first_paragraph(doc: str) -> str:
    para = doc.strip().split("\n\n", 1)[0]
    text = " ".join(line.strip() for line in para.splitlines())
    text = re.sub(r"\s*\(:\w+:`[^`]*`\)", "", text)
    text = re.sub(r":\w+:`([^`]*)`", r"\1", text)
    return re.sub(r"``([^`]*)``", r"\1", text)


def describe() -> dict[str, dict]:
    """For every registered score name: ``measure``, ``explanation`` and ``direction``.

    The explanation is the measure docstring's first paragraph (its plain summary),
    with a note for outputs that are variants of the measure's main number.
    """
    # The registry loads every measure (scipy, OpenCV): only when descriptions are wanted.
    import gielis.aesthetics as aesthetics
    values = _note_values()
    out = {}
    for o, m in aesthetics.output_index().items():
        note = _OUTPUT_NOTES.get(o)
        d = m.direction_of(o)
        out[o] = {"measure": m.name,
                  "explanation": note.format(**values) if note else _first_paragraph(m.doc),
                  "direction": d, "target": m.target if d == "target" else None,
                  "range": tuple(m.range)}
    return out


def direction_word(direction: str, target: float | None = None) -> str:
    """``higher is better``, ``lower is better`` or ``closest to 1 is best``."""
    if direction == "maximize":
        return "higher is better"
    if direction == "minimize":
        return "lower is better"
    return f"closest to {target:g} is best" if target is not None else "closest to target"
