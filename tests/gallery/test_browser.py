"""The galleries in headless Chromium, opened from file:// with no server and no network,
at a desktop width and at a phone's 390 px."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.browser

WIDTHS = {"desktop": (1280, 900), "phone": (390, 844)}


@pytest.fixture(params=sorted(WIDTHS))
def wpage(request, browser):
    """A page at each width, recording console errors and every request that leaves the
    gallery folder (anything not file://)."""
    w, h = WIDTHS[request.param]
    ctx = browser.new_context(viewport={"width": w, "height": h})
    p = ctx.new_page()
    p.width_name = request.param
    p.problems, p.outside = [], []
    p.on("console", lambda m: p.problems.append(f"console {m.type}: {m.text}")
         if m.type == "error" else None)
    p.on("pageerror", lambda e: p.problems.append(f"page error: {e}"))
    p.on("request", lambda r: p.outside.append(r.url)
         if not r.url.startswith(("file://", "data:", "blob:")) else None)
    p.on("requestfailed", lambda r: p.problems.append(f"failed request: {r.url} ({r.failure})")
         if "ERR_ABORTED" not in (r.failure or "") else None)
    yield p
    ctx.close()


def _open(page, path):
    page.goto(path.as_uri())
    page.wait_for_load_state("load")


def _all_images_loaded(page) -> list[str]:
    """The src of every <img> that did not load (lazy loading turned off first)."""
    page.evaluate("() => document.querySelectorAll('img').forEach(i => { i.loading = 'eager'; })")
    page.wait_for_function("() => Array.from(document.images).every(i => i.complete)")
    return page.evaluate("""() => Array.from(document.images)
        .filter(i => !(i.naturalWidth > 0) && i.closest('[hidden]') === null)
        .map(i => i.getAttribute('src'))""")


def _overflow(page) -> int:
    return page.evaluate("() => document.documentElement.scrollWidth - window.innerWidth")


def _column(page, header: str) -> list[float]:
    return page.evaluate("""(header) => {
        const ths = Array.from(document.querySelectorAll('#shapes thead th'));
        const col = ths.findIndex(t => t.textContent.trim().startsWith(header));
        return Array.from(document.querySelectorAll('#shapes tbody tr'))
          .map(r => parseFloat(r.cells[col].getAttribute('data-value')));
    }""", header)


def test_index_cards_first_then_table_no_overflow(wpage, run_gallery, shot):
    page = wpage
    _open(page, run_gallery / "index.html")
    assert _all_images_loaded(page) == []
    cards = page.locator("#cards .card")
    assert cards.count() > 3 and page.locator("#cards").is_visible()
    assert not page.locator("#table-wrap").is_visible()
    # The final set comes first.
    finals = page.evaluate("() => Array.from(document.querySelectorAll('#cards .card'))"
                           ".map(c => c.dataset.final)")
    assert finals[0] == "1" and "1" not in finals[finals.index("0"):]
    width = page.evaluate("() => document.querySelector('#cards .card img').clientWidth")
    assert width >= 150  # large pictures, not 96 px thumbnails
    assert _overflow(page) <= 0
    shot(page, f"run-index-{page.width_name}")
    page.click("#view-table")
    assert page.locator("#table-wrap").is_visible() and not page.locator("#cards").is_visible()
    assert _overflow(page) <= 0
    assert page.problems == [] and page.outside == []


def test_first_click_sorts_best_first(page, run_gallery):
    _open(page, run_gallery / "index.html")
    page.click("#view-table")
    head = page.locator("#shapes thead th", has_text="view_complexity").first
    head.click()  # higher is better: the first click puts the highest first
    values = [v for v in _column(page, "view_complexity") if v == v]
    assert values == sorted(values, reverse=True)
    head.click()
    values = [v for v in _column(page, "view_complexity") if v == v]
    assert values == sorted(values)
    # The card grid sorts too, best first.
    page.click("#view-cards")
    page.select_option("#f-sort", label="view_complexity (higher is better)")
    slugs = page.evaluate("() => Array.from(document.querySelectorAll('#cards .card'))"
                          ".map(c => c.dataset.slug)")
    data = page.evaluate("() => JSON.parse(document.getElementById('gallery-data').textContent)")
    col = [m["name"] for m in data["measures"]].index("view_complexity")
    by = {s["slug"]: s["values"][col] for s in data["shapes"]}
    got = [by[s] for s in slugs if by[s] is not None]
    assert got == sorted(got, reverse=True)
    assert page.problems == []


def test_filters_hide_cards_and_rows(page, run_gallery):
    _open(page, run_gallery / "index.html")
    total = page.locator("#cards .card").count()
    page.check("#f-final")
    visible = page.locator("#cards .card:not([hidden])").count()
    assert 1 <= visible < total
    assert page.locator("#shapes tbody tr:not([hidden])").count() == visible
    assert page.problems == []


def test_hover_previews_and_charts(page, run_gallery, shot):
    _open(page, run_gallery / "index.html")
    lines = page.locator("#parallel polyline.line")
    data = page.evaluate("() => JSON.parse(document.getElementById('gallery-data').textContent)")
    assert lines.count() == len(data["shapes"])
    assert page.locator("#parallel .axis-name").count() == len(data["measures"])
    line = lines.last
    line.dispatch_event("mousemove", {"clientX": 200, "clientY": 200})
    assert page.locator("#preview").is_visible()
    slug = line.get_attribute("data-slug")
    assert page.locator("#preview img").get_attribute("src") == f"img/{slug}.png"
    page.mouse.move(0, 0)
    # The history chart: hv and one line per objective.
    assert page.locator("#history polyline.series").count() == 1 + len(data["objectives"])
    assert page.locator("#history .legend .key").first.text_content().startswith("hv")
    # Scatter points preview their shape too.
    point = page.locator(".plot svg a").first
    point.scroll_into_view_if_needed()
    box = point.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    assert page.locator("#preview").is_visible()
    shot(page, "run-index-charts")
    assert page.problems == []


def test_shape_page_3d_view_orbits_offline(wpage, run_gallery, shot):
    page = wpage
    _open(page, run_gallery / "index.html")
    page.locator("#cards .card a").first.click()
    page.wait_for_load_state("load")
    box = page.locator("#view3d")
    page.wait_for_function("() => document.getElementById('view3d').dataset.state")
    assert box.get_attribute("data-state") == "3d", "WebGL view did not start"
    before = float(box.get_attribute("data-azimuth"))
    canvas = page.locator("#view3d canvas")
    b = canvas.bounding_box()
    cx, cy = b["x"] + b["width"] / 2, b["y"] + b["height"] / 2
    page.mouse.move(cx, cy)
    page.mouse.down()
    page.mouse.move(cx + 80, cy + 10, steps=8)
    page.mouse.up()
    after = float(box.get_attribute("data-azimuth"))
    assert abs(after - before) > 0.2  # turned by the drag
    # The canvas shows a shape, not only the background.
    distinct = page.evaluate("""() => { const c = document.querySelector('#view3d canvas');
        const g = document.createElement('canvas'); g.width = 64; g.height = 64;
        const x = g.getContext('2d'); x.drawImage(c, 0, 0, 64, 64);
        const d = x.getImageData(0, 0, 64, 64).data; const s = new Set();
        for (let i = 0; i < d.length; i += 4)
          s.add(d[i] >> 4 << 8 | d[i+1] >> 4 << 4 | d[i+2] >> 4);
        return s.size; }""")
    assert distinct > 8
    assert _all_images_loaded(page) == []
    assert _overflow(page) <= 0
    shot(page, f"run-shape-{page.width_name}")
    problems = [p for p in page.problems if "GPU stall" not in p and "WebGL" not in p]
    assert problems == [] and page.outside == []


def test_page_without_webgl_keeps_its_still(browser, run_gallery):
    ctx = browser.new_context(viewport={"width": 800, "height": 800})
    page = ctx.new_page()
    page.add_init_script("HTMLCanvasElement.prototype.getContext = () => null;")
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    slug = sorted((run_gallery / "meshes").glob("*.js"))[0].stem
    _open(page, run_gallery / "shapes" / f"{slug}.html")
    assert page.locator("#view3d").get_attribute("data-state") == "still"
    assert page.locator("img.still").is_visible()
    assert "WebGL" in page.locator("#view-hint").text_content()
    assert errors == []
    ctx.close()


def test_scores_index_ranks_and_lists_failures(page, scores_gallery, shot, xss_name):
    page.on("dialog", lambda d: page.problems.append(f"dialog: {d.message}"))
    _open(page, scores_gallery / "index.html")
    assert _all_images_loaded(page) == []
    assert page.locator("table.failed tbody tr").count() == 2
    assert page.get_by_text(xss_name, exact=True).count() >= 1   # shown as text
    ranks = _column(page, "rank")
    assert ranks == sorted(ranks)
    shot(page, "scores-index")
    page.locator("#cards .card a").first.click()
    page.wait_for_load_state("load")
    assert _all_images_loaded(page) == []
    shot(page, "scores-shape")
    assert page.problems == []
