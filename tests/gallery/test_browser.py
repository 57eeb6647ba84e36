"""The galleries in headless Chromium, opened from file:// with no server and no network."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.browser


def _open(page, path):
    page.goto(path.as_uri())
    page.wait_for_load_state("load")


def _all_images_loaded(page) -> list[str]:
    """The src of every <img> that did not load (scrolled into view first: lazy loading)."""
    page.evaluate("""() => document.querySelectorAll('img').forEach(i => {
        i.loading = 'eager'; })""")
    page.wait_for_function("() => Array.from(document.images).every(i => i.complete)")
    return page.evaluate("""() => Array.from(document.images)
        .filter(i => !(i.naturalWidth > 0)).map(i => i.getAttribute('src'))""")


def _column(page, header: str) -> list[float]:
    return page.evaluate("""(header) => {
        const ths = Array.from(document.querySelectorAll('#shapes thead th'));
        const col = ths.findIndex(t => t.textContent.trim().startsWith(header));
        return Array.from(document.querySelectorAll('#shapes tbody tr'))
          .map(r => parseFloat(r.cells[col].getAttribute('data-value')));
    }""", header)


def test_run_index_loads_clean(page, run_gallery, shot):
    _open(page, run_gallery / "index.html")
    assert _all_images_loaded(page) == []
    assert page.locator("#shapes tbody tr").count() > 3
    assert page.locator("tr.final").count() >= 1
    assert page.locator(".plot svg a").count() >= 1
    shot(page, "run-index")
    assert page.problems == []


def test_clicking_a_header_sorts(page, run_gallery):
    _open(page, run_gallery / "index.html")
    head = page.locator("#shapes thead th", has_text="view_complexity").first
    head.click()
    values = [v for v in _column(page, "view_complexity") if v == v]
    assert values == sorted(values)
    head.click()
    values = [v for v in _column(page, "view_complexity") if v == v]
    assert values == sorted(values, reverse=True)
    assert page.problems == []


def test_filters_hide_rows(page, run_gallery):
    _open(page, run_gallery / "index.html")
    total = page.locator("#shapes tbody tr").count()
    page.check("#f-final")
    visible = page.locator("#shapes tbody tr:not([hidden])").count()
    assert 1 <= visible < total
    assert page.locator("#shapes tbody tr.final:not([hidden])").count() == visible
    page.uncheck("#f-final")
    first_gen = page.locator("#f-gen option").nth(1).get_attribute("value")
    page.select_option("#f-gen", first_gen)
    assert page.locator("#shapes tbody tr:not([hidden])").count() < total
    page.select_option("#f-gen", "")
    page.fill("#f-min", "1e9")
    assert page.locator("#shapes tbody tr:not([hidden])").count() == 0


def test_thumbnail_opens_page_and_turntable_turns(page, run_gallery, shot):
    _open(page, run_gallery / "index.html")
    page.locator("#shapes tbody tr.final img.thumb").first.click()
    page.wait_for_load_state("load")
    assert "/shapes/" in page.url
    assert _all_images_loaded(page) == []
    tt = page.locator("#turntable")
    assert tt.count() == 1
    before = tt.evaluate("e => e.style.backgroundPosition")
    box = tt.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] / 2 - 60, box["y"] + box["height"] / 2, steps=6)
    page.mouse.up()
    after = tt.evaluate("e => e.style.backgroundPosition")
    assert after != before
    # The background image itself loads.
    assert page.evaluate("""() => new Promise(ok => { const i = new Image();
        i.onload = () => ok(i.naturalWidth); i.onerror = () => ok(0);
        i.src = getComputedStyle(document.getElementById('turntable')).backgroundImage
                .slice(5, -2); })""") > 0
    assert "gielis shape --params" in page.locator("#command").inner_text()
    shot(page, "run-shape")
    assert page.problems == []


def test_scores_index_ranks_and_lists_failures(page, scores_gallery, shot, xss_name):
    page.on("dialog", lambda d: page.problems.append(f"dialog: {d.message}"))
    _open(page, scores_gallery / "index.html")
    assert _all_images_loaded(page) == []
    assert page.locator("table.failed tbody tr").count() == 2
    assert page.get_by_text(xss_name, exact=True).count() >= 1   # shown as text
    ranks = _column(page, "rank")
    assert ranks == sorted(ranks)
    shot(page, "scores-index")
    page.locator("#shapes tbody tr img.thumb").first.click()
    page.wait_for_load_state("load")
    assert _all_images_loaded(page) == []
    shot(page, "scores-shape")
    assert page.problems == []


def test_page_without_turntable_shows_its_lit_view(page, run_gallery, shot):
    _open(page, run_gallery / "index.html")
    page.locator("#shapes tbody tr").last.locator("a.name").click()
    page.wait_for_load_state("load")
    assert page.locator("#turntable").count() == 0
    assert page.locator("img.still").count() == 1
    assert _all_images_loaded(page) == []
    shot(page, "run-shape-still")
    assert page.problems == []
