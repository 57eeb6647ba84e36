"""Writing the static site: the Jinja2 environment, the index, the shape pages, the assets."""

from __future__ import annotations

import math
import shutil
from importlib import resources
from pathlib import Path

from gielis.evolve.export import shape_command as make_command
from gielis.shapes.atomic import atomic_write
from gielis.shapes.jsonfile import dumps

from .cards import card_value, print_badge, size_text, slicer_line
from .entries import Entry
from .measure_info import ARROWS, describe, direction_word, short_label
from .render_jobs import PRINT_SIZE_MM, STRIP_DENSITIES, STRIP_SIZE, STRIP_VIEWS, tile_name

__all__ = ["environment", "write_site", "axis_labels", "fmt", "fmt_short", "taste_line",
           "TASTE_MIN_RATINGS"]

_CHECKS = (("watertight (no holes)", "watertight"),
           ("consistent winding", "winding_consistent"),
           ("positive volume", "volume_positive"),
           ("fits the build volume", "fits_build_volume"),
           ("walls the slicer lays (little of the part lost)", "wall_ok"),
           ("supports within the limit", "supports_ok"),
           ("stands on its own", "stable"),
           ("every part on the plate, none below the nozzle", "parts_ok"))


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
    env.globals.update(fmt=fmt, fmt_raw=_fmt_raw, fmt_short=fmt_short, card_value=card_value)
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


def _columns(names: list[str], info: dict, directions: dict | None = None) -> list[dict]:
    """Each score's column: its direction (the run's own where it gave one), labels, note."""
    cols = []
    for n in names:
        d = dict(info.get(n, {"direction": "maximize", "explanation": "", "target": None}))
        if directions and n in directions:
            d["direction"], d["target"] = directions[n], None
        cols.append({"name": n, "direction": d["direction"], "arrow": ARROWS[d["direction"]],
                     "word": direction_word(d["direction"], d.get("target")),
                     "label": short_label(n),
                     "explanation": d["explanation"] or "A score."})
    return cols


def axis_labels(names: list[str], directions: dict | None = None) -> dict[str, str]:
    """Return each score's chart axis label: ``view_complexity (higher is better)``.

    Parameters
    ----------
    names : list of str
        The scores.
    directions : dict, optional
        The run's own direction of an objective (``faces:min``), over the measure's.
    """
    return {c["name"]: f"{c['name']} ({c['word']})"
            for c in _columns(names, describe(), directions)}


def _card(e: Entry) -> dict:
    """Return what the entry's card shows besides its picture (see :mod:`gallery.cards`)."""
    report = e.printability or {}
    return {"badge": print_badge(e.printability),
            "slicer": slicer_line(e.slicer),
            "slicer_note": (e.slicer or {}).get("slicer_message") or None,
            "size": size_text(report["size_mm"]) if report.get("size_mm") else None}


def _measure_rows(e: Entry, cols: dict) -> list[dict]:
    rows = []
    for n, v in e.measures.items():
        c = cols[n]
        rows.append({"name": n, "value": fmt(v), "direction": c["direction"],
                     "arrow": c["arrow"], "word": c["word"],
                     "explanation": c["explanation"], "reason": e.reasons.get(n)})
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

    doc = {"measures": [{"name": c["name"], "direction": c["direction"], "word": c["word"],
                         "label": c["label"]} for c in cols],
           "objectives": objectives,
           "shapes": [{"slug": e.slug, "title": e.title, "final": e.final,
                       "generation": e.generation, "position": e.position,
                       "prints": None if not e.printability else bool(e.printability.get("ok")),
                       "fold_into": e.fold_into,
                       "values": [num(e.measures.get(c["name"])) for c in cols]}
                      for e in entries],
           "history": [{"generation": h["generation"], "hv": num(h.get("hv")),
                        "best": {k: num(v) for k, v in (h.get("best") or {}).items()}}
                       for h in history]}
    return dumps(doc, separators=(",", ":")).replace("<", "\\u003c")


