"""Scatter plots of objective pairs as inline SVG whose points link to the shape pages."""

from __future__ import annotations

import io
import math
import re
from itertools import combinations

import numpy as np

from .entries import Entry

__all__ = ["pair_plots", "scatter_svg", "robust_limits"]

_FINAL = "#c2410c"
_OTHER = "#94a3b8"


def scatter_svg(entries: list[Entry], x: str, y: str, *, href: str = "shapes/{}.html",
                prefix: str = "p0", labels: dict | None = None) -> str:
    """Return one scatter plot of score ``y`` against ``x``; each point links to its page.

    Returns the ``<svg>`` element alone (no XML header, DOCTYPE or metadata, which name
    outside URLs), ready to be placed in a page. Its ids start with ``prefix`` so that
    several plots can share one page. ``labels`` maps a score to its axis label (the
    name and which way is better, say).
    """
    # matplotlib (~0.5 s) only for runs with two or more objectives to plot.
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure  # after choosing the Agg backend
    from matplotlib.lines import Line2D  # with the figure
    from matplotlib.ticker import FuncFormatter, MaxNLocator  # with the figure

    pts = [e for e in entries if math.isfinite(e.measures.get(x, math.nan))
           and math.isfinite(e.measures.get(y, math.nan))]
    xlim = robust_limits([e.measures[x] for e in pts])
    ylim = robust_limits([e.measures[y] for e in pts])
    fig = Figure(figsize=(4.2, 3.4))
    ax = fig.add_subplot()
    clipped = False
    for final, colour, size, label in ((False, _OTHER, 22, "other shapes"),
                                       (True, _FINAL, 46, "final set")):
        group = [e for e in pts if e.final == final]
        if not group:
            continue
        xs = np.array([e.measures[x] for e in group])
        ys = np.array([e.measures[y] for e in group])
        off = (xs < xlim[0]) | (xs > xlim[1]) | (ys < ylim[0]) | (ys > ylim[1])
        clipped |= bool(off.any())
        # Off-scale points sit on the frame's edge, drawn hollow: still there, still links.
        sc = ax.scatter(np.clip(xs, *xlim), np.clip(ys, *ylim), s=size,
                        c=[("white" if o else colour) for o in off],
                        edgecolors=[(colour if o else "white") for o in off],
                        linewidths=[1.4 if o else 0.6 for o in off],
                        label=label, zorder=3 if final else 2, clip_on=False)
        sc.set_urls([href.format(e.slug) for e in group])
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.yaxis.set_major_locator(MaxNLocator(6))
    ax.xaxis.set_major_formatter(FuncFormatter(_tick))
    ax.yaxis.set_major_formatter(FuncFormatter(_tick))
    ax.set_xlabel(x if not labels else labels.get(x, x), fontsize=9)
    ax.set_ylabel(y if not labels else labels.get(y, y), fontsize=9)
    ax.tick_params(labelsize=8, colors="#475569")
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
    for side in ("left", "bottom"):
        ax.spines[side].set_color("#cbd5e1")
    ax.grid(True, color="#e2e8f0", linewidth=0.6, zorder=0)
    # The legend sits under the axes, off the data, with filled markers (hollow means off
    # the scale, as the note says, whatever the first point of a group is).
    handles = [Line2D([], [], linestyle="", marker="o", markersize=ms, markerfacecolor=c,
                      markeredgecolor="white", label=label)
               for c, ms, label, final in ((_OTHER, 5, "other shapes", False),
                                           (_FINAL, 7, "final set", True))
               if any(e.final == final for e in pts)]
    if clipped:
        handles.append(Line2D([], [], linestyle="", marker="o", markersize=6,
                              markerfacecolor="white", markeredgecolor="#64748b",
                              label="off the scale, at the edge"))
    if handles:
        fig.legend(handles=handles, fontsize=8, frameon=False, loc="lower center",
                   ncol=len(handles), handletextpad=0.3, columnspacing=1.2)
    fig.tight_layout(rect=(0, 0.07 if handles else 0, 1, 1))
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


def robust_limits(values: list[float], *, fence: float = 3.0) -> tuple[float, float]:
    """Return axis limits that one outlier cannot squash: the data, or the fences.

    The limits are the data's min and max unless points lie more than ``fence``
    interquartile ranges beyond the quartiles (paper_fitness reaches -1e14 for huge shapes
    beside +1e4 for most); then the axis ends at the farthest point inside the fences and
    the others are drawn on the edge. A small margin is added either way.

    Parameters
    ----------
    values : list of float
        The finite values on this axis.
    fence : float
        How many interquartile ranges beyond the quartiles still count as in range.
    """
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return (0.0, 1.0)
    lo, hi = float(v.min()), float(v.max())
    if v.size >= 8:
        q1, q3 = np.percentile(v, [25, 75])
        iqr = q3 - q1
        if iqr > 0:
            inside = v[(v >= q1 - fence * iqr) & (v <= q3 + fence * iqr)]
            lo, hi = float(inside.min()), float(inside.max())
    if hi <= lo:
        pad = abs(lo) * 0.05 or 0.5
        return (lo - pad, hi + pad)
    pad = (hi - lo) * 0.06
    return (lo - pad, hi + pad)


def _tick(v: float, _pos=None) -> str:
    """Return a tick label people read: ``0.25``, ``1500``, ``12k``, ``3.4M``, ``2e-05``."""
    a = abs(v)
    if a >= 1e4:
        for scale, suffix in ((1e12, "T"), (1e9, "B"), (1e6, "M"), (1e3, "k")):
            if a >= scale:
                return f"{v / scale:.3g}{suffix}"
    if a and a < 1e-3:
        return f"{v:.0e}".replace("e-0", "e-")
    return f"{v:.4g}"


def pair_plots(entries: list[Entry], names: list[str], *, limit: int = 6,
               href: str = "shapes/{}.html", labels: dict | None = None) -> list[dict]:
    """Return ``{"x", "y", "svg"}`` for each pair of ``names`` (at most ``limit`` pairs).

    Parameters
    ----------
    entries : list of Entry
        The shapes.
    names : list of str
        The scores to pair.
    limit : int
        The most plots.
    href : str
        Each point's link, ``{}`` the slug.
    labels : dict, optional
        Axis label of each score.
    """
    return [{"x": x, "y": y, "svg": scatter_svg(entries, x, y, href=href, prefix=f"p{i}",
                                                labels=labels)}
            for i, (x, y) in enumerate(list(combinations(names, 2))[:limit])]
