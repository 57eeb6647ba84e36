"""``gielis score``: the table, JSON/CSV, reasons, exit codes, interruption and resume."""

from __future__ import annotations

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import gielis
from gielis.cli import main

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "filescore"))
from _broken_files import BROKEN, GOOD, make_broken, make_good  # noqa: E402

MEASURES = "axis_symmetry,print_checks,view_complexity"


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    d = tmp_path_factory.mktemp("mixed")
    make_good(d)
    make_broken(d)
    return d


def _score(capsys, *argv):
    rc = main(["score", *map(str, argv)])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_mixed_folder_reports_every_broken_file_and_scores_the_rest(mixed, tmp_path, capsys):
    js, cs = tmp_path / "s.json", tmp_path / "s.csv"
    rc, out, err = _score(capsys, mixed, "--measures", MEASURES, "--json", js, "--csv", cs)
    assert rc == 1
    lines = {ln.split()[0].rsplit("/", 1)[-1]: ln for ln in out.splitlines()[1:]}
    for name, phrase in BROKEN.values():
        assert "FAILED" in lines[name] and phrase in lines[name], lines[name]
    for name in GOOD:
        assert "FAILED" not in lines[name]
    assert "open mesh" in lines["open.ply"] and " passes at " in lines["star.stl"]
    assert f"scored {len(GOOD)} of {len(GOOD) + len(BROKEN)} files" in err

    doc = json.loads(js.read_text())
    assert doc["complete"] and "view_complexity" in doc["scores"]
    files = {Path(f["file"]).name: f for f in doc["files"]}
    assert set(files) == {n for n, _ in BROKEN.values()} | set(GOOD)
    for name, phrase in BROKEN.values():
        assert phrase in files[name]["error"]
    assert files["star.stl"]["error"] is None
    assert set(files["star.stl"]["scores"]) == set(doc["scores"])
    assert files["open.ply"]["printability"]["watertight"] is False

    rows = {Path(r["file"]).name: r for r in csv.DictReader(cs.open())}
    assert set(rows) == set(files)
    assert all(rows[n]["error"] for n, _ in BROKEN.values())
    assert float(rows["star.stl"]["view_complexity"]) == pytest.approx(
        files["star.stl"]["scores"]["view_complexity"])
    assert rows["open.ply"]["printable"] == "no"


def test_all_good_exits_0_and_sort_puts_best_first(mixed, capsys):
    rc, out, _ = _score(capsys, *(mixed / n for n in GOOD), "--measures", MEASURES,
                        "--sort", "view_complexity")
    assert rc == 0
    col = out.splitlines()[0].split().index("view_complexity")
    values = [float(ln.split()[col]) for ln in out.splitlines()[1:]]
    assert values == sorted(values, reverse=True)  # view_complexity is maximized


@pytest.mark.parametrize("argv,needle", [
    (["--measures", "nope"], "unknown measure 'nope'"),
    (["--measures", "paper_fitness"], "needs a genome"),
    (["--sort", "nope"], "--sort 'nope' is not a score"),
    (["--resume"], "--resume needs --json or --csv"),
    (["--workers", "0"], "--workers 0"),
    (["--max-triangles", "2"], "--max-triangles 2 is too small"),
])
def test_bad_arguments_exit_2_with_one_line(mixed, capsys, argv, needle):
    rc, out, err = _score(capsys, mixed / "star.stl", *argv)
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1 and not out


def test_gallery_of_scored_files(mixed, tmp_path, capsys):
    out = tmp_path / "gal"
    rc, _, _ = _score(capsys, mixed / "star.stl", mixed / "empty.stl", "--measures", MEASURES,
                      "--gallery", out, "--sort", "view_complexity")
    assert rc == 1
    index = (out / "index.html").read_text()
    assert "star.stl" in index and "empty" in index


