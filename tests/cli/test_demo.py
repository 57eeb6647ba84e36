"""``make demo`` twice: the second run reuses what the first made and exits 0.

The demo's entry point (``python -m gielis.cli.demo``) runs with small settings here:
two presets and a 12-evaluation run instead of 29 presets and 216 evaluations.
"""

from __future__ import annotations

import os
import re

import pytest

import gielis.cli.demo as demo
from gielis.cli.main import build_parser
from gielis.shapes.presets import PRESETS


@pytest.fixture
def small_demo(monkeypatch):
    keep = ("range20-run1", "sphere")
    monkeypatch.setattr(demo, "PRESETS", {k: PRESETS[k] for k in keep})
    monkeypatch.setattr(demo, "DEMO_RUN", dict(
        algorithm="nsga2", pop=6, generations=1, seed=1, workers=1, resolution=24,
        objectives=("formula_symmetry", "radius_differential")))
    monkeypatch.setattr(demo, "GALLERY_WORKERS", 1)


def _mtimes(out):
    return {p.relative_to(out).as_posix(): p.stat().st_mtime_ns
            for p in out.rglob("*") if p.is_file() and "gallery" not in p.parts}


@pytest.mark.slow
def test_the_demo_twice_reuses_its_work_and_rebuilds_a_stale_gallery(small_demo, tmp_path,
                                                                    capsys):
    out = tmp_path / "demo"
    assert demo.main(["--out", str(out)]) == 0
    first = capsys.readouterr()
    index = out / "gallery" / "index.html"
    assert index.is_file() and "Traceback" not in first.err
    before, page = _mtimes(out), index.stat().st_mtime_ns

    assert demo.main(["--out", str(out)]) == 0  # again: nothing redone, no traceback
    second = capsys.readouterr()
    assert "reusing the finished run" in second.out and "keeping" in second.out
    assert "(1 kept)" in second.out and "(2 kept)" in second.out
    assert _mtimes(out) == before and index.stat().st_mtime_ns == page
    assert second.err == ""

    # A run newer than its gallery (the run redone by hand): the gallery is rebuilt in place.
    summary = out / "run" / "summary.json"
    os.utime(summary, ns=(page + 10**9, page + 10**9))
    assert demo.main(["--out", str(out)]) == 0
    third = capsys.readouterr()
    assert index.stat().st_mtime_ns > page and "Traceback" not in third.err


def _flags_of(command: str) -> set[str]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return {o for a in sub.choices[command]._actions for o in a.option_strings}


def test_score_into_a_gallery_folder_names_only_score_s_flags(tmp_path, capsys):
    import gielis
    from gielis.cli import main

    gielis.export_mesh(gielis.preset("cube").mesh(16), tmp_path / "c.stl")
    site = tmp_path / "site"
    site.mkdir()
    (site / "index.html").write_text("<html></html>")
    assert main(["score", str(tmp_path / "c.stl"), "--gallery", str(site)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "already exists" in err
    line = err.split("rebuild it with:")[0]  # the command it suggests is gielis gallery's
    assert set(re.findall(r"(?<![\w-])--[a-z][a-z-]*", line)) <= _flags_of("score")
    assert "--force" in err.split("rebuild it with:")[1]
    assert "--force" in _flags_of("gallery") and "--force" not in _flags_of("score")
