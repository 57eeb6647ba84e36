"""Writing an experiment's report: Markdown tables, PNG plots, pictures and one HTML page."""

from __future__ import annotations

import hashlib
import html
import json
import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display on a server or in CI
import matplotlib.pyplot as plt  # noqa: E402

from gielis.shapes import Supershape  # noqa: E402
from gielis.shapes.atomic import atomic_path, atomic_write  # noqa: E402
from gielis.shapes.errors import GielisError  # noqa: E402

__all__ = ["fmt", "ci_text", "md_table", "genome_text", "picture", "save_figure",
           "write_gallery", "GENE_ORDER"]

#: The genes in the order paper 001's tables print them.
GENE_ORDER = ("m1", "m2", "n11", "n12", "n13", "n21", "n22", "n23")
_PICTURE_GRID = 128


def fmt(v, digits: int = 3) -> str:
    """Format a number for a table: ``digits`` significant digits, '—' for None/NaN."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    v = float(v)
    if math.isnan(v):
        return "—"
    if math.isinf(v):
        return "∞" if v > 0 else "−∞"
    return f"{v:.{digits}g}"


def ci_text(ci: Sequence[float], digits: int = 3) -> str:
    """Format ``(estimate, low, high)`` as ``"0.52 [0.41, 0.63]"``."""
    est, lo, hi = ci
    if math.isnan(lo):
        return fmt(est, digits)
    return f"{fmt(est, digits)} [{fmt(lo, digits)}, {fmt(hi, digits)}]"


def md_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """Return a GitHub Markdown table; cells are written with :func:`str`."""
    def cell(x) -> str:
        return str(x).replace("|", "\\|").replace("\n", " ")
    lines = ["| " + " | ".join(cell(h) for h in header) + " |",
             "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(cell(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def genome_text(genome: dict) -> str:
    """Format a genome as ``m1=5, m2=11, n11=7.1, ...`` in the tables' order."""
    return ", ".join(f"{g}={fmt(genome[g], 4)}" for g in GENE_ORDER if g in genome)


def genome_tag(genome: dict) -> str:
    """Return eight hex digits naming a genome, for the file names of its pictures.

    A rerun whose run ends at another genome then never shows the old run's picture.

    Parameters
    ----------
    genome : dict
        A genome.

    Examples
    --------
    >>> genome_tag({"m1": 0, "m2": 1}) == genome_tag({"m2": 1, "m1": 0})
    True
    >>> genome_tag({"m1": 0}) == genome_tag({"m1": 1})
    False
    """
    text = json.dumps(genome, sort_keys=True)
    return hashlib.sha1(text.encode(), usedforsecurity=False).hexdigest()[:8]


def picture(genome: dict, path: Path, *, size: int = 160) -> Path | None:
    """Render one lit view of a supershape genome into ``path`` (kept if it exists).

    A genome that cannot be meshed finely (radii beyond the mesher's limits) is drawn on
    the evolution's coarser grid; one that cannot be meshed at all gets no picture (None).

    Parameters
    ----------
    genome : dict
        A supershape genome.
    path : path
        The PNG to write.
    size : int
        Width and height in pixels.
    """
    path = Path(path)
    if path.exists():
        return path
    # OpenGL is loaded only by the processes that draw (a report rebuilt from its runs
    # without new pictures never starts it)
    import gielis.render as render

    mesh = None
    for grid in (_PICTURE_GRID, 64):
        try:
            mesh = Supershape.from_dict(genome).mesh(grid)
            break
        except GielisError:
            continue
    if mesh is None:
        return None
    image, _ = render.turntable(mesh, frames=1, size=size, elevation=25.0)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        render.save_png(tmp, image)
    return path


def save_figure(fig, path: Path) -> Path:
    """Save a matplotlib figure as PNG (atomically) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    path : path
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def write_gallery(path: Path, title: str, intro: str,
                  sections: Sequence[tuple[str, Sequence[dict]]]) -> Path:
    """One static HTML page of picture cards, in sections.

    Parameters
    ----------
    path : path
        The page (``gallery.html`` in the experiment folder); pictures are linked relative.
    title, intro : str
        The page's heading and first paragraph.
    sections : sequence of (heading, cards)
        Each card a dict with ``img`` (relative path), ``caption`` and optional ``lines``
        (small text lines) and ``href`` (a link for the picture).
    """
    e = html.escape
    parts = [f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>{e(title)}"
             "</title><meta name='viewport' content='width=device-width, initial-scale=1'>"
             "<style>body{font:15px/1.4 system-ui,sans-serif;margin:1.5em;color:#222}"
             ".cards{display:flex;flex-wrap:wrap;gap:12px}.card{width:180px;border:1px solid"
             " #ccc;border-radius:6px;padding:6px;background:#fafafa}.card img{width:168px;"
             "height:168px;object-fit:contain;background:#fff}.card p{margin:2px 0;"
             "font-size:12px;word-break:break-word}h2{margin-top:1.5em}</style></head><body>",
             f"<h1>{e(title)}</h1><p>{e(intro)}</p>"]
    for heading, cards in sections:
        parts.append(f"<h2>{e(heading)}</h2><div class='cards'>")
        for c in cards:
            img = f"<img src='{e(c['img'])}' alt='{e(c['caption'])}' loading='lazy'>"
            if c.get("href"):
                img = f"<a href='{e(c['href'])}'>{img}</a>"
            lines = "".join(f"<p>{e(x)}</p>" for x in c.get("lines", ()))
            parts.append(f"<div class='card'>{img}<p><b>{e(c['caption'])}</b></p>{lines}</div>")
        parts.append("</div>")
    parts.append("</body></html>")
    return atomic_write(Path(path), "\n".join(parts)) or Path(path)
