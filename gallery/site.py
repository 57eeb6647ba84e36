"""Writing the static site: the Jinja2 environment, the index, the shape pages, the assets."""

from __future__ import annotations

import json
import math
import shutil
from importlib import resources
from pathlib import Path

from gielis.evolve.export import shape_command as make_command
from gielis.shapes.atomic import atomic_write

from .entries import Entry
from .measure_info import ARROWS, describe, direction_word
from .render_jobs import PRINT_SIZE_MM, STRIP_VIEWS

__all__ = ["environment", "write_site", "fmt", "fmt_short"]

_CHECKS = (("watertight (no holes)", "watertight"),
           ("consistent winding", "winding_consistent"),
           ("positive volume", "volume_positive"),
           ("fits the build volume", "fits_build_volume"),
           ("walls at least the nozzle's width", "wall_ok"),
           ("overhangs within the support limit", "supports_ok"),
           ("stands on its own", "stable"),
           ("one part", "one_part"))


def fmt(v) -> str:
    """Format a number as people read it: 4 significant digits, whole numbers plain, NaN as —."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int | float):
        if not math.isfinite(v):
            return "—"
        if float(v).is_integer() and abs(v) < 1e9:
            return str(int(v))
        return f"{v:.4g}"
    return str(v)


def fmt_short(v) -> str:
    """Format a score for a card: 3 significant digits, a compact exponent (``-7.3e6``).

    Parameters
    ----------
    v : float or None
        The score (NaN and None read as —).
    """
    if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
        return fmt(v)
    a = abs(v)
    if a and (a >= 1e5 or a < 1e-3):
        mant, exp = f"{v:.1e}".split("e")
        return f"{mant}e{int(exp)}"
    return f"{v:.0f}" if a >= 100 else f"{v:.3g}"


def _fmt_raw(v) -> str:
    return repr(float(v)) if isinstance(v, int | float) and math.isfinite(v) else ""


def environment():
    """Return the Jinja2 environment: package templates, autoescaping on everywhere."""
    # jinja2 is needed only to write pages (not to read a run or render a picture).
    from jinja2 import Environment, PackageLoader, StrictUndefined

    env = Environment(loader=PackageLoader("gielis.gallery", "templates"), autoescape=True,
                      undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.globals.update(fmt=fmt, fmt_raw=_fmt_raw, fmt_short=fmt_short)
    return env


def _write(path: Path, text: str) -> None:
    atomic_write(path, text)


def _copy_tree(folder, dest: Path) -> None:
    dest.mkdir(parents=True, exist_ok=True)
    for item in folder.iterdir():
        if item.name.startswith("."):
            continue
        if item.is_dir():
            _copy_tree(item, dest / item.name)
        else:
            with resources.as_file(item) as src:
                shutil.copyfile(src, dest / item.name)


def _copy_static(out: Path) -> None:
    """Copy gallery.css/js and the vendored viewer (static/vendor, licences kept)."""
    _copy_tree(resources.files("gielis.gallery").joinpath("static"), out / "static")


def _columns(names: list[str], info: dict) -> list[dict]:
    cols = []
    for n in names:
        d = info.get(n, {"direction": "maximize", "explanation": "", "target": None})
        cols.append({"name": n, "direction": d["direction"], "arrow": ARROWS[d["direction"]],
                     "word": direction_word(d["direction"], d.get("target")),
                     "explanation": d["explanation"] or "A score."})
    return cols


def _measure_rows(e: Entry, info: dict) -> list[dict]:
    rows = []
    for n, v in e.measures.items():
        d = info.get(n, {"direction": "maximize", "explanation": "", "target": None})
        rows.append({"name": n, "value": fmt(v), "direction": d["direction"],
                     "arrow": ARROWS[d["direction"]],
                     "word": direction_word(d["direction"], d.get("target")),
                     "explanation": d["explanation"], "reason": e.reasons.get(n)})
    return rows


def shape_command(e: Entry, space_label: str | None = None) -> str | None:
    """Return the ``gielis shape`` command that makes this shape's 3MF, or None for a file.

    The run's own command (:func:`gielis.evolve.export.shape_command`): running it writes
    the same file as the page's download.

    Parameters
    ----------
    e : Entry
        A shape evolved from a genome.
    space_label : str, optional
        The run's number range (kept for the record; the genes alone define the shape).
    """
    if not e.genome:
        return None
    kind = e.genome_kind or "supershape"
    return make_command(e.genome, f"{e.slug}.3mf", kind=kind,
                        resolution=None if kind == "donut" else e.resolution)


def _data(entries: list[Entry], cols: list[dict], objectives: list[str],
          history: list[dict]) -> str:
    """Return the index's chart data, as JSON safe to place inside a ``<script>`` element."""
    def num(v):
        return float(v) if isinstance(v, int | float) and math.isfinite(v) else None

    doc = {"measures": [{"name": c["name"], "direction": c["direction"], "word": c["word"]}
                        for c in cols],
           "objectives": objectives,
           "shapes": [{"slug": e.slug, "title": e.title, "final": e.final,
                       "generation": e.generation,
                       "values": [num(e.measures.get(c["name"])) for c in cols]}
                      for e in entries],
           "history": [{"generation": h["generation"], "hv": num(h.get("hv")),
                        "best": {k: num(v) for k, v in (h.get("best") or {}).items()}}
                       for h in history]}
    return json.dumps(doc, separators=(",", ":")).replace("<", "\\u003c")


