"""Shared gallery fixtures: one small run, one scored folder, their galleries, a browser."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

XSS_NAME = "<img src=x onerror=alert(1)>.stl"
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


@pytest.fixture(scope="session")
def run_dir(tmp_path_factory) -> Path:
    """A two-generation NSGA-II run (about 15 s), made once per session."""
    from gielis.evolve import RunConfig, run_evolution

    d = tmp_path_factory.mktemp("run") / "demo-run"
    run_evolution(RunConfig(algorithm="nsga2", objectives=("view_complexity", "mirror_symmetry"),
                            pop=8, generations=2, workers=1, resolution=32, seed=1), d,
                  progress=lambda s: None)
    return d


@pytest.fixture(scope="session")
def run_gallery(run_dir, tmp_path_factory) -> Path:
    """The run's gallery, with turntables for the first four shapes."""
    from gielis.gallery import build_run_gallery

    out = tmp_path_factory.mktemp("run-gallery")
    build_run_gallery(run_dir, out, workers=2, turntables=4, progress=False)
    return out


@pytest.fixture(scope="session")
def scores_json(tmp_path_factory) -> Path:
    """Scores of three good files (one with a hostile name) and two broken ones."""
    import gielis
    from gielis.filescore.batch import score_files
    from gielis.filescore.outputs import write_json

    d = tmp_path_factory.mktemp("files")
    gielis.export_mesh(gielis.preset("star").mesh(48), d / "star.stl")
    gielis.export_mesh(gielis.preset("cube").mesh(48), d / XSS_NAME)
    gielis.export_mesh(gielis.preset("heart").mesh(48), d / "heart.obj")
    (d / "empty.stl").write_bytes(b"")
    (d / "garbage.stl").write_bytes(b"solid x\nthis is not a mesh\n")
    names = ("view_complexity", "mirror_symmetry", "axis_symmetry", "print_checks")
    paths = sorted(d.iterdir())
    records = list(score_files(paths, names, workers=1))
    out = d / "scores.json"
    scores = [o for r in records for o in r.scores]
    write_json(out, records, score_names=list(dict.fromkeys(scores)), complete=True)
    return out


@pytest.fixture(scope="session")
def scores_gallery(scores_json, tmp_path_factory) -> Path:
    from gielis.gallery import build_scores_gallery

    out = tmp_path_factory.mktemp("scores-gallery")
    build_scores_gallery(scores_json, out, workers=1, turntables=2, progress=False)
    return out


@pytest.fixture(scope="session")
def browser():
    """Headless Debian Chromium through Playwright (its own browser download is not used)."""
    if not os.path.exists(CHROMIUM) and not shutil.which("chromium"):
        pytest.skip(f"{CHROMIUM} is missing: install Debian's chromium to run browser tests")
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")
    with sync_api.sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM if os.path.exists(CHROMIUM)
                               else shutil.which("chromium"), args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser):
    """A fresh page that records console errors and failed requests in ``page.problems``."""
    ctx = browser.new_context(viewport={"width": 1280, "height": 800})
    p = ctx.new_page()
    p.problems = []
    p.on("console", lambda m: p.problems.append(f"console {m.type}: {m.text}")
         if m.type == "error" else None)
    p.on("pageerror", lambda e: p.problems.append(f"page error: {e}"))
    # A navigation cancels the old page's pending (lazy) image loads: ERR_ABORTED is that,
    # not a missing file (missing files fail with ERR_FILE_NOT_FOUND).
    p.on("requestfailed", lambda r: p.problems.append(f"failed request: {r.url} ({r.failure})")
         if "ERR_ABORTED" not in (r.failure or "") else None)
    yield p
    ctx.close()


def screenshot(page, name: str, folder: Path, *, full_page: bool = True, element=None) -> Path:
    """Save a screenshot (the page, or one element) in ``folder`` for people to look at."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"gallery-{name}.png"
    if element is not None:
        element.screenshot(path=str(path))
    else:
        page.screenshot(path=str(path), full_page=full_page)
    return path


@pytest.fixture(scope="session")
def xss_name() -> str:
    """A file name that would run script if a page inserted it as HTML."""
    return XSS_NAME


@pytest.fixture(scope="session")
def shot(tmp_path_factory):
    """``shot(page, name, element=None)``: a screenshot under pytest's temporary folder
    (``<basetemp>/screenshots``), never in the repository."""
    folder = tmp_path_factory.getbasetemp() / "screenshots"

    def take(page, name: str, *, full_page: bool = True, element=None) -> Path:
        return screenshot(page, name, folder, full_page=full_page, element=element)
    return take
