"""The galleries in headless Chromium, opened from file:// with no server and no network,
at a desktop's 1280 x 800 and at a phone's 390 x 844 (three device pixels per CSS pixel,
as phones have). Screenshots go to pytest's temporary folder (see ``shot``)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

pytestmark = [pytest.mark.browser, pytest.mark.slow]  # a browser each: in make test-slow

#: name -> (width, height, device pixels per CSS pixel)
WIDTHS = {"desktop": (1280, 800, 1), "phone": (390, 844, 3)}
INTERACTIVE_PAGE = Path(__file__).resolve().parents[2] / "interactive" / "static" / "rate.html"


def _context(browser, name: str):
    w, h, dpr = WIDTHS[name]
    return browser.new_context(viewport={"width": w, "height": h}, device_scale_factor=dpr,
                               has_touch=name == "phone", is_mobile=name == "phone")


@pytest.fixture(params=sorted(WIDTHS))
def wpage(request, browser):
    """A page at each width, recording console errors and every request that leaves the
    gallery folder (anything not file://)."""
    ctx = _context(browser, request.param)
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


#: What must read whole: names, positions, badges, score labels and values, facts, buttons.
_WHOLE = (".card-title, .card-pos, .pbadge, .card-size, .card-slicer, .card-scores dt, "
          ".card-scores dd, .fold, .facts dt, .facts dd, .about-line, .toggle, .views button, "
          "h1, .position, .print-facts span, .dims, .dim-label, .axis-name, .axis-sub")


def _cut(page) -> list[str]:
    """Every visible element of ``_WHOLE`` whose text does not fit: wider or taller than its
    box (overflow), cut with an ellipsis, or running out of its card or of the window."""
    return page.evaluate("""(sel) => {
      const out = [];
      for (const el of document.querySelectorAll(sel)) {
        const r = el.getBoundingClientRect();
        if (!r.width || el.closest('[hidden]')) continue;
        const cs = getComputedStyle(el), name = el.className.baseVal !== undefined ?
          el.className.baseVal : el.className;
        const what = `${name}: ${el.textContent.trim().slice(0, 40)}`;
        if (el instanceof SVGElement) {  // chart text: inside its drawing, not cut by it
          const b = el.ownerSVGElement.getBoundingClientRect();
          if (r.left < b.left - 1 || r.right > b.right + 1 || r.top < b.top - 1 ||
              r.bottom > b.bottom + 1) out.push(`cut by its chart: ${el.textContent.trim()}`);
          continue;
        }
        if (cs.display !== 'inline' && el.clientWidth &&
            (el.scrollWidth > el.clientWidth + 1 || el.scrollHeight > el.clientHeight + 1))
          out.push(`overflows its box: ${what}`);
        if (cs.textOverflow === 'ellipsis' && cs.overflow !== 'visible')
          out.push(`cut with an ellipsis: ${what}`);
        const box = el.closest('.card, .view3d, .chart');
        if (box && !box.classList.contains('chart')) {
          const b = box.getBoundingClientRect();
          if (r.left < b.left - 1 || r.right > b.right + 1)
            out.push(`runs out of its card: ${what}`);
        }
        if (!box && (r.left < -1 || r.right > window.innerWidth + 1))
          out.push(`off the window: ${what}`);
      }
      return out;
    }""", _WHOLE)


def _small_targets(page, selector: str) -> list[str]:
    """Visible controls matching ``selector`` smaller than 44 x 44 CSS px."""
    return page.evaluate("""(sel) => Array.from(document.querySelectorAll(sel))
        .filter(b => b.getBoundingClientRect().width && !b.closest('[hidden]'))
        .filter(b => { const r = b.getBoundingClientRect(); return r.width < 44 || r.height < 44; })
        .map(b => `${b.tagName.toLowerCase()} "${b.textContent.trim()}" ` +
                  `${Math.round(b.getBoundingClientRect().width)}x${Math.round(b.getBoundingClientRect().height)}`)
    """, selector)


def _data(page) -> dict:
    return page.evaluate("() => JSON.parse(document.getElementById('gallery-data').textContent)")


def _visible_cards(page) -> list[str]:
    return page.evaluate("() => Array.from(document.querySelectorAll('#cards .card'))"
                         ".filter(c => !c.hidden).map(c => c.dataset.slug)")


def test_index_shapes_first_whole_and_phone_ready(wpage, run_gallery, shot):
    page = wpage
    _open(page, run_gallery / "index.html")
    assert _all_images_loaded(page) == []
    cards = page.locator("#cards .card")
    assert cards.count() > 3 and not page.locator("#table-wrap").is_visible()
    # Printable shapes first; within each group the final set first.
    rows = page.evaluate("() => Array.from(document.querySelectorAll('#cards .card'))"
                         ".map(c => [c.dataset.prints, c.dataset.final])")
    prints = [r[0] for r in rows]
    assert "1" not in prints[prints.index("0"):] if "0" in prints else True
    for group in ("1", "0"):
        finals = [f for p, f in rows if p == group]
        assert "1" not in finals[finals.index("0"):] if "0" in finals else True
    # Every card: a readable name, its run position, a print badge saying the verdict.
    first = cards.first
    name = first.locator(".card-title").inner_text()
    assert re.fullmatch(r"[A-Z][a-z]+ [A-Z][a-z]+( [IV]+)?", name)
    assert "generation" in first.locator(".card-pos").inner_text()
    badges = page.locator("#cards .card .pbadge")
    assert badges.count() == cards.count()
    ok = re.compile(r"✓ prints · [\d.]+ × [\d.]+ × [\d.]+ mm")
    for text in badges.all_inner_texts():
        assert ok.fullmatch(text) or text.startswith("✗ "), text
    assert _cut(page) == [], "cut labels, values or badges"
    assert _overflow(page) <= 0
    box = page.evaluate("() => { const r = document.querySelector('#cards .card img')"
                        ".getBoundingClientRect(); return [r.top, r.bottom, r.width]; }")
    assert box[2] >= 150  # large pictures, not thumbnails
    shot(page, f"index-{page.width_name}", full_page=False)  # the first screen
    if page.width_name == "phone":
        # The first card's whole picture is on the first screen; facts and filters wait
        # behind a button each, and every control there is a finger's size.
        assert box[1] <= WIDTHS["phone"][1]
        assert not page.locator(".facts").is_visible()
        assert not page.locator("#filters").is_visible()
        assert _small_targets(page, ".toggle, .views button, .fold") == []
        page.click("#about-toggle")
        assert page.locator(".facts").is_visible()
        page.click("#filters-toggle")
        assert page.locator("#f-text").is_visible()
        assert _small_targets(page, "#filters select, #filters input[type=search], "
                                    "#filters label.check") == []
        assert _cut(page) == [] and _overflow(page) <= 0
    else:
        assert box[0] < WIDTHS["desktop"][1]
        assert page.locator(".facts").is_visible() and page.locator("#f-text").is_visible()
    shot(page, f"index-{page.width_name}-full")
    page.click("#view-table")
    assert page.locator("#table-wrap").is_visible() and not page.locator("#cards").is_visible()
    assert _overflow(page) <= 0
    assert page.problems == [] and page.outside == []


def test_near_duplicates_fold_behind_one_card(page, run_gallery):
    _open(page, run_gallery / "index.html")
    data = _data(page)
    folded = [s["slug"] for s in data["shapes"] if s["fold_into"]]
    visible = set(_visible_cards(page))
    assert not visible & set(folded)
    assert len(visible) == len(data["shapes"]) - len(folded)
    buttons = page.locator("#cards button.fold")
    assert buttons.count() == len({s["fold_into"] for s in data["shapes"] if s["fold_into"]})
    if buttons.count():
        group = buttons.first.get_attribute("data-group")
        buttons.first.click()
        members = {s["slug"] for s in data["shapes"] if s["fold_into"] == group}
        assert members <= set(_visible_cards(page))
    # The printable-only filter keeps exactly the shapes whose badge says they print.
    if page.locator("#f-prints").count():
        page.check("#f-prints")
        want = {s["slug"] for s in data["shapes"] if s["prints"]}
        assert set(_visible_cards(page)) == want
    assert page.problems == []


def _ticks(page, axis: str) -> list[tuple[float, str]]:
    """(y in the axis's own coordinates, label) of each tick of a parallel axis."""
    return page.evaluate("""(name) => Array.from(document.querySelectorAll(
        `#parallel g.axis[data-name="${name}"] > g.tick`)).map(t => [
          parseFloat(/translate\\([^,]+,([^)]+)\\)/.exec(t.getAttribute('transform'))[1]),
          t.querySelector('text').textContent])""", axis)


def _number(label: str) -> float:
    scale = {"k": 1e3, "M": 1e6, "B": 1e9, "T": 1e12}
    label = label.replace("−", "-")
    if label and label[-1] in scale:
        return float(label[:-1]) * scale[label[-1]]
    return float(label)


def test_charts_have_axes_and_brushing_filters_the_cards(wpage, run_gallery, shot):
    page = wpage
    _open(page, run_gallery / "index.html")
    data = _data(page)
    names = [m["name"] for m in data["measures"]]
    lines = page.locator("#parallel path.line")
    assert lines.count() == len(data["shapes"])
    # Every axis is labelled and has at least three tick labels, all plain numbers.
    for name in names:
        ticks = _ticks(page, name)
        assert len(ticks) >= 3, name
        assert all(re.fullmatch(r"−?-?[\d.]+[kMBT]?", t) for _, t in ticks), ticks
    assert page.locator("#parallel .axis-name").count() == len(names)
    # The hypervolume and each objective's best: labelled axes with tick labels.
    panels = page.locator("#history svg.hist")
    assert panels.count() == 1 + len(data["objectives"])
    for i in range(panels.count()):
        svg = panels.nth(i)
        assert svg.locator(".x.axis .tick text").count() >= 2
        assert svg.locator(".y.axis .tick text").count() >= 3
        assert "generation" in svg.locator(".axis-label").all_text_contents()
    assert page.locator("#history figcaption").first.inner_text().startswith("Hypervolume")
    # The scatter plots: tick labels people read (no 2e+03), the legend below the axes.
    labels = page.locator(".plot svg text").all_text_contents()
    assert not [t for t in labels if re.search(r"\de[+]", t)]
    assert any("final set" in t for t in labels)

    # Brush the first axis over its upper half: the cards are those inside, recomputed
    # from the data and the axis's own tick marks.
    axis = names[0]
    overlay = page.locator(f'#parallel g.axis[data-name="{axis}"] .brush .overlay')
    overlay.scroll_into_view_if_needed()
    b = overlay.bounding_box()
    x = b["x"] + b["width"] / 2
    page.mouse.move(x, b["y"] + b["height"] * 0.02)
    page.mouse.down()
    page.mouse.move(x, b["y"] + b["height"] * 0.55, steps=6)
    page.mouse.up()
    sel = page.evaluate(f"""() => {{ const r = document.querySelector(
        '#parallel g.axis[data-name="{axis}"] .brush .selection');
        return [parseFloat(r.getAttribute('y')), parseFloat(r.getAttribute('height'))]; }}""")
    ticks = _ticks(page, axis)
    (y0, v0), (y1, v1) = (ticks[0][0], _number(ticks[0][1])), (ticks[-1][0], _number(ticks[-1][1]))

    def value_at(y):
        return v0 + (y - y0) * (v1 - v0) / (y1 - y0)
    lo, hi = sorted((value_at(sel[0]), value_at(sel[0] + sel[1])))
    col = names.index(axis)
    px = abs((v1 - v0) / (y1 - y0))  # one pixel, in values
    inside = {s["slug"] for s in data["shapes"] if s["values"][col] is not None
              and lo + px <= s["values"][col] <= hi - px}
    edge = {s["slug"] for s in data["shapes"] if s["values"][col] is not None
            and (lo - px <= s["values"][col] <= lo + px or hi - px <= s["values"][col] <= hi + px)}
    shown = set(_visible_cards(page))
    assert inside and inside <= shown and shown <= inside | edge
    assert len(shown) < len(data["shapes"])
    assert page.locator("#brush-note").is_visible()
    page.click("#brush-clear")
    assert len(_visible_cards(page)) == sum(1 for s in data["shapes"] if not s["fold_into"])

    # Drag the first axis by its name past the second: the order changes.
    title = page.locator(f'#parallel g.axis[data-name="{axis}"] .axis-title')
    title.scroll_into_view_if_needed()
    t = title.bounding_box()
    page.mouse.move(t["x"] + t["width"] / 2, t["y"] + t["height"] / 2)
    page.mouse.down()
    page.mouse.move(t["x"] + t["width"] / 2 + 400, t["y"] + t["height"] / 2, steps=8)
    page.mouse.up()
    order = page.locator("#parallel").get_attribute("data-order").split(",")
    assert order != names and sorted(order) == sorted(names), (order, names)
    shot(page, f"charts-{page.width_name}", element=page.locator("#parallel").locator(".."))
    shot(page, f"history-{page.width_name}", element=page.locator("#history").locator(".."))
    shot(page, f"pairs-{page.width_name}", element=page.locator(".plots").locator(".."))
    assert page.problems == []


def test_hover_previews(page, run_gallery):
    _open(page, run_gallery / "index.html")
    line = page.locator("#parallel path.line").last
    line.dispatch_event("mousemove", {"clientX": 200, "clientY": 200})
    assert page.locator("#preview").is_visible()
    slug = line.get_attribute("data-slug")
    assert page.locator("#preview img").get_attribute("src") == f"img/{slug}.png"
    page.mouse.move(0, 0)
    point = page.locator(".plot svg a").first
    point.scroll_into_view_if_needed()
    box = point.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    assert page.locator("#preview").is_visible()
    assert page.problems == []


def test_shape_page_3d_view_on_a_plate_with_dimensions(wpage, run_gallery, shot):
    page = wpage
    _open(page, run_gallery / "index.html")
    page.locator("#cards .card a").first.click()
    page.wait_for_load_state("load")
    box = page.locator("#view3d")
    page.wait_for_function("() => document.getElementById('view3d').dataset.state")
    assert box.get_attribute("data-state") == "3d", "WebGL view did not start"
    # The build plate, and the three dimensions in mm: the page's stated size.
    assert float(box.get_attribute("data-plate")) >= 100
    stated = [float(x) for x in re.findall(r"[\d.]+", page.locator("#dims").inner_text())[:3]]
    labels = page.locator("#view3d .dim-label")
    assert labels.count() == 3
    shown = [float(t.split()[0]) for t in labels.all_inner_texts()]
    assert shown == pytest.approx(stated, abs=0.51)
    assert all(labels.nth(i).is_visible() for i in range(3))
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
    # The canvas shows a shape and a plate, not only the background.
    distinct = page.evaluate("""() => { const c = document.querySelector('#view3d canvas');
        const g = document.createElement('canvas'); g.width = 64; g.height = 64;
        const x = g.getContext('2d'); x.drawImage(c, 0, 0, 64, 64);
        const d = x.getImageData(0, 0, 64, 64).data; const s = new Set();
        for (let i = 0; i < d.length; i += 4)
          s.add(d[i] >> 4 << 8 | d[i+1] >> 4 << 4 | d[i+2] >> 4);
        return s.size; }""")
    assert distinct > 8
    page.dblclick("#view3d canvas")
    shot(page, f"view3d-{page.width_name}", element=box)
    assert _all_images_loaded(page) == []
    # The strip's tiles: never shown wider than the pixels of the file the browser chose
    # (the file's own pixels: naturalWidth of an srcset image is divided by its density).
    tiles = page.evaluate("""() => Promise.all(Array.from(document.querySelectorAll('.strip img'))
        .map(i => new Promise(ok => { const f = new Image();
          f.onload = () => ok([f.naturalWidth,
                               i.getBoundingClientRect().width * devicePixelRatio, i.currentSrc]);
          f.src = i.currentSrc; })))""")
    assert len(tiles) == 4
    for natural, needed, src in tiles:
        assert natural >= needed - 1, f"{src}: {natural} px shown over {needed:.0f} device px"
    if page.width_name == "phone":
        assert all(src.endswith("-2x.webp") for _, _, src in tiles)
    assert _cut(page) == [] and _overflow(page) <= 0
    shot(page, f"shape-{page.width_name}")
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
    assert page.locator("#dims").is_visible()  # the size is still stated
    assert errors == []
    ctx.close()


def test_scores_index_ranks_and_lists_failures(page, scores_gallery, shot, xss_name):
    page.on("dialog", lambda d: page.problems.append(f"dialog: {d.message}"))
    _open(page, scores_gallery / "index.html")
    assert _all_images_loaded(page) == []
    assert page.locator("table.failed tbody tr").count() == 2
    assert page.get_by_text(xss_name, exact=True).count() >= 1   # shown as text
    positions = page.locator("#cards .card-pos").all_inner_texts()
    assert positions == [f"rank {i}" for i in range(1, len(positions) + 1)]
    assert _cut(page) == []
    shot(page, "scores-index")
    page.locator("#cards .card a").first.click()
    page.wait_for_load_state("load")
    assert _all_images_loaded(page) == []
    assert page.problems == []


def _rating_state(n: int) -> dict:
    shapes = [{"idx": i, "valid": True, "reason": None, "thumb": f"file/{i}.png",
               "turntable": f"turntable/{i}", "rating": None, "source": None,
               "predicted": None, "faces": None} for i in range(n)]
    return {"generation": 1, "generations": 3, "finished": False, "shapes": shapes,
            "to_rate": n, "objectives": ["rating", "faces"], "genome": "donut",
            "assist": False, "taste": {"n": 6, "spearman": -0.75, "history": []},
            "asked": 6, "gallery": None}


@pytest.mark.parametrize("name", sorted(WIDTHS))
def test_rating_page_touch_targets_and_taste_box(browser, run_gallery, name, shot):
    """The interactive rating page, served from a stand-in origin (no server needed): every
    button a finger's size, and the taste box says six ratings are too few to tell."""
    picture = next((run_gallery / "img").glob("*.png")).read_bytes()
    ctx = _context(browser, name)
    page = ctx.new_page()

    def answer(route):
        path = route.request.url.split("rate.test/", 1)[1]
        if path in ("", "index.html"):
            return route.fulfill(body=INTERACTIVE_PAGE.read_text(), content_type="text/html")
        if path == "api/state":
            return route.fulfill(body=json.dumps(_rating_state(4)),
                                 content_type="application/json")
        return route.fulfill(body=picture, content_type="image/png")
    page.route("http://rate.test/**", answer)
    page.goto("http://rate.test/")
    page.wait_for_selector(".stars button")
    assert _small_targets(page, "button") == []
    taste = page.locator("#taste").inner_text()
    assert "too few ratings to tell" in taste and "15" in taste and "-0.75" not in taste
    assert _overflow(page) <= 0
    shot(page, f"rate-{name}", full_page=False)
    ctx.close()
