"""The gielis command answers at once, names typos, and reads runs without the heavy stack."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "trimesh", "pymoo", "OpenGL", "pyrender", "matplotlib", "cv2", "scipy")


def _loaded_after(argv: list[str], tmp_path) -> set[str]:
    code = ("import sys, runpy\n"
            f"sys.argv = ['gielis', *{argv!r}]\n"
            "try:\n    runpy.run_module('gielis.cli.main', run_name='__main__')\n"
            "except SystemExit:\n    pass\n"
            f"print('MODULES', ' '.join(m for m in {HEAVY!r} if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=tmp_path).stdout
    line = [x for x in out.splitlines() if x.startswith("MODULES")][-1]
    return set(line.split()[1:])


@pytest.mark.parametrize("argv", [["--help"], ["runs", "nowhere"], ["show", "--help"],
                                  ["gallery", "--help"], ["evolve", "--help"]])
def test_help_and_listing_import_no_heavy_library(argv, tmp_path):
    assert _loaded_after(argv, tmp_path) == set()


def test_measures_lists_from_the_cache_without_heavy_imports(tmp_path, monkeypatch, capsys):
    from gielis.cli.main import main

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    assert "trimesh" in _loaded_after(["measures"], tmp_path)     # the first run builds it
    assert _loaded_after(["measures"], tmp_path) == set()
    code = "from gielis.cli.main import main; main(['measures'])"
    warm = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=tmp_path).stdout
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "empty"))
    assert main(["measures"]) == 0                                 # built here, afresh
    assert warm == capsys.readouterr().out and "view_complexity [default]" in warm


def test_presets_needs_numpy_only(tmp_path):
    assert _loaded_after(["presets"], tmp_path) <= {"numpy"}


def test_a_typo_in_an_option_is_named():
    from gielis.cli.main import main

    r = subprocess.run([sys.executable, "-m", "gielis.cli.main", "shape", "--presett", "star"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "--presett" in r.stderr and "did you mean --preset?" in r.stderr
    assert main(["shape", "--pres", "star"]) == 0          # an abbreviation still works


def _fake_run(folder, status: str, front: list[dict] | None = None):
    from gielis.evolve.store import RunStore

    folder.mkdir(parents=True)
    cfg = {"algorithm": "nsga2", "objectives": ["a", "b"], "generations": 3, "pop": 4,
           "seed": 1, "genome": "supershape", "range": "0-60"}
    (folder / "config.json").write_text(json.dumps({"config": cfg}))
    with RunStore(folder / "run.sqlite") as st:
        st.set_meta("status", status)
    if front is not None:
        (folder / "summary.json").write_text(json.dumps({"front": front}))


def test_runs_and_show_say_the_same_status(tmp_path, capsys):
    from gielis.cli.main import main

    _fake_run(tmp_path / "runs" / "r1", "running")
    assert main(["runs", str(tmp_path / "runs")]) == 0
    listed = capsys.readouterr().out
    assert main(["show", str(tmp_path / "runs" / "r1")]) == 0
    shown = capsys.readouterr().out
    assert "incomplete" in listed and "incomplete" in shown
    assert "running" not in listed + shown


def test_show_marks_final_set_members_that_are_the_same_shape(tmp_path, capsys):
    from gielis.cli.main import main

    same = {"view_complexity": 0.3, "mirror_symmetry": 0.9}
    front = [{"genome": {"m1": 0.0, "n11": 1.0}, "objectives": {"a": 1.0, "b": 2.0},
              "measures": same},
             {"genome": {"m1": 0.0, "n11": 7.0}, "objectives": {"a": 1.0, "b": 2.0},
              "measures": dict(same)},
             {"genome": {"m1": 5.0, "n11": 7.0}, "objectives": {"a": 0.5, "b": 3.0},
              "measures": {"view_complexity": 0.4, "mirror_symmetry": 0.8}}]
    _fake_run(tmp_path / "r", "complete", front)
    assert main(["show", str(tmp_path / "r")]) == 0
    rows = [x for x in capsys.readouterr().out.splitlines() if x.strip()[:1].isdigit()]
    assert "same shape as #0" in rows[1]
    assert "same shape" not in rows[0] and "same shape" not in rows[2]
