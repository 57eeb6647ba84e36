"""What the galleries write: self-contained folders, escaped names, the run's selection."""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import numpy as np
import pytest

_URL_ATTRS = {"src", "href", "xlink:href", "action", "poster", "data"}
_CSS_URL = re.compile(r"url\(\s*['\"]?([^'\")]+)['\"]?\s*\)")


class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs: list[str] = []
        self.scripts_inline: list[str] = []

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if v is None:
                continue
            if k in _URL_ATTRS:
                self.refs.append(v)
            if k == "srcset":  # "a.png 1x, a@2x.png 2x": every density's file
                self.refs += [c.split()[0] for c in v.split(",") if c.strip()]
            if k == "style":
                self.refs += _CSS_URL.findall(v)


def _references(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".css":
        return _CSS_URL.findall(text)
    parser = _Refs()
    parser.feed(text)
    return parser.refs + _CSS_URL.findall(re.sub(r"<[^>]*style=\"[^\"]*\"", "", text))


def _bad_references(root: Path) -> list[str]:
    bad = []
    root = root.resolve()
    files = [p for p in root.rglob("*") if p.suffix in (".html", ".svg", ".css")]
    assert files
    for f in files:
        for ref in _references(f):
            parts = urlsplit(ref)
            if parts.scheme or parts.netloc or ref.startswith("/"):
                bad.append(f"{f.name}: {ref} (not a relative link)")
                continue
            if not parts.path:  # "#id" fragments inside the page
                continue
            target = (f.parent / unquote(parts.path)).resolve()
            if not target.is_relative_to(root):
                bad.append(f"{f.name}: {ref} (outside the gallery)")
            elif not target.exists():
                bad.append(f"{f.name}: {ref} (missing)")
    return bad


@pytest.mark.parametrize("which", ["run_gallery", "scores_gallery"])
def test_every_reference_resolves_inside_the_gallery(which, request):
    root = request.getfixturevalue(which)
    assert _bad_references(root) == []
    assert not any("http" in p.read_text() for p in root.rglob("*.css"))
    assert not any(re.search(r"<script[^>]+src=\"https?:", p.read_text())
                   for p in root.rglob("*.html"))


def test_hostile_file_name_is_text_and_asset_names_are_safe(scores_gallery, xss_name):
    index = (scores_gallery / "index.html").read_text()
    assert xss_name not in index                      # never raw HTML
    assert "&lt;img src=x onerror=alert(1)&gt;.stl" in index
    for p in scores_gallery.rglob("*"):
        if "vendor" in p.parts:  # the vendored viewer keeps its own names
            continue
        assert re.fullmatch(r"[a-z0-9.-]+", p.name), p.name


def test_failed_files_are_listed_with_why(scores_gallery):
    index = (scores_gallery / "index.html").read_text()
    assert "empty.stl" in index and "garbage.stl" in index
    assert "is empty (0 bytes)" in index


def test_run_gallery_has_a_page_per_shape_with_downloads(run_gallery, run_dir):
    summary = json.loads((run_dir / "summary.json").read_text())
    pages = sorted((run_gallery / "shapes").glob("*.html"))
    assert len(pages) >= len(summary["front"])
    index = (run_gallery / "index.html").read_text()
    assert index.count('class="final"') == len(summary["front"])
    downloads = 0
    for page in pages:
        html = page.read_text()
        slug = page.stem
        final = '<p class="position">final set #' in html
        # Downloads for the final set only (a light folder); every page has the command.
        assert (run_gallery / "files" / f"{slug}.3mf").is_file() == final
        assert not (run_gallery / "files" / f"{slug}.stl").exists()
        assert (run_gallery / "meshes" / f"{slug}.js").is_file()
        downloads += final
        assert "gielis shape --resolution" in html and "--size-mm 60" in html
        assert "higher is better" in html
    assert downloads == len(summary["front"])


def test_final_set_renders_are_reused_from_the_run(run_gallery, run_dir):
    from PIL import Image

    from gielis.evolve.export import PICTURE_SIZE

    best = [p for p in (run_dir / "best").glob("[0-9][0-9].png")]
    reused = {p.read_bytes() for p in best}
    copied = {p.read_bytes() for p in (run_gallery / "img").glob("*.png")}
    assert reused and reused <= copied
    # Every picture the gallery drew itself has the run's size: nothing drawn twice, alike.
    for p in (run_gallery / "img").glob("*.png"):
        if not re.search(r"-v\d(-\dx)?\.webp$", p.name):
            assert Image.open(p).size == (PICTURE_SIZE, PICTURE_SIZE), p.name


def test_run_selection_orders_final_set_first(run_dir):
    from gielis.gallery.run_source import load_run

    entries, info = load_run(run_dir, max_shapes=5, per_objective=1, turntables=2)
    assert len(entries) == 5
    finals = min(info["final"], len(entries))  # the final set may hold more than 5
    assert [e.final for e in entries[:finals]] == [True] * finals
    assert all(not e.final for e in entries[finals:])
    assert [e.featured for e in entries] == [True, True, False, False, False]
    assert len({e.slug for e in entries}) == 5


def test_scores_ranking_follows_direction(scores_json):
    from gielis.gallery.scores_source import load_scores

    entries, failed, _ = load_scores(scores_json, sort="view_complexity")
    values = [e.measures["view_complexity"] for e in entries]
    assert values == sorted(values, reverse=True)            # maximized: best first
    assert [e.rank for e in entries] == [1, 2, 3]
    assert len(failed) == 2


def test_not_a_run_folder_is_a_parameter_error(tmp_path):
    from gielis.gallery import build_run_gallery
    from gielis.shapes.errors import ParameterError

    with pytest.raises(ParameterError, match="not a run folder"):
        build_run_gallery(tmp_path, tmp_path / "out", progress=False)


def test_shape_command_names_the_genome_kind():
    from gielis.gallery.entries import Entry
    from gielis.gallery.site import shape_command

    donut = Entry(slug="d", title="d", source=(), genome={"m1": 3.0, "t1": 0.5},
                  genome_kind="donut")
    assert shape_command(donut) == ('gielis shape --genome donut --params "m1=3.0,t1=0.5" '
                                    '--size-mm 60 -o d.3mf')
    wide = Entry(slug="s", title="s", source=("genome", "0-120", {"m1": 6.0}, 96),
                 genome={"m1": 6.0}, genome_kind="supershape")
    assert "--resolution 96" in shape_command(wide, "0-120")
    assert shape_command(Entry(slug="f", title="f", source=())) is None


def test_unknown_sort_score_is_a_parameter_error(scores_json):
    from gielis.gallery.scores_source import load_scores
    from gielis.shapes.errors import ParameterError

    with pytest.raises(ParameterError, match="not a score in this batch"):
        load_scores(scores_json, sort="no_such_score")


def test_build_report_is_the_index_path(scores_json, tmp_path):
    from gielis.gallery import build_scores_gallery

    rep = build_scores_gallery(scores_json, tmp_path / "g", workers=1, turntables=0,
                               downloads=False, progress=False)
    assert Path(rep) == tmp_path / "g" / "index.html" == rep["index"]
    assert rep["shapes"] == 3 and rep["failed"] == []


def test_one_outlier_does_not_squash_a_plot_axis():
    from gielis.gallery.plots import robust_limits

    rng = np.random.default_rng(0)
    values = list(rng.uniform(1e3, 2e4, 40)) + [-1e14]   # paper_fitness of a huge shape
    lo, hi = robust_limits(values)
    assert lo > -1e4 and hi < 3e4                        # the 40 spread over the axis
    assert (hi - lo) < 2 * (max(values) - 1e3)
    tight = [0.99, 0.995, 0.999, 1.0] * 3
    assert robust_limits(tight)[0] > 0.9                 # no outlier: the data's own range


def test_genes_that_change_nothing_give_one_fingerprint():
    from gielis.gallery.viewmesh import fingerprint
    from gielis.shapes import Supershape

    base = {"m1": 0.0, "n11": 2.0, "n12": 3.0, "n13": 4.0, "m2": 5.0, "n21": 1.5,
            "n22": 6.0, "n23": 7.0}
    # m1 = 0: r1(theta) = (|cos 0|^n12 + |sin 0|^n13)^(-1/n11) = 1 whatever n11-n13 are.
    other = dict(base, n11=9.0, n12=0.5, n13=30.0)
    fp = [fingerprint(Supershape.from_dict(g).mesh(32).vertices) for g in (base, other)]
    assert fp[0] == fp[1]
    # With m1 = 5 those genes shape the surface, and the fingerprints differ.
    live = [dict(g, m1=5.0) for g in (base, other)]
    fp = [fingerprint(Supershape.from_dict(g).mesh(32).vertices) for g in live]
    assert fp[0] != fp[1]


def test_view_mesh_round_trips_within_quantisation():
    import gielis
    from gielis.gallery.viewmesh import decode, encode

    mesh = gielis.preset("star").mesh(32)            # 1984 triangles: not decimated
    v, f = decode(encode(mesh.vertices, mesh.faces))
    span = mesh.extents.max()
    assert np.abs(v - mesh.vertices).max() <= span / 65535
    assert (f == mesh.faces).all()
    big = gielis.preset("star").mesh(96)             # 18240 triangles: decimated
    v, f = decode(encode(big.vertices, big.faces, max_triangles=2500))
    assert len(f) <= 2600 and np.allclose(v.min(0), big.vertices.min(0), atol=span * 0.05)


@pytest.mark.slow
def test_only_the_first_final_shapes_get_a_3mf(run_dir, tmp_path):
    import json

    from gielis.gallery import build_run_gallery

    front = json.loads((run_dir / "summary.json").read_text())["front"]
    assert len(front) >= 2
    build_run_gallery(run_dir, tmp_path / "g", workers=1, max_downloads=1, progress=False)
    files = sorted((tmp_path / "g" / "files").glob("*.3mf"))
    assert len(files) == 1
    # that one is the best final shape's own best/00.3mf, byte for byte
    assert files[0].read_bytes() == (run_dir / "best" / "00.3mf").read_bytes()


def _copy_run(run_dir: Path, to: Path) -> Path:
    """The run folder without its best/ (to export it again with other settings)."""
    import shutil

    to.mkdir()
    for name in ("config.json", "run.sqlite", "summary.json"):
        shutil.copyfile(run_dir / name, to / name)
    return to


def test_downloads_fit_the_budget_best_first(run_dir, tmp_path):
    from gielis.gallery import build_run_gallery
    from gielis.gallery.run_source import load_run

    best = run_dir / "best"
    sizes = [p.stat().st_size for p in sorted(best.glob("[0-9][0-9].3mf"))]
    assert len(sizes) >= 2
    budget = (sizes[0] + sizes[1] / 2) / 1e6   # room for one and a half
    out = tmp_path / "g"
    build_run_gallery(run_dir, out, workers=1, download_mb=budget, turntables=0,
                      progress=False)
    kept = {p.read_bytes() for p in (out / "files").glob("*.3mf")}
    assert kept == {(best / "00.3mf").read_bytes()}
    assert sum(p.stat().st_size for p in (out / "files").iterdir()) <= budget * 1e6
    # pages without a download say so and link no file; every link resolves
    entries, _ = load_run(run_dir)
    finals = [e for e in entries if e.final]
    assert len(finals) >= 2
    for e in finals[1:]:
        html = (out / "shapes" / f"{e.slug}.html").read_text()
        assert "files/" not in html and "the command below makes this one" in html
    assert _bad_references(out) == []


def test_downloads_missing_from_best_are_made_and_counted(run_dir, tmp_path):
    import gielis
    from gielis.evolve.export import export_front
    from gielis.gallery import build_run_gallery
    from gielis.gallery.run_source import load_run

    run = _copy_run(run_dir, tmp_path / "run")
    front = json.loads((run / "summary.json").read_text())["front"]
    cfg = json.loads((run / "config.json").read_text())["config"]
    export_front(run, gielis.space(cfg["range"]), front, resolution=max(cfg["resolution"], 96),
                 files=1)
    assert not (run / "best" / "01.3mf").exists() and (run / "best" / "01.png").exists()
    out = tmp_path / "g"
    build_run_gallery(run, out, workers=1, max_downloads=2, turntables=0, progress=False)
    entries, _ = load_run(run)
    first, second = (out / "files" / f"{e.slug}.3mf" for e in entries[:2])
    assert first.read_bytes() == (run / "best" / "00.3mf").read_bytes()
    # the second was made by the gallery: the very file the run's own export writes
    assert second.read_bytes() == (run_dir / "best" / "01.3mf").read_bytes()
    assert len(list((out / "files").iterdir())) == 2
    # a budget smaller than the made file drops it again (the copied one fits)
    out2 = tmp_path / "g2"
    build_run_gallery(run, out2, workers=1, max_downloads=2, turntables=0, progress=False,
                      download_mb=(first.stat().st_size + 1) / 1e6)
    assert [p.read_bytes() for p in (out2 / "files").iterdir()] == [first.read_bytes()]


def test_spiky_view_meshes_are_reduced_to_the_target():
    from scipy.spatial import cKDTree

    from gielis.gallery.viewmesh import TRIANGLES_SLACK, decode, encode
    from gielis.shapes import Supershape

    # Needle-thin triangles everywhere: quadric decimation alone kept ~90% of them.
    spiky = {"m1": 33, "n11": 1.8, "n12": 45.2, "n13": 32.3, "m2": 20, "n21": 47.3,
             "n22": 18.2, "n23": 27.2}
    mesh = Supershape.from_dict(spiky).mesh(100)
    assert len(mesh.faces) > 15_000
    v, f = decode(encode(mesh.vertices, mesh.faces, max_triangles=2500))
    assert 0 < len(f) <= 2500 * TRIANGLES_SLACK
    span = mesh.extents.max()
    # the view keeps the shape: its box, and every vertex near one of the true surface's
    assert np.allclose(v.min(0), mesh.vertices.min(0), atol=span * 0.02)
    assert np.allclose(v.max(0), mesh.vertices.max(0), atol=span * 0.02)
    dist, _ = cKDTree(mesh.vertices).query(v)
    assert dist.max() < span * 0.02


def test_measure_notes_quote_the_measures_own_constants(monkeypatch):
    # the notes are filled from aesthetics.printability's constants, not typed again
    import sys

    from gielis.gallery.measure_info import describe

    # the module, not the function of the same name gielis.aesthetics exports
    printability = sys.modules["gielis.aesthetics.printability"]
    monkeypatch.setattr(printability, "NOZZLE_MM", 0.25)
    monkeypatch.setattr(printability, "OVERHANG_DEG", 52.5)
    info = describe()
    assert "0.25 mm nozzle" in info["wall_mm"]["explanation"]
    assert "52.5°" in info["support_share"]["explanation"]


class _Tables(HTMLParser):
    """Each <table>'s class, header texts and rows of (data-value, text) cells; each row's
    attributes."""

    def __init__(self):
        super().__init__()
        self.tables: list[dict] = []
        self._cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.tables.append({"class": a.get("class", ""), "head": [], "rows": []})
        elif tag == "tr" and self.tables:
            self.tables[-1]["rows"].append({"attrs": a, "cells": []})
        elif tag in ("th", "td") and self.tables:
            self._cell = {"tag": tag, "value": a.get("data-value"), "text": ""}

    def handle_endtag(self, tag):
        if tag in ("th", "td") and self._cell is not None:
            t, cell = self.tables[-1], self._cell
            self._cell = None
            cell["text"] = " ".join(cell["text"].split())
            if cell["tag"] == "th":
                t["head"].append(cell["text"])
            else:
                t["rows"][-1]["cells"].append(cell)

    def handle_data(self, data):
        if self._cell is not None:
            self._cell["text"] += data


def _tables(path: Path) -> dict[str, dict]:
    p = _Tables()
    p.feed(path.read_text())
    for t in p.tables:  # the header's row holds no data cells
        t["rows"] = [r for r in t["rows"] if r["cells"]]
    return {t["class"]: t for t in p.tables}


def _shows(text: str, v) -> bool:
    """Whether a page's text shows the number ``v`` (4 significant digits, NaN as —)."""
    if v is None or not np.isfinite(v):
        return text == "—"
    return abs(float(text) - v) <= 5e-4 * abs(v) + 1e-12


def test_scores_gallery_tables_show_the_values_the_json_holds(scores_gallery, scores_json):
    """The ranking table of a scores gallery and each file's page show, for every file and
    score, the value its scores JSON holds: the cell's sort key exactly, the text to its
    4 significant digits, under the score's own header; and every scored file has a row.

    Bug guarded: values rounded or changed on the way from the JSON to the page, a column
    shown under another score's header, a row holding another file's values; the other
    gallery tests check the order and the links, not the numbers shown.
    """
    doc = json.loads(scores_json.read_text())
    scored = {Path(f["file"]).name: f["scores"] for f in doc["files"] if f["error"] is None}
    table = _tables(scores_gallery / "index.html")["shapes"]
    head = [h.split()[0] for h in table["head"]]
    cols = [h for h in head if h in doc["scores"]]
    assert head[:3] == ["rank", "shape", "name"] and set(cols) == set(doc["scores"])
    rows = {}
    for row in table["rows"]:
        cells = dict(zip(head, row["cells"], strict=True))
        name = cells["name"]["value"]
        rows[name] = row
        for c in cols:
            v = scored[name][c]
            if v is None or not np.isfinite(v):
                assert cells[c]["value"] == "", (name, c)
            else:
                assert float(cells[c]["value"]) == v, (name, c, cells[c]["value"], v)
            assert _shows(cells[c]["text"], v), (name, c, cells[c]["text"], v)
    assert set(rows) == set(scored) and len(scored) == 3
    for name, row in rows.items():  # the file's own page: its measures table
        page = _tables(scores_gallery / "shapes" / f"{row['attrs']['data-slug']}.html")
        shown = {r["cells"][0]["text"]: r["cells"][1]["text"]
                 for r in page["measures"]["rows"]}
        assert set(shown) == set(scored[name]), name
        for c, text in shown.items():
            assert _shows(text, scored[name][c]), (name, c, text, scored[name][c])
