"""One shape, one mesh: what a default run's gallery pictures, downloads and prints agree."""

from __future__ import annotations

import html
import json
import re
import shlex
import subprocess
import sys

import numpy as np
import pytest

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    """A small seeded nsga2 run on the defaults (per-genome mesh, print_ok required)."""
    from gielis.evolve import RunConfig, run_evolution
    from gielis.gallery import build_run_gallery

    d = tmp_path_factory.mktemp("one-mesh") / "run"
    cfg = RunConfig(objectives=("view_complexity", "mirror_symmetry"), pop=8, generations=1,
                    workers=1, seed=3)
    assert cfg.require == ("print_ok",) and cfg.resolution == 0  # the shipped defaults
    run_evolution(cfg, d, progress=lambda s: None, best_files=3)
    out = d.parent / "gallery"
    build_run_gallery(d, out, workers=1, turntables=0, progress=False)
    return d, out


def _checked(path):
    from gielis.aesthetics.printability import printability
    from gielis.shapes import load_mesh

    mesh = load_mesh(path)
    return np.asarray(mesh.extents), printability(mesh, size_mm=None)  # at its own size, mm


def test_picture_download_and_command_are_one_mesh_and_it_prints(default_run, tmp_path):
    from gielis.gallery.render_jobs import make_assets
    from gielis.gallery.run_source import load_run

    run_dir, gallery = default_run
    entries, _ = load_run(run_dir)
    finals = [e for e in entries if e.final and (gallery / "files" / f"{e.slug}.3mf").is_file()]
    assert finals, "the default run's gallery offers no download"
    for e in finals:
        # 1. the mesh the gallery pictures and print-checks (its own job, from scratch)
        job = {"slug": e.slug, "source": e.source, "out": str(tmp_path / "g"),
               "featured": False, "reuse": {}, "printability": True, "downloads": False}
        shown = make_assets(job)
        assert shown["error"] is None
        pic_size = np.asarray(shown["printability"]["size_mm"])
        # 2. the page's 3MF download, checked from scratch
        dl_size, dl = _checked(gallery / "files" / f"{e.slug}.3mf")
        # 3. the page's "make it yourself" command, run and checked from scratch
        page = (gallery / "shapes" / f"{e.slug}.html").read_text()
        cmd = html.unescape(re.search(r'<code id="command">(.*?)</code>', page).group(1))
        argv = shlex.split(cmd)
        subprocess.run([sys.executable, "-m", "gielis.cli.main", *argv[1:]], cwd=tmp_path,
                       check=True, capture_output=True)
        cmd_size, made = _checked(tmp_path / argv[-1])
        assert np.abs(np.sort(dl_size) - np.sort(pic_size)).max() <= 0.01
        assert np.abs(dl_size - cmd_size).max() <= 0.01
        assert dl["verdict"] == made["verdict"] == shown["printability"]["verdict"]
        # a default run gives makers printable shapes: the file passes when checked again
        assert dl["ok"] and made["ok"], (e.slug, dl["verdict"])


def test_every_final_shape_of_a_default_run_prints_from_its_file(default_run):
    run_dir, _ = default_run
    doc = json.loads((run_dir / "best" / "front.json").read_text())
    files = [run_dir / "best" / d["files"]["3mf"] for d in doc if "3mf" in d["files"]]
    assert files
    for f in files:
        _, report = _checked(f)
        assert report["ok"], (f.name, report["verdict"])
    summary = json.loads((run_dir / "summary.json").read_text())
    assert all(m["measures"]["print_ok"] == 1.0 for m in summary["front"])
