"""A whole interactive session in headless Chromium: click, keyboard, close, resume, finish."""

from __future__ import annotations

import pytest

from gielis.interactive import SessionConfig
from gielis.interactive.server import RatingServer

from .conftest import screenshot, stored_ratings

pytestmark = [pytest.mark.browser, pytest.mark.slow]  # a browser each: in make test-slow


def _page(browser, width=1280, height=900):
    ctx = browser.new_context(viewport={"width": width, "height": height})
    p = ctx.new_page()
    p.problems = []
    p.on("console", lambda m: p.problems.append(f"console {m.type}: {m.text}")
         if m.type == "error" else None)
    p.on("pageerror", lambda e: p.problems.append(f"page error: {e}"))
    ctx.on("response", lambda r: p.problems.append(f"{r.status}: {r.url}")
           if r.status >= 400 else None)
    return ctx, p


def _ratings_shown(page) -> list:
    return page.evaluate("""() => Array.from(document.querySelectorAll('.card')).map(c => {
        const b = c.querySelector('.stars button[aria-checked="true"]');
        return b ? Number(b.dataset.value) : null; })""")


def test_a_whole_session_by_click_and_keyboard(in_browser, tmp_path, screenshots):
    in_browser(lambda b: _whole_session(b, tmp_path / "run", screenshots))


def _whole_session(browser, d, screenshots):
    srv = RatingServer(d, SessionConfig(pop=4, generations=2, seed=4), workers=2).start()
    try:
        ctx, page = _page(browser)
        page.goto(srv.url)
        page.wait_for_selector("#shape-3 .stars button")
        assert page.locator("#title").inner_text() == "Generation 1 of 2"
        assert page.locator("#next").is_disabled()
        page.wait_for_function("() => Array.from(document.images).every(i => i.complete "
                               "&& i.naturalWidth > 0)")
        screenshot(page, "rate-desktop", screenshots)
        # by mouse
        page.locator("#shape-0 .stars button", has_text="7").click()
        page.locator("#shape-1 .stars button").nth(3).click()
        # by keyboard: focus has moved on to the first shape still unrated
        page.wait_for_function("() => document.querySelector('#shape-2').classList"
                               ".contains('focused')")
        page.keyboard.press("3")
        page.wait_for_function("() => document.querySelector('#shape-3').classList"
                               ".contains('focused')")
        page.keyboard.press("0")  # 0 is 10
        page.wait_for_function("() => !document.querySelector('#next').disabled")
        assert _ratings_shown(page) == [7, 4, 3, 10]
        assert page.locator("#progress").inner_text() == "4 of 4 rated"
        # a turntable on demand, turning by itself
        page.locator("#shape-0 .turn").click()
        sprite = page.locator("#shape-0 .sprite")
        sprite.wait_for()
        a = sprite.evaluate("e => e.style.backgroundPosition")
        page.wait_for_timeout(400)
        assert sprite.evaluate("e => e.style.backgroundPosition") != a
        # change of mind by keyboard: back to shape 1, rate 8
        page.keyboard.press("ArrowLeft")
        page.keyboard.press("ArrowLeft")
        page.keyboard.press("ArrowLeft")
        page.keyboard.press("8")
        page.wait_for_function("() => document.querySelector('#shape-0 .status')"
                               ".textContent.includes('8')")
        page.keyboard.press("Enter")
        page.wait_for_function("() => document.querySelector('#title').textContent"
                               " === 'Generation 2 of 2'", timeout=120_000)
        page.wait_for_selector("#shape-3 .stars button")
        assert _ratings_shown(page) == [None] * 4
        page.keyboard.press("5")
        page.locator("#shape-1 .stars button", has_text="9").click()
        page.wait_for_function("() => document.querySelector('#progress').textContent"
                               " === '2 of 4 rated'")
        assert page.problems == []
        ctx.close()  # the person closes the browser ...
    finally:
        srv.stop()  # ... and stops the command (what Ctrl-C does)
    cur, log = stored_ratings(d)
    assert [(g, i, r) for g, i, r, _ in cur] == [(1, 0, 8), (1, 1, 4), (1, 2, 3), (1, 3, 10),
                                                 (2, 0, 5), (2, 1, 9)]
    assert [(g, i, r) for g, i, r, _ in log] == [(1, 0, 7), (1, 1, 4), (1, 2, 3), (1, 3, 10),
                                                 (1, 0, 8), (2, 0, 5), (2, 1, 9)]

    srv = RatingServer(d, resume=True, workers=2).start()
    try:
        ctx, page = _page(browser)
        page.goto(srv.url)
        page.wait_for_selector("#shape-3 .stars button")
        assert page.locator("#title").inner_text() == "Generation 2 of 2"
        assert _ratings_shown(page) == [5, 9, None, None]
        page.locator("#shape-2 .stars button", has_text="2").click()
        page.wait_for_function("() => document.querySelector('#shape-3').classList"
                               ".contains('focused')")
        page.keyboard.press("6")
        page.wait_for_function("() => !document.querySelector('#next').disabled")
        assert page.locator("#next").inner_text().startswith("Finish")
        page.locator("#next").click()
        page.wait_for_selector("#gallery-link", timeout=300_000)
        assert "All 2 generations rated" in page.locator("#done").inner_text()
        page.locator("#gallery-link").click()
        page.wait_for_load_state("load")
        assert "/file/gallery/index.html" in page.url
        rows = page.locator("#shapes tbody tr")
        assert rows.count() == 8
        assert page.locator("#shapes thead th", has_text="rating").count() >= 1
        assert page.locator(".plot svg a").count() >= 1  # rating against faces, plotted
        page.evaluate("() => document.querySelectorAll('img').forEach(i => {"
                      " i.loading = 'eager'; })")  # the gallery loads pictures lazily
        page.wait_for_function("() => Array.from(document.images).filter(i => "
                               "i.getAttribute('src')).every(i => i.complete)")
        assert page.evaluate("() => Array.from(document.images)"
                             ".filter(i => i.getAttribute('src'))"  # a picture holder waits empty
                             ".filter(i => !(i.naturalWidth > 0)).map(i => i.src)") == []
        screenshot(page, "gallery", screenshots)
        assert page.problems == []
        ctx.close()
    finally:
        srv.stop()
    cur, _ = stored_ratings(d)
    assert [r for *_, r, _ in cur] == [8, 4, 3, 10, 5, 9, 2, 6]


