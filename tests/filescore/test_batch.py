"""gielis.filescore.batch: scoring mesh files, good and broken, in-process and in workers."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
import trimesh
from _broken_files import BROKEN, GOOD, make_broken, make_good

import gielis
from gielis.filescore import CRASH_REASON
from gielis.filescore.batch import FileResult, find_mesh_files, score_file, score_files
from gielis.filescore.outputs import read_results, write_csv, write_json

MESH_ONLY = ("normal_hist", "area_hist", "axis_symmetry", "print_checks")


def fake_scorer(mesh, names, **_):
    """A stand-in measure: cheap, deterministic, picklable (for the batch machinery)."""
    return {"tri": float(len(mesh.faces))}, {}


def crashing_scorer(mesh, names, **_):
    """Kills its worker for the 24-face open box, the way a segfault would."""
    if len(mesh.faces) == 10:
        os._exit(3)
    return fake_scorer(mesh, names)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("meshes")
    make_good(d)
    make_broken(d)
    return d


@pytest.mark.parametrize("kind", sorted(BROKEN))
def test_each_broken_kind_gives_one_line_reason(folder, kind):
    name, phrase = BROKEN[kind]
    r = score_file(folder / name, MESH_ONLY)
    assert not r.ok and phrase in r.error, r.error
    assert "\n" not in r.error and r.scores == {} and r.printability is None


def test_fifo_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.stl"
    os.mkfifo(fifo)
    assert "not a regular file" in score_file(fifo, MESH_ONLY).error


def test_good_files_score_and_open_mesh_says_so(folder):
    recs = {r.file.rsplit("/", 1)[-1]: r for r in score_files(
        [folder / n for n in GOOD], MESH_ONLY)}
    assert all(r.ok for r in recs.values())
    assert recs["star.stl"].printability["ok"] and recs["star.stl"].triangles == 2 * 32 * 31
    opened = recs["open.ply"]
    assert opened.printability["watertight"] is False and not opened.printability["ok"]
    assert math.isfinite(opened.scores["normal_hist_dfn"])
    assert recs["scene.glb"].triangles == 12 + 320  # both meshes of the scene, flattened


def test_partly_degenerate_mesh_is_scored_as_it_is_with_a_note(tmp_path):
    m = trimesh.creation.box()
    faces = np.vstack([m.faces, [[0, 0, 1], [2, 2, 2]]])
    trimesh.Trimesh(m.vertices, faces, process=False).export(tmp_path / "d.obj")
    r = score_file(tmp_path / "d.obj", MESH_ONLY)
    assert r.ok and r.triangles == 14 and "2 of 14 faces have zero area" in r.notes


def test_over_the_limit_is_simplified_or_refused(tmp_path):
    gielis.export_mesh(gielis.preset("star").mesh(64), tmp_path / "big.stl")  # 8064
    r = score_file(tmp_path / "big.stl", MESH_ONLY, max_triangles=2000)
    assert r.ok and r.simplified_from == 8064 and r.triangles <= 2000
    assert any("simplified from 8064" in n for n in r.notes)
    bad = score_file(tmp_path / "big.stl", MESH_ONLY, max_triangles=2)
    assert "cannot simplify" in bad.error


def test_view_measure_runs_and_unknown_or_genome_measures_are_refused(folder):
    r = score_file(folder / "star.stl", ["view_complexity"])
    assert 0 < r.scores["view_complexity"] < 1
    with pytest.raises(ValueError, match="unknown measure"):
        score_file(folder / "star.stl", ["no_such"])
    with pytest.raises(ValueError, match="needs a genome"):
        score_files([folder / "star.stl"], ["paper_fitness"])


def test_folder_discovery(folder, tmp_path):
    found = {p.name for p in find_mesh_files([folder])}
    assert set(GOOD) <= found and "empty.stl" in found
    (tmp_path / "sub").mkdir()
    (tmp_path / "notes.txt").write_text("not a mesh")
    gielis.export_mesh(trimesh.creation.box(), tmp_path / "sub" / "b.stl")
    assert find_mesh_files([tmp_path]) == []
    assert [p.name for p in find_mesh_files([tmp_path], recursive=True)] == ["b.stl"]
    # a missing path is kept so it is reported, and nothing is listed twice
    assert len(find_mesh_files([tmp_path / "x.stl", tmp_path / "x.stl"])) == 1


def test_workers_match_in_process_and_keep_order(folder):
    paths = sorted(folder.iterdir())
    one = list(score_files(paths, MESH_ONLY, workers=1))
    two = list(score_files(paths, MESH_ONLY, workers=2))
    assert [r.file for r in two] == [str(p) for p in paths]
    for a, b in zip(one, two, strict=True):
        assert a.error == b.error
        assert a.scores == pytest.approx(b.scores, nan_ok=True)


@pytest.mark.slow
def test_a_crashing_worker_loses_only_its_file(folder):
    paths = [folder / n for n in GOOD] + [folder / "empty.stl"]
    recs = list(score_files(paths, MESH_ONLY, workers=2, scorer=crashing_scorer))
    by = {r.file.rsplit("/", 1)[-1]: r for r in recs}
    assert by["open.ply"].error == f"{CRASH_REASON} (exit code 3)"
    assert all(by[n].ok for n in ("star.stl", "cube.obj", "scene.glb"))
    assert "empty" in by["empty.stl"].error


def _invariance_copies(tmp_path):
    base = gielis.preset("star").mesh(40)
    moved = base.copy()
    moved.apply_scale(23.7)
    moved.apply_translation([50.0, -20.0, 7.5])
    files = [tmp_path / "a_ascii.stl", tmp_path / "b_binary.stl", tmp_path / "c.obj",
             tmp_path / "d.ply", tmp_path / "e_moved.stl", tmp_path / "f_moved.obj"]
    files[0].write_text(trimesh.exchange.stl.export_stl_ascii(base))
    gielis.export_mesh(base, files[1])
    base.export(files[2])
    base.export(files[3])
    gielis.export_mesh(moved, files[4])
    moved.export(files[5])
    return files


@pytest.fixture(scope="module")
def placed(tmp_path_factory):
    recs = list(score_files(_invariance_copies(tmp_path_factory.mktemp("placed"))))
    assert all(r.ok for r in recs), [r.error for r in recs]
    return recs


def _assert_same(recs, names):
    ref = recs[0]
    for r in recs[1:]:
        assert r.triangles == ref.triangles
        for k in names:
            assert r.scores[k] == pytest.approx(ref.scores[k], rel=0.01, abs=1e-4), (r.file, k)


def test_scores_do_not_depend_on_format_or_placement(placed):
    # Every file default measure is a function of the shape alone: views are framed to the
    # unit sphere by render, histograms use angles and relative areas, symmetry is
    # normalized, the print checks are booleans. (The formula fitness, whose volume term is
    # not scale-invariant, needs a genome and is not a file measure.) The star has
    # thousands of flat edges and equal-area neighbours whose values sit at 0 and flip sign
    # between float32 (binary STL) and float64 files: this also checks the histograms keep
    # 0 inside a bin, not on an edge.
    # The print checks are not scale-invariant: a file is checked at its own size.
    at_size = {"wall_mm", "print_ok", "support_share", "stable", "parts"}
    names = [n for n in placed[0].scores if n not in at_size]
    assert {"view_complexity", "mirror_symmetry", "normal_hist_dfn", "area_hist_dfn",
            "axis_symmetry", "watertight"} <= set(names)
    _assert_same(placed, names)
    same_size = [r for r in placed if "moved" not in r.file]
    _assert_same(same_size, list(at_size))
    assert len({r.printability["verdict"] for r in same_size}) == 1


def test_records_round_trip_json_and_csv(folder, tmp_path):
    recs = list(score_files(sorted(folder.iterdir()), MESH_ONLY))
    names = sorted({k for r in recs for k in r.scores})
    write_json(tmp_path / "s.json", recs, score_names=names, complete=True)
    write_csv(tmp_path / "s.csv", recs, score_names=names)
    for out in ("s.json", "s.csv"):
        back = read_results(tmp_path / out)
        assert [b.key for b in back] == [r.key for r in recs]
        assert [b.error for b in back] == [r.error for r in recs]
        for a, b in zip(recs, back, strict=True):
            if a.ok:
                assert b.scores == pytest.approx(a.scores, nan_ok=True)
            else:  # a failed file has no scores; the CSV gives it empty cells
                assert all(math.isnan(v) for v in b.scores.values())
    assert sorted(os.listdir(tmp_path)) == ["s.csv", "s.json"]  # no temp files left


def test_failed_write_keeps_the_old_output(tmp_path, monkeypatch):
    out = tmp_path / "s.json"
    good = [FileResult(file="a.stl", scores={"x": 1.0})]
    write_json(out, good, score_names=["x"], complete=True)
    before = out.read_text()

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError):
        write_json(out, good * 3, score_names=["x"], complete=True)
    assert out.read_text() == before and os.listdir(tmp_path) == ["s.json"]


def test_failed_simplification_is_refused_with_the_reason(tmp_path, monkeypatch):
    import fast_simplification

    def broken(*a, **k):
        raise RuntimeError("decimation blew up")

    monkeypatch.setattr(fast_simplification, "simplify", broken)
    gielis.export_mesh(gielis.preset("star").mesh(32), tmp_path / "s.stl")
    r = score_file(tmp_path / "s.stl", MESH_ONLY, max_triangles=500)
    assert "over the limit 500" in r.error and "decimation blew up" in r.error


def dying_scorer(mesh, names, **_):
    os._exit(4)


@pytest.mark.slow
def test_workers_that_always_die_stop_the_batch_with_a_clear_error(folder):
    from gielis.filescore import WorkersFailing

    paths = [folder / n for n in GOOD] * 3
    with pytest.raises(WorkersFailing, match="died .* times in a row"):
        list(score_files(paths, MESH_ONLY, workers=2, scorer=dying_scorer))


def test_an_output_name_selects_its_measure(folder):
    from gielis.filescore.batch import file_measures

    assert file_measures(["normal_hist_dfn", "normal_hist"]) == ("normal_hist",)


def test_a_registered_reader_is_taken_by_a_folder_scan_and_scored(tmp_path, monkeypatch):
    import gielis.shapes.io as io

    # a format of our own: one triangle per line, nine numbers
    monkeypatch.setattr(io, "READERS", dict(io.READERS))
    box = trimesh.creation.box(extents=(1.0, 2.0, 3.0))
    (tmp_path / "box.tri").write_text("\n".join(
        " ".join(f"{c:.17g}" for c in tri.ravel()) for tri in box.triangles))
    gielis.export_mesh(box, tmp_path / "box.stl")
    assert [p.name for p in find_mesh_files([tmp_path])] == ["box.stl"]

    @io.register_reader("tri")
    def read_tri(path):
        corners = np.loadtxt(path).reshape(-1, 3, 3)
        return trimesh.Trimesh(corners.reshape(-1, 3),
                               np.arange(3 * len(corners)).reshape(-1, 3), process=False)

    assert [p.name for p in find_mesh_files([tmp_path])] == ["box.stl", "box.tri"]
    tri, stl = score_files(find_mesh_files([tmp_path]), ["axis_symmetry", "print_checks"])
    assert tri.error is None and tri.scores["watertight"] == 1.0   # welded as any file is
    for k, v in stl.scores.items():
        assert math.isclose(tri.scores[k], v, rel_tol=1e-6, abs_tol=1e-9), k


def test_every_format_written_is_read_back_and_taken_by_a_folder_scan():
    from gielis.shapes.io import EXPORTERS, READERS, reader_extensions

    assert set(EXPORTERS) <= set(READERS) and set(EXPORTERS) <= reader_extensions()
