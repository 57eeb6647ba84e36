"""Shared fixtures: small interactive sessions, a raw HTTP client, headless Chromium."""

from __future__ import annotations

import http.client
import json
import os
import shutil
import sqlite3
import threading
from pathlib import Path

import pytest

from gielis.interactive import SessionConfig

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


@pytest.fixture
def small_config():
    """A quick run: 4 donuts a generation, 2 generations, coarse supershape grid."""
    def make(**kw):
        base = dict(pop=4, generations=2, seed=3, resolution=32)
        base.update(kw)
        return SessionConfig(**base)
    return make


def stored_ratings(run_dir: Path) -> tuple[list, list]:
    """(current ratings, every rating ever logged) read straight from run.sqlite."""
    db = sqlite3.connect(str(run_dir / "run.sqlite"))
    try:
        cur = db.execute("SELECT generation, idx, rating, source FROM ratings "
                         "ORDER BY generation, idx").fetchall()
        log = db.execute("SELECT generation, idx, rating, source FROM rating_log "
                         "ORDER BY id").fetchall()
    finally:
        db.close()
    return cur, log


class Raw:
    """Requests sent exactly as written (no path normalising), answers as (status, doc)."""

    def __init__(self, port: int):
        self.port = port

    def request(self, method: str, path: str, body: bytes | None = None,
                headers: dict | None = None) -> tuple[int, dict | bytes]:
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
        try:
            c.putrequest(method, path, skip_host=bool(headers and "Host" in headers),
                         skip_accept_encoding=True)
            for k, v in (headers or {}).items():
                c.putheader(k, v)
            if body is not None and not (headers and "Content-Length" in headers):
                c.putheader("Content-Length", str(len(body)))
            c.endheaders(body)
            r = c.getresponse()
            data = r.read()
        finally:
            c.close()
        if r.getheader("Content-Type", "").startswith("application/json"):
            return r.status, json.loads(data)
        return r.status, data

    def post(self, path: str, doc, **kw) -> tuple[int, dict]:
        body = doc if isinstance(doc, bytes) else json.dumps(doc).encode()
        return self.request("POST", path, body, {"Content-Type": "application/json", **kw})


@pytest.fixture
def in_browser():
    """Run ``fn(browser)`` with headless Debian Chromium, in a thread of its own.

    Playwright's sync API allows one running instance per thread, and the gallery tests
    keep theirs open for the whole session: a thread of our own has its own.
    """
    if not os.path.exists(CHROMIUM) and not shutil.which("chromium"):
        pytest.skip(f"{CHROMIUM} is missing: install Debian's chromium to run browser tests")
    sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")

    def run(fn):
        box = {}

        def target():
            try:
                with sync_api.sync_playwright() as pw:
                    b = pw.chromium.launch(executable_path=CHROMIUM if os.path.exists(CHROMIUM)
                                           else shutil.which("chromium"), args=CHROMIUM_ARGS)
                    try:
                        box["value"] = fn(b)
                    finally:
                        b.close()
            except BaseException as e:  # noqa: BLE001  (re-raised in the test's thread below)
                box["error"] = e

        t = threading.Thread(target=target)
        t.start()
        t.join()
        if "error" in box:
            raise box["error"]
        return box.get("value")
    return run


def screenshot(page, name: str, folder: Path) -> Path:
    """Keep a full-page screenshot in ``folder`` for people to look at."""
    path = folder / f"interactive-{name}.png"
    page.screenshot(path=str(path), full_page=True)
    return path


@pytest.fixture(scope="session")
def screenshots(tmp_path_factory):
    """Where the screenshots go: pytest's temporary folder (``pytest-of-USER/pytest-N/``,
    printed in the header with ``-v``), never the repository."""
    return tmp_path_factory.mktemp("screenshots")
