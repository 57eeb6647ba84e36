"""What a card says: the print badge from a real print check, whole values, stable names,
folded near-duplicates, the run's own objective directions, the taste box, the download's
size."""

from __future__ import annotations

import json
import math
import re
import shutil

import numpy as np
import pytest
import trimesh


def test_print_badge_reads_the_report_in_plain_words():
    from gielis.aesthetics.printability import printability
    from gielis.gallery.cards import print_badge

    cube = trimesh.creation.box(extents=(20, 20, 20))
    good = print_badge(printability(cube, size_mm=None))
    assert good["ok"] and good["text"] == "prints · 20 × 20 × 20 mm"
    tube = trimesh.creation.annulus(r_min=9.9, r_max=10.0, height=30)   # 0.1 mm walls
    report = printability(tube, size_mm=None)
    bad = print_badge(report)
    assert not bad["ok"] and "walls too thin" in bad["text"].split(" · ")
    assert "mm wall" not in bad["text"]                       # the number is in the detail
    assert bad["size"] == "20 × 20 × 30 mm"
    plate = print_badge(printability(trimesh.creation.box(extents=(60, 22, 0.05)),
                                     size_mm=None))
    assert not plate["ok"] and "too thin for a layer" in plate["text"]
    standing = print_badge(printability(trimesh.creation.box(extents=(60, 0.1, 22)),
                                        size_mm=None, layer_mm=0.3))  # no orientation holds it
    # standing it is a wall below the nozzle on an edge whose first layer lays nothing;
    # laid flat it is thinner than the half layer where the first one is cut: the card
    # says so in plain words
    assert standing["text"].split(" · ") == ["too thin for a layer"]
    two = trimesh.util.concatenate([cube, cube.copy().apply_translation((30, 0, 0))])
    pieces = print_badge(printability(two, size_mm=None))  # each stands on the plate
    assert pieces["ok"] and pieces["text"] == "prints as 2 pieces · 50 × 20 × 20 mm"
    assert print_badge(None) is None


@pytest.mark.parametrize("v", [0.0004213, 0.0213, 0.46213, 1.0, 7.5, 414.2, 999.4, 1234.0,
                               12345.0, 99_999.0, -7.3e6, 2.6e9, 4.4e13])
