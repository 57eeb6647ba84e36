"""Scatter plots of objective pairs as inline SVG whose points link to the shape pages."""

from __future__ import annotations

import io
import math
import re
from itertools import combinations

from .entries import Entry

__all__ = ["pair_plots", "scatter_svg"]

_FINAL = "#c2410c"
_OTHER = "#94a3b8"


def scatter_svg(entries: list[Entry], x: str, y: str, *, href: str = "shapes/{}.html",
                prefix: str = "p0") -> str:
    """One scatter plot of score ``y`` against ``x``; each point links to its page.

    Returns the ``<svg>`` element alone (no XML header, DOCTYPE or metadata, which name
    outside URLs), ready to be placed in a page. Its ids start with ``prefix`` so that
    several plots can share one page.
    """
    # matplotlib (~0.5 s) only for runs with two or more objectives to plot.
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure  # after choosing the Agg backend

    pts = [e for e in entries if math.isfinite(e.measures.get(x, math.nan))
           and math.isfinite(e.measures.get(y, math.nan))]
    fig = Figure(figsize=(4.2, 3.4))
    ax = fig.add_subplot()
    for final, colour, size, label in ((False, _OTHER, 22, "other shapes"),
                                       (True, _FINAL, 46, "final set")):
        group = [e for e in pts if e.final == final]
        if not group:
            continue
        sc = ax.scatter([e.measures[x] for e in group], [e.measures[y] for e in group],
                        s=size, c=colour, edgecolors="white", linewidths=0.6,
                        label=label, zorder=3 if final else 2)
        sc.set_urls([href.format(e.slug) for e in group])
    _scale(ax.set_xscale, [e.measures[x] for e in pts])
    _scale(ax.set_yscale, [e.measures[y] for e in pts])
    ax.set_xlabel(x, fontsize=9)
    ax.set_ylabel(y, fontsize=9)
    ax.tick_params(labelsize=8, colors="#475569")
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
    for side in ("left", "bottom"):
        ax.spines[side].set_color("#cbd5e1")
    ax.grid(True, color="#e2e8f0", linewidth=0.6, zorder=0)
    if any(e.final for e in pts):
        ax.legend(fontsize=8, frameon=False, loc="best")
    fig.tight_layout()
    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "font.family": "sans-serif"}):
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None,
                                                 "Format": None, "Type": None})
    svg = buf.getvalue()
    svg = svg[svg.index("<svg"):]
    svg = re.sub(r"<metadata>.*?</metadata>", "", svg, flags=re.S)
    # Scale with the page: drop the fixed size, keep the viewBox.
    svg = re.sub(r'<svg([^>]*?) width="[^"]*" height="[^"]*"', r'<svg\1', svg, count=1)
    return re.sub(r'(id="|href="#|url\(#)', rf"\1{prefix}-", svg)


def _scale(set_scale, values: list[float]) -> None:
    """A symmetric-log axis when values span many orders of magnitude (paper_fitness
    reaches -1e14 for huge shapes beside +1e4 for most): on a linear axis all but the
    outliers would sit in one pixel.
    """
    mags = sorted(abs(v) for v in values if v != 0)
    if len(mags) >= 2 and mags[-1] / max(mags[len(mags) // 2], 1e-300) > 1e3:
        set_scale("symlog", linthresh=max(mags[len(mags) // 2], 1e-12))


def pair_plots(entries: list[Entry], names: list[str], *, limit: int = 6,
               href: str = "shapes/{}.html") -> list[dict]:
    """``{"x", "y", "svg"}`` for each pair of ``names`` (at most ``limit`` pairs)."""
    return [{"x": x, "y": y, "svg": scatter_svg(entries, x, y, href=href, prefix=f"p{i}")}
            for i, (x, y) in enumerate(list(combinations(names, 2))[:limit])]
