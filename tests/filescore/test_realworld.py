"""Scoring what people actually have, refusing what is hostile (issue 12).

Each class of real-world trouble is a generated corpus: seam-split files in every format,
STL variants slicers open, hostile headers and zip bombs, fuzzed files, odd names.
"""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import _corpus
import numpy as np
import pytest
import trimesh

from gielis.cli import main
from gielis.filescore import format_table, score_file, score_files, write_csv
from gielis.filescore.scorer import BLANK_VIEWS, MIN_COVERAGE
from gielis.gallery.scores_source import load_scores
from gielis.shapes import ParameterError


def _cheap(mesh, names, **_):
    """A stand-in scorer: the batch machinery and printability without rendering."""
    return {"faces": float(len(mesh.faces))}, {}


def _slicer_watertight(path: Path) -> bool:
    """Closed as a slicer sees it, computed here independently of gielis: corners welded by
    exact position (float32, as slicers read them), every edge in exactly two faces."""
    m = trimesh.load(path, force="mesh", process=False)
    v = np.asarray(m.vertices, dtype=np.float32)
    _, inv = np.unique(v, axis=0, return_inverse=True)
    f = inv.reshape(-1)[np.asarray(m.faces)]
    e = np.sort(f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, counts = np.unique(e, axis=0, return_counts=True)
    return bool(np.all(counts == 2))


@pytest.mark.slow
def test_batch_of_real_world_like_files_reports_watertight_as_a_slicer_does(tmp_path):
    files = dict(_corpus.write_seamed(tmp_path / "seam", scales=(1.0,)))
    files.update(_corpus.write_stl_variants(tmp_path / "stl"))
    opened = tmp_path / "open"
    opened.mkdir()
    for name, m in list(_corpus.solids().items())[:4]:  # a face missing: open, per a slicer
        v, f = _corpus.soup(m)
        trimesh.Trimesh(v, f[1:], process=False).export(opened / f"{name}-open.stl")
        trimesh.Trimesh(v, f[1:], process=False).export(opened / f"{name}-open.ply")
    paths = [*files, *sorted(opened.iterdir())]
    assert len(paths) >= 120
    recs = list(score_files(paths, ["normal_hist"], scorer=_cheap))
    assert [r.file for r in recs] == [str(p) for p in paths]
    wrong = []
    for p, r in zip(paths, recs, strict=True):
        want = _slicer_watertight(p) if p.suffix in (".stl",) else p.parent != opened
        if not r.ok or r.printability["watertight"] != want:
            wrong.append((p.name, r.error, r.printability and r.printability["watertight"]))
    assert not wrong, wrong
    assert sum(not r.printability["watertight"] for r in recs) == 8  # the test discriminates


def test_scores_do_not_depend_on_the_files_units(tmp_path):
    # 1e-9 collapsed to a point and 1e30 to shards before welding was made relative.
    base = trimesh.creation.icosphere(3)
    recs = []
    for s in (1e-9, 1.0, 1e30):
        v, f = _corpus.soup(base)
        p = tmp_path / f"s{s:g}.ply"
        trimesh.Trimesh(v * s, f, process=False).export(p)
        recs.append(score_file(p, ["view_complexity", "normal_hist", "area_hist",
                                   "axis_symmetry", "print_checks"], size=64))
    ref = recs[1]
    assert ref.ok and ref.printability["watertight"]
    # Print checks at the file's own size (a 1e-9 mm ball needs no support and prints as
    # nothing) depend on its units by design; the shape's measures and its topology not.
    by_size = {"print_ok", "printable_basic", "wall_mm", "support_share", "stable"}
    compared = [k for k in ref.scores if k not in by_size]
    assert {"view_complexity", "watertight", "axis_symmetry"} <= set(compared)
    for r in recs:
        assert r.ok and r.printability["watertight"], r.file
        for k in compared:
            assert r.scores[k] == pytest.approx(ref.scores[k], rel=1e-4, abs=1e-6), (r.file, k)


def test_nearly_blank_views_give_a_reason_not_perfection(tmp_path):
    shapes = {
        "needle.stl": trimesh.creation.cylinder(0.0005, 2),
        "apart.stl": trimesh.util.concatenate([
            trimesh.creation.icosphere(1, radius=0.01),
            trimesh.creation.icosphere(1, radius=0.01).apply_translation([100, 0, 0])]),
        "ball.stl": trimesh.creation.icosphere(2),
        "plate.stl": trimesh.creation.box((1, 1, 0.02)),  # thin but real: must be scored
    }
    for name, m in shapes.items():
        m.export(tmp_path / name)
    names = ["view_complexity", "mirror_symmetry", "area_hist"]
    recs = {Path(r.file).name: r
            for r in score_files(sorted(tmp_path.iterdir()), names, size=64)}
    for name in ("needle.stl", "apart.stl"):
        r = recs[name]
        assert r.ok and math.isnan(r.scores["view_complexity"])
        assert math.isnan(r.scores["mirror_symmetry"])
        assert r.reasons["mirror_symmetry"].startswith(BLANK_VIEWS)
        assert any(BLANK_VIEWS in n for n in r.notes)
        assert not math.isnan(r.scores["area_hist_dfn"])  # mesh measures are kept
    for name in ("ball.stl", "plate.stl"):
        r = recs[name]
        assert not math.isnan(r.scores["view_complexity"]), r.reasons
        assert not any(BLANK_VIEWS in n for n in r.notes)
    assert 0 < MIN_COVERAGE < 0.05


def test_render_warns_and_exits_1_on_a_blank_sheet(tmp_path, capsys):
    trimesh.creation.cylinder(0.0005, 2).export(tmp_path / "needle.stl")
    trimesh.creation.icosphere(2).export(tmp_path / "ball.stl")
    rc = main(["render", str(tmp_path / "needle.stl"), "-o", str(tmp_path / "n.png"),
               "--size", "32", "--views", "20"])
    err = capsys.readouterr().err
    assert rc == 1 and BLANK_VIEWS in err and (tmp_path / "n.png").exists()
    rc = main(["render", str(tmp_path / "ball.stl"), "-o", str(tmp_path / "b.png"),
               "--size", "32", "--views", "20"])
    assert rc == 0 and BLANK_VIEWS not in capsys.readouterr().err


def test_single_triangle_gets_a_plain_reason(tmp_path):
    p = tmp_path / "tri.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    r = score_file(p, ["area_hist", "normal_hist"])
    assert r.ok
    for k in ("area_hist_dfn", "normal_hist_dfn"):
        assert math.isnan(r.scores[k])
        assert "too little surface" in r.reasons[k] and "ValueError" not in r.reasons[k]


def test_control_characters_never_reach_the_table_or_csv_raw(tmp_path):
    names = ["new\nline.stl", "esc\x1b[2Jclear.stl", "tab\there.stl", "rtl\u202eltx.stl",
             "plain.stl", "nul\x07bell.stl"]
    for n in names:
        (tmp_path / n).write_bytes(_corpus.binary_stl(trimesh.creation.box()))
    (tmp_path / "bad\nname.stl").write_bytes(b"garbage")
    paths = sorted(tmp_path.iterdir())
    recs = list(score_files(paths, ["normal_hist"], scorer=_cheap))
    table = format_table(recs, ["faces"])
    assert len(table.splitlines()) == len(paths) + 1
    assert "\x1b" not in table and "\u202e" not in table and "\x07" not in table
    assert "\\n" in table and "\\x1b" in table
    out = tmp_path.parent / "ctl.csv"
    write_csv(out, recs, score_names=["faces"])
    raw = out.read_text()
    assert len(raw.splitlines()) == len(paths) + 1  # one physical line per file
    assert not any(c in raw for c in "\x1b\u202e\x07\t")
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == len(paths) and sum(bool(r["error"]) for r in rows) == 1


def test_every_path_problem_is_a_per_file_reason(tmp_path, capsys):
    d = tmp_path / "in"
    d.mkdir()
    (d / "good.stl").write_bytes(_corpus.binary_stl(trimesh.creation.box()))
    (d / "loop.stl").symlink_to(d / "loop2.stl")
    (d / "loop2.stl").symlink_to(d / "loop.stl")
    (d / "dangling.stl").symlink_to(d / "nowhere.stl")
    (d / "folder.stl").mkdir()
    (d / "sub").mkdir()
    (d / "sub" / "up").symlink_to(d)  # a folder loop for --recursive
    os.mkfifo(d / "pipe.stl")
    js = tmp_path / "s.json"
    rc = main(["score", str(d), str(d / "loop.stl"), "--recursive", "--measures",
               "normal_hist", "--json", str(js), "-q"])
    assert rc == 1
    files = {Path(f["file"]).name: f["error"] for f in json.loads(js.read_text())["files"]}
    assert files["good.stl"] is None
    assert "symlink loop" in files["loop.stl"] and "symlink loop" in files["loop2.stl"]
    assert "no such file" in files["dangling.stl"]
    assert "not a regular file" in files["pipe.stl"]
    assert "folder.stl" not in files  # a folder named like a mesh is not a file to score


@pytest.fixture(scope="module")
def fuzz_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("fuzz")
    _corpus.fuzzed(d, n_each=30)
    for p, _ in _corpus.hostile(d / "hostile").items():
        p.rename(d / p.name)
    return d


def test_fuzzed_batch_reports_every_file_once_with_a_score_or_one_line(fuzz_dir, tmp_path,
                                                                       capsys):
    js, cs = tmp_path / "s.json", tmp_path / "s.csv"
    before = {p: p.read_bytes() for p in fuzz_dir.iterdir() if p.is_file()}
    rc = main(["score", str(fuzz_dir), "--measures", "normal_hist,area_hist,axis_symmetry,"
               "print_checks", "--json", str(js), "--csv", str(cs)])
    out, err = capsys.readouterr()
    assert rc == 1 and "Traceback" not in out + err
    files = json.loads(js.read_text())["files"]
    assert sorted(f["file"] for f in files) == sorted(map(str, before))
    for f in files:
        if f["error"] is not None:
            assert f["error"] and "\n" not in f["error"] and "Error:" not in f["error"]
            assert "scoring failed" not in f["error"], f
        else:
            assert f["triangles"] > 0
    assert len(list(csv.DictReader(cs.open()))) == len(before)
    assert {p: p.read_bytes() for p in before} == before  # no input touched
    assert len(out.splitlines()) == len(before) + 1


_RSS_SCRIPT = textwrap.dedent("""
    import json, resource, sys
    from gielis.filescore import score_files
    def cheap(mesh, names, **_):
        return {"faces": float(len(mesh.faces))}, {}
    recs = list(score_files(sys.argv[1:], ["normal_hist"], scorer=cheap))
    peak_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"peak_mib": peak_mib, "errors": [r.error for r in recs]}))
""")

#: What a batch holding a zip bomb may use beyond the same batch without it, MiB.
BOMB_EXTRA_MIB = 64


@pytest.mark.slow  # deflating two 1 GiB bombs takes ~30 s on a shared 2-core machine
def test_peak_memory_of_a_batch_with_zip_bombs_stays_bounded(tmp_path):
    # A 3MF and a ZAE that inflate 1 GiB each; unchecked, the 3MF alone took 2.2 GB.
    _corpus.zip_bomb_3mf(tmp_path / "bomb.3mf", 1 << 30)
    _corpus.zip_bomb_zae(tmp_path / "bomb.zae", 1 << 30)
    assert (tmp_path / "bomb.3mf").stat().st_size < 4 * 2**20
    good = tmp_path / "good.stl"
    good.write_bytes(_corpus.binary_stl(trimesh.creation.icosphere(3)))

    def peak(*paths):
        out = subprocess.run([sys.executable, "-c", _RSS_SCRIPT, *map(str, paths)],
                             capture_output=True, text=True, timeout=300, check=True)
        return json.loads(out.stdout.splitlines()[-1])

    base = peak(good, good)
    bombed = peak(good, tmp_path / "bomb.3mf", tmp_path / "bomb.zae", good)
    assert bombed["errors"][0] is None and bombed["errors"][3] is None
    assert all("zip bomb" in e for e in bombed["errors"][1:3])
    extra = bombed["peak_mib"] - base["peak_mib"]
    print(f"peak RSS {base['peak_mib']:.0f} MiB without, {bombed['peak_mib']:.0f} MiB "
          f"with two 1 GiB zip bombs")
    assert extra < BOMB_EXTRA_MIB, (base, bombed)


# --- the scores gallery's source ------------------------------------------------------

def _records_for(tmp_path, names):
    paths = []
    for n in names:
        p = tmp_path / n
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(_corpus.binary_stl(trimesh.creation.box()))
        paths.append(p)
    return list(score_files(paths, ["normal_hist"], scorer=_cheap)), paths


def test_gallery_titles_tell_same_named_files_apart(tmp_path):
    recs, _ = _records_for(tmp_path, ["a/part.stl", "b/part.stl", "b/deep/part.stl"])
    entries, failed, _ = load_scores(recs)
    assert sorted(e.title for e in entries) == ["a/part.stl", "b/deep/part.stl",
                                                "b/part.stl"]
    assert len({e.slug for e in entries}) == 3
    one, _ = _records_for(tmp_path / "one", ["x.stl", "y.stl"])
    assert sorted(e.title for e in load_scores(one)[0]) == ["x.stl", "y.stl"]


def test_gallery_lists_deleted_sources_as_failed_not_broken_pictures(tmp_path):
    recs, paths = _records_for(tmp_path, ["kept.stl", "gone.stl"])
    paths[1].unlink()
    entries, failed, info = load_scores(recs)
    assert [e.title for e in entries] == ["kept.stl"]
    assert failed[0]["title"] == "gone.stl" and "gone" in failed[0]["error"]


def test_gallery_of_a_csv_is_a_clear_error(tmp_path, capsys):
    recs, _ = _records_for(tmp_path, ["a.stl"])
    cs = tmp_path / "s.csv"
    write_csv(cs, recs, score_names=["faces"])
    with pytest.raises(ParameterError, match="scored batch.s JSON"):
        load_scores(cs)
    rc = main(["gallery", str(cs), "-o", str(tmp_path / "site")])
    err = capsys.readouterr().err
    assert rc == 2 and "JSON" in err and "Traceback" not in err
