"""Rating in a terminal: a numbered contact sheet per generation, ratings keyed in one per line.

As paper 000's users did, the person keys in one value per picture: for each shape still
waiting, a prompt ``shape 3 of 9, rating 1-10:`` reads one line. A line that is not a whole
number from 1 to 10 is refused with the reason and asked again. Ratings are stored as they
are given; when the input ends the run stops and ``--resume`` continues it.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from gielis.shapes.atomic import atomic_path

from .session import RatingError, Session
from .work import thumb_path

__all__ = ["run_terminal", "generation_sheet", "run_with_rater"]

_BACKGROUND = (240, 240, 242)


def generation_sheet(session: Session) -> Path:
    """Write the current generation's pictures as one numbered PNG; return its path.

    Parameters
    ----------
    session : Session
        The running session.
    """
    n = len(session.shapes)
    cols = math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    tile, label, gap = 256, 30, 8
    sheet = Image.new("RGB", (cols * (tile + gap) + gap, rows * (tile + label + gap) + gap),
                      _BACKGROUND)
    draw = ImageDraw.Draw(sheet)
    for i, s in enumerate(session.shapes):
        r, c = divmod(i, cols)
        x, y = gap + c * (tile + gap), gap + r * (tile + label + gap)
        text = f"{i + 1}"
        if s["valid"]:
            with Image.open(thumb_path(session.run_dir, session.generation, i)) as im:
                sheet.paste(im.convert("RGB").resize((tile, tile)), (x, y + label))
        else:
            text += "  (could not be made)"
        draw.text((x + 4, y + 4), text, fill=(31, 36, 48), font_size=22)
    path = session.run_dir / "pictures" / f"g{session.generation:03d}" / "sheet.png"
    with atomic_path(path) as tmp:
        sheet.save(tmp)
    return path


def _ask(session: Session, idx: int, inp, out) -> bool:
    """Ask for one shape's rating until a good line comes; False when the input ended."""
    n = len(session.shapes)
    while True:
        out.write(f"shape {idx + 1} of {n}, rating 1-10: ")
        out.flush()
        line = inp.readline()
        if not line:
            return False
        text = line.strip()
        if not getattr(inp, "isatty", lambda: False)():
            out.write(f"{text}\n")  # piped input: show what was read, as a typed line shows
        try:
            value = int(text)
        except ValueError:
            out.write(f"  {text!r} is not a whole number from 1 to 10; try again\n")
            continue
        try:
            session.rate(idx, value, generation=session.generation)
        except RatingError as e:
            out.write(f"  {e}; try again\n")
            continue
        return True


def run_terminal(session: Session, *, inp=None, out=None) -> bool:
    """Rate every generation from ``inp``, one line per shape; True when the run finished.

    Parameters
    ----------
    session : Session
        The session (new or resumed).
    inp, out : file, optional
        Where lines are read from and prompts written (standard input and output).
    """
    inp = inp or sys.stdin
    out = out or sys.stdout
    while not session.finished:
        sheet = generation_sheet(session)
        g, total = session.generation, session.config.generations
        out.write(f"\ngeneration {g} of {total}: open {sheet}\n")
        for i, (r, src) in sorted(session.current_ratings().items()):
            who = "your learned taste" if src == "model" else "you, earlier"
            out.write(f"shape {i + 1}: rated {r} by {who}\n")
        for i in session.to_rate():
            if not _ask(session, i, inp, out):
                out.write("\ninput ended: every rating given so far is stored\n")
                return False
        out.write("making the next generation...\n" if g < total else "finishing...\n")
        out.flush()
        session.advance()
        _say_taste(session, out)
    return True


def run_with_rater(session: Session, *, out=None) -> None:
    """Let the ``--rater`` measure rate every generation (the person's path, no person).

    Parameters
    ----------
    session : Session
        A session whose config names a rater.
    out : file, optional
        Where one line per generation goes (standard error).
    """
    out = out or sys.stderr
    while not session.finished:
        session.rate_with_rater()
        g = session.generation
        got = [r for r, _ in session.current_ratings().values()]
        session.advance()
        out.write(f"gen {g:>3}/{session.config.generations}  mean rating "
                  f"{np.mean(got) if got else math.nan:4.1f}  asked {session.asked():>4}  ")
        _say_taste(session, out)


def _say_taste(session: Session, out) -> None:
    rho = session.taste.spearman
    if math.isnan(rho):
        out.write(f"taste: {session.taste.n} ratings, not enough to judge it yet\n")
    else:
        out.write(f"taste: {session.taste.n} ratings, cross-validated rank correlation "
                  f"{rho:.2f}\n")
    out.flush()