def write_site(out: Path, entries: list[Entry], *, title: str, lede: str, facts: list,
               columns: list[str], plots: list[dict], failed: list[dict] | None = None,
               generations: list[int] | None = None, ranked: bool = False,
               table_title: str = "Shapes", featured: int = 0,
               space_label: str | None = None, objectives: list[str] | None = None,
               history: list[dict] | None = None, original: dict | None = None) -> Path:
    """Write ``index.html``, ``shapes/*.html`` and ``static/``; return the index path.

    Parameters
    ----------
    out : Path
        The gallery folder (pictures, meshes and downloads already in it).
    entries : list of Entry
        The shapes, in the order the gallery lists them.
    title, lede, facts, table_title : str, str, list of (label, value), str
        What the index says at the top.
    columns : list of str
        The scores shown (cards, table, parallel coordinates).
    plots : list of dict
        Objective-pair scatter plots (:func:`gallery.plots.pair_plots`).
    failed : list of dict, optional
        Files that could not be scored.
    generations : list of int, optional
        For the generation filter.
    ranked : bool
        Entries carry a rank (scored files).
    featured : int
        How many shapes got the four-view strip.
    space_label : str, optional
        The run's number range.
    objectives : list of str, optional
        The run's objectives (the cards show these first).
    history : list of dict, optional
        Per generation ``hv`` and ``best``, for the history chart.
    original : dict, optional
        A run seeded from a user's object: ``img`` (the object above its fit, from the
        same views), ``caption`` and ``alt``.
    """
    out = Path(out)
    (out / "shapes").mkdir(parents=True, exist_ok=True)
    _copy_static(out)
    env = environment()
    info = describe()
    cols = _columns(columns, info)
    card_cols = [c for c in cols if c["name"] in (objectives or [])] or cols[:3]
    by_slug = {e.slug: e for e in entries}
    index = env.get_template("index.html").render(
        root="", title=title, lede=lede, facts=facts, columns=cols, entries=entries,
        plots=plots, failed=failed or [], generations=generations or [], ranked=ranked,
        table_title=table_title, card_cols=card_cols[:3], by_slug=by_slug,
        data=_data(entries, cols, list(objectives or []), list(history or [])),
        has_history=bool(history) and len(history) > 1, original=original)
    page = env.get_template("shape.html")
    for i, e in enumerate(entries):
        html = page.render(
            root="../", title=e.title, gallery_title=title, e=e,
            prev=entries[i - 1] if i > 0 else None,
            next=entries[i + 1] if i + 1 < len(entries) else None,
            total=len(entries), featured=featured, measures=_measure_rows(e, info),
            command=shape_command(e, space_label), checks=_CHECKS,
            print_size=fmt(PRINT_SIZE_MM), by_slug=by_slug,
            strip_captions=[c for _, c in STRIP_VIEWS],
            has_3mf=(out / "files" / f"{e.slug}.3mf").is_file(),
            has_view=(out / "meshes" / f"{e.slug}.js").is_file(),
            has_strip=(out / "img" / f"{e.slug}-views.png").is_file())
        _write(out / "shapes" / f"{e.slug}.html", html)
    _write(out / "index.html", index)
    return out / "index.html"