def test_card_values_are_short_and_whole(v):
    from gielis.gallery.cards import card_value

    text = card_value(v)
    assert len(text) <= 6, text
    # Read back (the suffixes and signs as written), it is the value to 3 digits.
    m = re.fullmatch(r"(−?)([\d.]+)(e−\d+|[kMGT]?)", text)
    assert m, text
    scale = {"": 1, "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12}.get(m[3])
    back = float(m[2]) * (scale or 10 ** -int(m[3][2:])) * (-1 if m[1] else 1)
    assert back == pytest.approx(v, rel=0.06)


def test_slicer_line_when_the_data_has_it():
    from gielis.gallery.cards import SLICER_FIELDS, slicer_line

    fields = dict.fromkeys(SLICER_FIELDS)
    fields.update(slicer_ok=True, slicer_minutes=45 + 10 / 60, slicer_filament_g=12.4)
    assert slicer_line(fields) == "≈ 45 min · 12 g"
    assert slicer_line(dict(fields, slicer_minutes=61.0)) == "≈ 1 h 1 min · 12 g"
    assert slicer_line({"slicer_ok": False, "slicer_message": "no layers"}) == "slicer refused"
    assert slicer_line(None) is None and slicer_line({}) is None


def test_shape_names_are_stable_short_and_mostly_distinct():
    from gielis.gallery.names import shape_name, shape_names

    rng = np.random.default_rng(3)
    keys = [",".join(f"{x:.1f}" for x in rng.uniform(0, 60, 8)) for _ in range(300)]
    names = shape_names(keys)
    assert len(set(names)) == len(names)                       # repeats get a numeral
    plain = [shape_name(k) for k in keys]
    assert len(set(plain)) >= 0.9 * len(keys)
    assert [shape_name(k) for k in keys] == plain              # the same key, the same name
    assert all(len(n) <= 18 and re.fullmatch(r"[A-Z][a-z]+ [A-Z][a-z]+", n) for n in plain)


def _entry(slug, look, final=False, ok=True, same_as=None):
    from gielis.gallery.entries import Entry

    return Entry(slug=slug, title=slug, source=(), final=final, look=list(look),
                 printability={"ok": ok, "badges": [], "size_mm": [60, 60, 60]},
                 same_as=same_as)


def test_near_duplicates_fold_behind_the_first_alike():
    from gielis.gallery.build import FOLD_TOLERANCE, fold_near_duplicates

    rng = np.random.default_rng(0)
    a, b = rng.uniform(0, 1, 576), rng.uniform(0, 1, 576)
    near = a + FOLD_TOLERANCE * 0.5                             # mean difference: half the limit
    far = a + FOLD_TOLERANCE * 2
    es = [_entry("a", a), _entry("b", b), _entry("a2", near), _entry("a3", far),
          _entry("a4", near, ok=False), _entry("a5", near, final=True),
          _entry("b2", a, same_as="b")]                          # the same surface as b
    assert fold_near_duplicates(es) == 2
    got = {e.slug: e.fold_into for e in es}
    assert got == {"a": None, "b": None, "a2": "a", "a3": None, "a4": None, "a5": None,
                   "b2": "b"}
    assert es[0].folded == ["a2"] and es[1].folded == ["b2"]


def test_a_run_s_own_directions_label_its_objectives(run_dir, tmp_path):
    """An interactive run's faces:min (kept in objective_specs) reads lower-is-better."""
    from gielis.gallery.run_source import load_run, objective_directions
    from gielis.gallery.site import write_site

    assert objective_directions(["rating", "faces:min", "taste:runs/x"]) == \
        (["rating", "faces", "taste:runs/x"], {"faces": "minimize"})
    run = tmp_path / "run"
    run.mkdir()
    for name in ("config.json", "run.sqlite", "summary.json"):
        shutil.copy(run_dir / name, run / name)
    doc = json.loads((run / "config.json").read_text())
    doc["config"]["objective_specs"] = ["view_complexity", "mirror_symmetry:min"]
    (run / "config.json").write_text(json.dumps(doc))
    entries, info = load_run(run, max_shapes=3)
    assert info["objectives"] == ["view_complexity", "mirror_symmetry"]
    out = tmp_path / "gallery"
    write_site(out, entries, title="t", lede="", facts=[], plots=[],
               columns=info["objectives"], objectives=info["objectives"],
               directions=info["directions"])
    index = (out / "index.html").read_text()
    gloss = re.search(r"<dt>mirror_symmetry <span class=\"dir (\w+)\">[^<]*</span>", index)
    assert gloss and gloss[1] == "minimize" and "↓ lower is better" in gloss[0]
    assert re.search(r"<dt>view_complexity <span class=\"dir maximize\">↑ higher is better",
                     index)
    data = json.loads(re.search(r'id="gallery-data">(.*?)</script>', index, re.S)[1])
    assert {m["name"]: m["direction"] for m in data["measures"]}["mirror_symmetry"] == "minimize"


def test_taste_box_says_too_few_below_the_stated_count():
    from gielis.gallery.site import TASTE_MIN_RATINGS, taste_line

    few = taste_line({"n": 6, "spearman": -0.75})
    assert "too few ratings to tell" in few and str(TASTE_MIN_RATINGS) in few
    assert "-0.75" not in few
    enough = taste_line({"n": TASTE_MIN_RATINGS, "spearman": 0.62})
    assert "0.62" in enough and "too few" not in enough


def test_scores_gallery_download_keeps_the_file_s_size(tmp_path):
    """A 300 mm bar is offered as a 300 mm download, as its print check read it."""
    from gielis.filescore.batch import score_files
    from gielis.gallery import build_scores_gallery

    bar = trimesh.creation.box(extents=(300, 20, 20))
    path = tmp_path / "bar.stl"
    bar.export(path)
    records = list(score_files([path], ("print_checks",), workers=1))
    out = tmp_path / "g"
    build_scores_gallery(records, out, workers=1, turntables=0, progress=False)
    files = list((out / "files").glob("*.3mf"))
    assert len(files) == 1
    got = trimesh.load(files[0], force="mesh")
    assert got.extents.max() == pytest.approx(300, abs=0.5)
    page = (out / "shapes" / f"{files[0].stem}.html").read_text()
    assert "300 mm on its longest side" in page and "60 mm" not in page
    assert math.isclose(max(records[0].printability["size_mm"]), 300, abs_tol=0.5)
