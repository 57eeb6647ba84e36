"""Writing the static site: the Jinja2 environment, the index, the shape pages, the assets."""

from __future__ import annotations

import math
import shutil
from importlib import resources
from pathlib import Path

from gielis.shapes.atomic import atomic_write

from .entries import Entry
from .measure_info import ARROWS, describe, direction_word
from .render_jobs import PRINT_SIZE_MM

__all__ = ["environment", "write_site", "fmt"]

_CHECKS = (("watertight (no holes)", "watertight"),
           ("consistent winding", "winding_consistent"),
           ("positive volume", "volume_positive"),
           ("fits the build volume", "fits_build_volume"),
           ("walls at least the nozzle's width", "wall_ok"),
           ("overhangs within the support limit", "supports_ok"),
           ("stands on its own", "stable"),
           ("one part", "one_part"))


def fmt(v) -> str:
    """A number as people read it: 4 significant digits, whole numbers plain, NaN as —."""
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


def _fmt_raw(v) -> str:
    return repr(float(v)) if isinstance(v, int | float) and math.isfinite(v) else ""


def environment():
    """The Jinja2 environment: package templates, autoescaping on for every template."""
    from jinja2 import Environment, PackageLoader, StrictUndefined

    env = Environment(loader=PackageLoader("gielis.gallery", "templates"), autoescape=True,
                      undefined=StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    env.globals.update(fmt=fmt, fmt_raw=_fmt_raw)
    return env


def _write(path: Path, text: str) -> None:
    atomic_write(path, text)


def _copy_static(out: Path) -> None:
    dest = out / "static"
    dest.mkdir(parents=True, exist_ok=True)
    for item in resources.files("gielis.gallery").joinpath("static").iterdir():
        if item.is_file() and not item.name.startswith("."):
            with resources.as_file(item) as src:
                shutil.copyfile(src, dest / item.name)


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
    """The ``gielis shape`` command that makes this shape again, or None for a file."""
    if not e.genome:
        return None
    params = ",".join(f"{k}={fmt(v)}" for k, v in e.genome.items())
    cmd = "gielis shape"
    if e.genome_kind == "donut":
        cmd += " --genome donut"
    elif space_label and space_label != "0-60":
        cmd += f" --range {space_label}"
    return f'{cmd} --params "{params}" -o shape.stl'


def write_site(out: Path, entries: list[Entry], *, title: str, lede: str, facts: list,
               columns: list[str], plots: list[dict], failed: list[dict] | None = None,
               generations: list[int] | None = None, ranked: bool = False,
               table_title: str = "Shapes", featured: int = 0,
               space_label: str | None = None) -> Path:
    """Write ``index.html``, ``shapes/*.html`` and ``static/``; returns the index path."""
    out = Path(out)
    (out / "shapes").mkdir(parents=True, exist_ok=True)
    _copy_static(out)
    env = environment()
    info = describe()
    cols = _columns(columns, info)
    index = env.get_template("index.html").render(
        root="", title=title, lede=lede, facts=facts, columns=cols, entries=entries,
        plots=plots, failed=failed or [], generations=generations or [], ranked=ranked,
        table_title=table_title)
    page = env.get_template("shape.html")
    for i, e in enumerate(entries):
        html = page.render(
            root="../", title=e.title, gallery_title=title, e=e,
            prev=entries[i - 1] if i > 0 else None,
            next=entries[i + 1] if i + 1 < len(entries) else None,
            total=len(entries), featured=featured, measures=_measure_rows(e, info),
            command=shape_command(e, space_label), checks=_CHECKS,
            print_size=fmt(PRINT_SIZE_MM),
            has_stl=(out / "files" / f"{e.slug}.stl").is_file(),
            has_3mf=(out / "files" / f"{e.slug}.3mf").is_file(),
            has_strip=(out / "img" / f"{e.slug}-strip.png").is_file())
        _write(out / "shapes" / f"{e.slug}.html", html)
    _write(out / "index.html", index)
    return out / "index.html"