def write_site(out: Path, entries: list[Entry], *, title: str, lede: str, facts: list,
               columns: list[str], plots: list[dict], failed: list[dict] | None = None,
               generations: list[int] | None = None, ranked: bool = False,
               table_title: str = "Shapes", featured: int = 0,
               space_label: str | None = None, objectives: list[str] | None = None,
               history: list[dict] | None = None, directions: dict | None = None,
               about: str | None = None, taste: list[dict] | None = None,
               original: dict | None = None) -> Path:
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
    directions : dict of str to str, optional
        The direction the run gave an objective (``faces:min``), over the measure's own.
    about : str, optional
        One short line under the title (what the facts say in brief).
    taste : list of dict, optional
        An interactive run's learned taste after each generation (``n``, ``spearman``).
    original : dict, optional
        A run seeded from a user's object: ``img`` (the object above its fit, from the
        same views), ``caption`` and ``alt``.
    """
    out = Path(out)
    (out / "shapes").mkdir(parents=True, exist_ok=True)
    _copy_static(out)
    env = environment()
    info = describe()
    cols = _columns(columns, info, directions)
    by_name = {c["name"]: c for c in cols}
    for n in {n for e in entries for n in e.measures} - set(by_name):
        by_name[n] = _columns([n], info, directions)[0]
    card_cols = [c for c in cols if c["name"] in (objectives or [])] or cols[:3]
    by_slug = {e.slug: e for e in entries}
    cards = {e.slug: _card(e) for e in entries}
    index = env.get_template("index.html").render(
        root="", title=title, lede=lede, facts=facts, columns=cols, entries=entries,
        plots=plots, failed=failed or [], generations=generations or [], ranked=ranked,
        table_title=table_title, card_cols=card_cols[:3], by_slug=by_slug, cards=cards,
        about=about, any_print=any(e.printability for e in entries),
        taste=taste_line(taste[-1]) if taste else None,
        data=_data(entries, cols, list(objectives or []), list(history or [])),
        has_history=bool(history) and len(history) > 1, original=original)
    page = env.get_template("shape.html")
    for i, e in enumerate(entries):
        size_mm = (e.printability or {}).get("size_mm")
        html = page.render(
            root="../", title=e.title, gallery_title=title, e=e, card=cards[e.slug],
            prev=entries[i - 1] if i > 0 else None,
            next=entries[i + 1] if i + 1 < len(entries) else None,
            total=len(entries), featured=featured, measures=_measure_rows(e, by_name),
            command=shape_command(e, space_label), checks=_CHECKS,
            print_size=fmt(PRINT_SIZE_MM), by_slug=by_slug,
            download_size=fmt(round(e.download_mm, 1)) if e.download_mm else None,
            size_mm=" ".join(f"{x:.2f}" for x in size_mm) if size_mm else "",
            tiles=_tiles(out, e.slug),
            has_3mf=(out / "files" / f"{e.slug}.3mf").is_file(),
            has_view=(out / "meshes" / f"{e.slug}.js").is_file())
        _write(out / "shapes" / f"{e.slug}.html", html)
    _write(out / "index.html", index)
    return out / "index.html"


#: Fewer ratings than this and the learned taste's rank correlation says nothing yet: from
#: 15 ratings a correlation of 0.5 is about twice its standard error (1 / sqrt(n - 1)).
TASTE_MIN_RATINGS = 15


def taste_line(last: dict) -> str:
    """Return what the taste box says about the learned taste's last figures.

    Parameters
    ----------
    last : dict
        ``n`` (ratings it learned from) and ``spearman`` (its cross-validated rank
        correlation, or None).

    Examples
    --------
    >>> taste_line({"n": 6, "spearman": -0.75})
    'Learned taste: too few ratings to tell (6; it takes 15 or more).'
    """
    n, rho = int(last.get("n") or 0), last.get("spearman")
    if n < TASTE_MIN_RATINGS or rho is None or rho != rho:
        return (f"Learned taste: too few ratings to tell ({n}; it takes "
                f"{TASTE_MIN_RATINGS} or more).")
    return (f"Learned taste: from {n} ratings it orders shapes as the person did with rank "
            f"correlation {rho:.2f} (cross-validated; 1 = the same order, 0 = chance).")


def _tiles(out: Path, stem: str) -> list[dict]:
    """Return the strip's tiles that exist: ``src``, ``srcset`` (per density), caption."""
    tiles = []
    for i, (_, caption) in enumerate(STRIP_VIEWS):
        names = [(k, tile_name(stem, i, k)) for k in STRIP_DENSITIES]
        if not all((out / "img" / n).is_file() for _, n in names):
            return []
        tiles.append({"src": f"../img/{names[0][1]}", "caption": caption, "size": STRIP_SIZE,
                      "srcset": ", ".join(f"../img/{n} {k}x" for k, n in names)})
    return tiles