def test_no_paths_and_empty_folder_exit_2(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        main(["score"])
    assert e.value.code == 2
    rc, _, err = _score(capsys, tmp_path)
    assert rc == 2 and "no mesh files found" in err


def _folder_of(tmp_path, n):
    d = tmp_path / "in"
    d.mkdir()
    for i in range(n):
        gielis.export_mesh(gielis.preset("sphere").mesh(8 + i), d / f"m{i:02d}.stl")
    (d / "bad.stl").write_bytes(b"")
    return d


def test_interrupted_batch_resumes_with_nothing_twice_and_nothing_lost(tmp_path, capsys,
                                                                       monkeypatch):
    import gielis.filescore.batch as files

    def numbers(mesh, names):  # a stand-in measure: the triangle count, for every output
        return {o: float(len(mesh.faces)) for o in files.output_names(names)}, {}

    d = _folder_of(tmp_path, 8)
    js, cs = tmp_path / "s.json", tmp_path / "s.csv"
    seen: list[int] = []

    def scorer(mesh, names, **_):
        if len(seen) == 5:
            raise KeyboardInterrupt  # as if Ctrl-C arrived while scoring the sixth mesh
        seen.append(len(mesh.faces))
        return numbers(mesh, names)

    monkeypatch.setattr(files, "registry_scorer", scorer)
    argv = ["score", str(d), "--measures", "axis_symmetry", "--json", str(js),
            "--csv", str(cs), "--save-every", "2"]
    assert main(argv) == 130
    assert "run the same command with --resume" in capsys.readouterr().err
    doc = json.loads(js.read_text())
    assert not doc["complete"] and len(doc["files"]) == 6  # 5 scored + the bad one (first)
    first = {f["file"] for f in doc["files"]}

    seen.clear()
    seen_again: list[int] = []

    def scorer2(mesh, names, **_):
        seen_again.append(len(mesh.faces))
        return numbers(mesh, names)

    monkeypatch.setattr(files, "registry_scorer", scorer2)
    assert main([*argv, "--resume"]) == 1  # the empty file still fails
    doc = json.loads(js.read_text())
    assert doc["complete"] and len(doc["files"]) == 9
    assert len(seen_again) == 9 - len(first)  # only the unscored files were scored
    tri = [f["scores"]["axis_symmetry"] for f in doc["files"] if f["error"] is None]
    assert sorted(tri) == sorted(2 * (8 + i) * (8 + i - 1) for i in range(8))
    assert len(list(csv.DictReader(cs.open()))) == 9

    # touching a file makes resume score it again; the rest are kept
    seen_again.clear()
    p = d / "m03.stl"
    os.utime(p, ns=(p.stat().st_atime_ns, p.stat().st_mtime_ns + 10**9))
    assert main([*argv, "--resume"]) == 1
    assert seen_again == [2 * 11 * 10]


@pytest.mark.slow
def test_killed_process_leaves_valid_json_and_resume_completes(tmp_path):
    d = _folder_of(tmp_path, 12)
    js = tmp_path / "s.json"
    cmd = [sys.executable, "-m", "gielis.cli", "score", str(d), "--json", str(js),
           "--save-every", "1", "--measures", "view_complexity,axis_symmetry"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if js.exists() and len(json.loads(js.read_text())["files"]) >= 3:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = json.loads(js.read_text())  # never half-written, even when killed
    done = len(partial["files"])
    assert 3 <= done and not os.listdir(tmp_path / "in") == []
    out = subprocess.run([*cmd, "--resume"], capture_output=True, text=True)
    assert out.returncode == 1, out.stderr
    doc = json.loads(js.read_text())
    assert doc["complete"] and len(doc["files"]) == 13
    assert len({f["path"] for f in doc["files"]}) == 13
    kept = sum(f["error"] is None for f in partial["files"])  # failed files are retried
    assert f", {kept} from the earlier output" in out.stderr
    assert all(not math.isnan(f["scores"]["axis_symmetry"] or math.nan)
               for f in doc["files"] if f["error"] is None)


# --- never lose or overwrite a user's data (issue 12) ----------------------------------

@pytest.mark.parametrize("which", ["json", "csv", "both-same", "hardlink", "symlink"])
def test_an_output_that_is_an_input_or_another_output_is_refused(tmp_path, capsys, which):
    d = _folder_of(tmp_path, 2)
    mesh = d / "m00.stl"
    before = mesh.read_bytes()
    if which == "json":
        argv = ["--json", mesh]
    elif which == "csv":
        argv = ["--csv", d / "." / "m01.stl"]  # the same file by another spelling
    elif which == "both-same":
        argv = ["--json", tmp_path / "out.x", "--csv", tmp_path / "sub" / ".." / "out.x"]
        (tmp_path / "sub").mkdir()
    elif which == "hardlink":
        os.link(mesh, tmp_path / "alias.json")
        argv = ["--json", tmp_path / "alias.json"]
    else:
        (tmp_path / "link.csv").symlink_to(mesh)
        argv = ["--csv", tmp_path / "link.csv"]
    rc, out, err = _score(capsys, d, "--measures", "axis_symmetry", *argv)
    assert rc == 2 and len(err.strip().splitlines()) == 1 and not out, err
    assert "same file" in err or "also an input" in err
    assert mesh.read_bytes() == before
    assert not (tmp_path / "out.x").exists()


def test_outputs_are_readable_by_others_under_umask_022(tmp_path, capsys):
    old = os.umask(0o022)
    try:
        js, cs = tmp_path / "s.json", tmp_path / "s.csv"
        gielis.export_mesh(gielis.preset("sphere").mesh(8), tmp_path / "m.stl")
        gielis.export_mesh(gielis.preset("sphere").mesh(8), tmp_path / "m.3mf")
        rc, _, _ = _score(capsys, tmp_path / "m.stl", "--measures", "axis_symmetry",
                          "--json", js, "--csv", cs)
        assert rc == 0
        for p in (js, cs, tmp_path / "m.stl", tmp_path / "m.3mf"):
            assert (p.stat().st_mode & 0o777) == 0o644, (p, oct(p.stat().st_mode))
    finally:
        os.umask(old)


def _stand_in(monkeypatch, fail: set[str] | None = None):
    """Score with a stand-in (the triangle count); names in ``fail`` fail to score."""
    import gielis.filescore.batch as files

    calls: list[int] = []

    def scorer(mesh, names, **_):
        calls.append(len(mesh.faces))
        return {o: float(len(mesh.faces)) for o in files.output_names(names)}, {}

    monkeypatch.setattr(files, "registry_scorer", scorer)
    return calls


def test_resume_retries_failed_files(tmp_path, capsys, monkeypatch):
    d = _folder_of(tmp_path, 3)
    js = tmp_path / "s.json"
    calls = _stand_in(monkeypatch)
    argv = [d, "--measures", "axis_symmetry", "--json", js]
    assert _score(capsys, *argv)[0] == 1  # bad.stl is empty
    assert len(calls) == 3
    gielis.export_mesh(gielis.preset("sphere").mesh(20), d / "bad.stl")  # the user fixes it
    calls.clear()
    rc, _, err = _score(capsys, *argv, "--resume")
    assert rc == 0 and calls == [len(gielis.load_mesh(d / "bad.stl").faces)]
    assert "3 from the earlier output" in err
    doc = json.loads(js.read_text())
    assert all(f["error"] is None for f in doc["files"]) and len(doc["files"]) == 4


@pytest.mark.parametrize("out", ["s.json", "s.csv"])
def test_resume_with_fewer_measures_keeps_the_other_columns(tmp_path, capsys, monkeypatch,
                                                           out):
    d = _folder_of(tmp_path, 3)
    o = tmp_path / out
    _stand_in(monkeypatch)
    _score(capsys, d, "--measures", "axis_symmetry,normal_hist", f"--{o.suffix[1:]}", o)
    gielis.export_mesh(gielis.preset("sphere").mesh(30), d / "new.stl")
    _score(capsys, d, "--measures", "normal_hist", f"--{o.suffix[1:]}", o, "--resume")
    if o.suffix == ".json":
        doc = json.loads(o.read_text())
        assert {"axis_symmetry", "normal_hist_dfn"} <= set(doc["scores"])
        old = [f for f in doc["files"] if Path(f["file"]).name == "m00.stl"][0]
        assert old["scores"]["axis_symmetry"] is not None
    else:
        rows = {Path(r["file"]).name: r for r in csv.DictReader(o.open())}
        assert "axis_symmetry" in rows["m00.stl"] and rows["m00.stl"]["axis_symmetry"]
        assert rows["new.stl"]["axis_symmetry"] == ""  # not asked for this time
        assert rows["new.stl"]["normal_hist_dfn"]


@pytest.mark.parametrize("content", ["{not json", '{"files": 3}', "\xff\xfe"])
def test_resume_from_a_corrupt_output_exits_2_and_keeps_it(tmp_path, capsys, content):
    d = _folder_of(tmp_path, 1)
    js = tmp_path / "s.json"
    js.write_bytes(content.encode("latin-1"))
    rc, out, err = _score(capsys, d, "--measures", "axis_symmetry", "--json", js, "--resume")
    assert rc == 2 and "--resume" in err and len(err.strip().splitlines()) == 1
    assert js.read_bytes() == content.encode("latin-1")  # not overwritten


def _records(path):
    """The JSON's records without their timings: what an undisturbed batch repeats."""
    doc = json.loads(Path(path).read_text())
    return [{k: v for k, v in f.items() if k != "seconds"} for f in doc["files"]]


def test_two_batches_on_one_json_the_second_exits_2_and_the_first_is_undisturbed(
        tmp_path, capsys):
    folder = tmp_path / "in"
    for i in range(8):
        gielis.export_mesh(gielis.preset("star" if i % 2 else "cube").mesh(24 + 4 * i),
                           folder / f"s{i}.stl")
    alone = tmp_path / "alone.json"
    assert main(["score", str(folder), "--measures", "axis_symmetry,view_complexity",
                 "--json", str(alone), "-q"]) == 0
    out = tmp_path / "out.json"
    first = subprocess.Popen([sys.executable, "-m", "gielis.cli", "score", str(folder),
                              "--measures", "axis_symmetry,view_complexity", "--json",
                              str(out), "--resume", "--save-every", "1", "-q"])
    try:
        deadline = time.monotonic() + 120
        while not out.exists():  # its first partial save: it is scoring now
            assert first.poll() is None and time.monotonic() < deadline
            time.sleep(0.05)
        rc, _, err = _score(capsys, folder, "--measures", "axis_symmetry,view_complexity",
                            "--json", out, "--resume")
        running = first.poll() is None
        assert first.wait(timeout=300) == 0
    finally:
        first.kill()
    assert running  # the second batch came while the first was writing
    assert rc == 2 and err.count("\n") == 1, err
    assert f"{out} is being written by process {first.pid}" in err
    assert _records(out) == _records(alone)
    assert not (tmp_path / ".out.json.lock").exists()


def test_the_table_fits_an_80_column_terminal_and_wide_shows_every_score(mixed, tmp_path,
                                                                        capsys, monkeypatch):
    monkeypatch.setenv("COLUMNS", "80")
    js = tmp_path / "s.json"
    rc, out, err = _score(capsys, mixed, "--json", js, "--sort", "intricacy")
    assert rc == 1
    lines = out.splitlines()
    assert max(len(ln) for ln in lines) <= 80, max(lines, key=len)
    head = lines[0].split()
    doc = json.loads(js.read_text())
    assert head[0] == "file" and head[1] == "intricacy"  # the sorted score comes first
    assert set(head[1:-2]) < set(doc["scores"])  # chosen columns...
    assert "--wide shows them all" in err
    for name, _ in BROKEN.values():  # every file keeps its row, failures say so
        row = next(ln for ln in lines[1:] if name in ln)
        assert "FAILED" in row
    for f in doc["files"]:  # ...while the JSON keeps every score of every scored file
        if f["error"] is None:
            assert set(f["scores"]) == set(doc["scores"])

    rc, out, err = _score(capsys, mixed, "--sort", "intricacy", "--wide")
    head = out.splitlines()[0].split()
    assert head[1:-2] == doc["scores"]  # every score, in the outputs' order
    assert "more scores" not in err


def test_the_table_shows_the_values_the_json_holds_best_first(mixed, tmp_path, capsys):
    """Every cell of the printed table is the JSON's value of that file and score, to the
    table's rounding, under the right header; sorted by a minimized score, the rows go from
    its lowest value up (files without it last).

    Bug guarded: columns shifted against their headers (a score shown under another's
    name), a row showing another file's scores, a minimized score sorted high first: the
    other tests read the JSON or the header, not the numbers a user reads off the screen.
    """
    js = tmp_path / "s.json"
    key = "normal_hist_entropy"  # minimized
    rc, out, _ = _score(capsys, *(mixed / n for n in GOOD), "--measures",
                        "normal_hist,view_complexity,print_checks", "--json", js,
                        "--sort", key, "--wide")
    assert rc == 0
    doc = json.loads(js.read_text())
    files = {Path(f["file"]).name: f["scores"] for f in doc["files"]}
    lines = out.splitlines()
    head = lines[0].split()
    names = head[1:-2]
    assert names == doc["scores"] and len(names) >= 8  # --wide: every score, in order
    shown = []
    for line in lines[1:]:
        cells = line.split()
        name = next(n for n in files if cells[0].endswith(n))
        shown.append(name)
        for col, cell in zip(names, cells[1:1 + len(names)], strict=True):
            v = files[name][col]
            if v is None or (isinstance(v, float) and math.isnan(v)):
                assert cell == "-", (name, col, cell)
            else:
                assert math.isclose(float(cell), v, rel_tol=5e-4, abs_tol=5e-5), \
                    (name, col, cell, v)
    assert sorted(shown) == sorted(GOOD)
    want = sorted(files, key=lambda n: (math.isnan(files[n][key]), files[n][key]))
    assert [files[n][key] for n in shown] == [files[n][key] for n in want]
    assert len({files[n][key] for n in shown}) >= 3  # the order says something