def test_rating_page_reads_at_phone_width(in_browser, tmp_path, screenshots):
    in_browser(lambda b: _phone(b, tmp_path, screenshots))


def _phone(browser, tmp_path, screenshots):
    srv = RatingServer(tmp_path / "run", SessionConfig(pop=3, generations=2, seed=5),
                       workers=2).start()
    try:
        ctx, page = _page(browser, 390, 844)
        page.goto(srv.url)
        page.wait_for_selector("#shape-2 .stars button")
        page.locator("#shape-0 .stars button", has_text="6").click()
        page.wait_for_function("() => Array.from(document.images).every(i => i.complete "
                               "&& i.naturalWidth > 0)")
        # nothing wider than the screen; the ten buttons of a card in two rows of five,
        # each at least 44 x 44 px (a finger's size)
        assert page.evaluate("() => document.documentElement.scrollWidth") <= 390
        tops = page.evaluate("""() => Array.from(document.querySelectorAll(
            '#shape-0 .stars button')).map(b => Math.round(b.getBoundingClientRect().top))""")
        assert sorted(tops.count(t) for t in set(tops)) == [5, 5]
        box = page.locator("#shape-0 .stars button").first.bounding_box()
        assert box["width"] >= 44 and box["height"] >= 44
        screenshot(page, "rate-phone", screenshots)
        assert page.problems == []
        ctx.close()
    finally:
        srv.stop()
