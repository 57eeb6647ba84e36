// gielis gallery: cards and table (sort, filter), hover previews, parallel coordinates,
// the history chart, copying commands. Plain JavaScript and SVG, works from file://.
(function () {
  "use strict";
  var SVG = "http://www.w3.org/2000/svg";
  var DATA = null;

  function el(name, attrs, parent) {
    var e = document.createElementNS(SVG, name);
    for (var k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function fmt(v) {
    if (v === null || v === undefined || !isFinite(v)) return "—";
    var a = Math.abs(v);
    if (a !== 0 && (a >= 1e5 || a < 1e-3)) return v.toExponential(1).replace("e+", "e");
    return String(Number(v.toPrecision(3)));
  }
  function better(direction) { return direction === "minimize" ? -1 : 1; }

  // --- hover preview --------------------------------------------------------------------
  var preview = null;
  function showPreview(slug, title, ev) {
    if (!preview) return;
    preview.querySelector("img").src = (document.body.getAttribute("data-root") || "") + "img/" + slug + ".png";
    preview.querySelector("span").textContent = title || "";
    preview.hidden = false;
    var x = ev.clientX + 16, y = ev.clientY + 16, w = 180;
    if (x + w > window.innerWidth) x = Math.max(0, ev.clientX - w - 16);
    if (y + w + 30 > window.innerHeight) y = Math.max(0, ev.clientY - w - 46);
    preview.style.left = x + "px"; preview.style.top = y + "px";
  }
  function hidePreview() { if (preview) preview.hidden = true; }
  function titleOf(slug) {
    if (!DATA) return slug;
    for (var i = 0; i < DATA.shapes.length; i++) if (DATA.shapes[i].slug === slug) return DATA.shapes[i].title;
    return slug;
  }
  function setupPlotPreviews() {
    document.querySelectorAll(".plot svg a").forEach(function (a) {
      var href = a.getAttribute("xlink:href") || a.getAttribute("href") || "";
      var m = /shapes\/(.+)\.html$/.exec(href);
      if (!m) return;
      a.addEventListener("mousemove", function (ev) { showPreview(m[1], titleOf(m[1]), ev); });
      a.addEventListener("mouseleave", hidePreview);
    });
  }

  // --- table and cards ------------------------------------------------------------------
  function cellValue(row, col, type) {
    var cell = row.cells[col];
    var raw = cell ? cell.getAttribute("data-value") : "";
    if (type === "num") { var v = parseFloat(raw); return isNaN(v) ? null : v; }
    return (raw || "").toLowerCase();
  }
  function compare(x, y, sign) {
    if (x === null && y === null) return 0;
    if (x === null) return 1;            // missing values last either way
    if (y === null) return -1;
    return (x < y ? -1 : x > y ? 1 : 0) * sign;
  }
  function sortTable(table, th) {
    var col = th.cellIndex, type = th.getAttribute("data-type") || "text";
    var dir = th.getAttribute("data-direction");
    // The first click sorts best first: descending for "higher is better".
    var bestAscending = dir === "minimize" || type === "text";
    var current = th.getAttribute("aria-sort");
    var ascending = current ? current !== "ascending" : bestAscending;
    table.querySelectorAll("th[aria-sort]").forEach(function (h) { h.removeAttribute("aria-sort"); });
    th.setAttribute("aria-sort", ascending ? "ascending" : "descending");
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) { return compare(cellValue(a, col, type), cellValue(b, col, type), ascending ? 1 : -1); });
    rows.forEach(function (r) { body.appendChild(r); });
  }
  function sortCards(cards, index) {
    var items = Array.prototype.slice.call(cards.children);
    var values = {};
    if (DATA) DATA.shapes.forEach(function (s) { values[s.slug] = s.values; });
    if (index === "" || !DATA) {
      items.sort(function (a, b) { return a.getAttribute("data-order") - b.getAttribute("data-order"); });
    } else {
      var i = parseInt(index, 10), sign = -better(DATA.measures[i].direction);
      items.sort(function (a, b) {
        var x = (values[a.getAttribute("data-slug")] || [])[i], y = (values[b.getAttribute("data-slug")] || [])[i];
        return compare(x === undefined ? null : x, y === undefined ? null : y, sign);
      });
    }
    items.forEach(function (c) { cards.appendChild(c); });
  }

  function setupIndex() {
    var table = document.getElementById("shapes"), cards = document.getElementById("cards");
    if (!table || !cards) return;
    table.querySelectorAll("th.sortable").forEach(function (th) {
      th.addEventListener("click", function () { sortTable(table, th); });
    });
    var wrap = document.getElementById("table-wrap");
    var bCards = document.getElementById("view-cards"), bTable = document.getElementById("view-table");
    function view(which) {
      cards.hidden = which !== "cards"; wrap.hidden = which !== "table";
      bCards.setAttribute("aria-selected", String(which === "cards"));
      bTable.setAttribute("aria-selected", String(which === "table"));
    }
    bCards.addEventListener("click", function () { view("cards"); });
    bTable.addEventListener("click", function () { view("table"); });
    var sort = document.getElementById("f-sort");
    if (sort) sort.addEventListener("change", function () { sortCards(cards, sort.value); });

    var text = document.getElementById("f-text"), gen = document.getElementById("f-gen"),
        final = document.getElementById("f-final"), measure = document.getElementById("f-measure"),
        lo = document.getElementById("f-min"), hi = document.getElementById("f-max"),
        count = document.getElementById("f-count");
    var values = {};
    if (DATA) DATA.shapes.forEach(function (s) { values[s.slug] = s.values; });
    function keep(node) {
      var q = text && text.value.trim().toLowerCase();
      if (q && node.getAttribute("data-name").indexOf(q) < 0) return false;
      if (gen && gen.value !== "" && node.getAttribute("data-gen") !== gen.value) return false;
      if (final && final.checked && node.getAttribute("data-final") !== "1") return false;
      var min = lo && lo.value !== "" ? parseFloat(lo.value) : null;
      var max = hi && hi.value !== "" ? parseFloat(hi.value) : null;
      if (measure && (min !== null || max !== null)) {
        var v = (values[node.getAttribute("data-slug")] || [])[parseInt(measure.value, 10) || 0];
        if (v === null || v === undefined || (min !== null && v < min) || (max !== null && v > max)) return false;
      }
      return true;
    }
    function apply() {
      var shown = 0, total = cards.children.length;
      Array.prototype.forEach.call(cards.children, function (c) { var ok = keep(c); c.hidden = !ok; if (ok) shown += 1; });
      Array.prototype.forEach.call(table.tBodies[0].rows, function (r) { r.hidden = !keep(r); });
      if (count) count.textContent = shown === total ? total + " shapes" : shown + " of " + total + " shapes";
    }
    [text, gen, final, measure, lo, hi].forEach(function (e) {
      if (e) { e.addEventListener("input", apply); e.addEventListener("change", apply); }
    });
    table.querySelectorAll("tbody tr").forEach(function (r) {
      r.addEventListener("mousemove", function (ev) { if (!ev.target.closest("td.pic")) showPreview(r.getAttribute("data-slug"), titleOf(r.getAttribute("data-slug")), ev); });
      r.addEventListener("mouseleave", hidePreview);
    });
  }

  // --- charts ---------------------------------------------------------------------------
  function quantile(sorted, q) {
    if (!sorted.length) return 0;
    var p = (sorted.length - 1) * q, i = Math.floor(p), f = p - i;
    return i + 1 < sorted.length ? sorted[i] * (1 - f) + sorted[i + 1] * f : sorted[i];
  }
  // A robust axis: the 2nd-98th percentile; outliers are clamped to the ends.
  function robustRange(vals) {
    var s = vals.filter(function (v) { return v !== null && isFinite(v); }).sort(function (a, b) { return a - b; });
    if (!s.length) return null;
    var lo = s.length > 10 ? quantile(s, 0.02) : s[0], hi = s.length > 10 ? quantile(s, 0.98) : s[s.length - 1];
    if (hi === lo) { hi = lo + (Math.abs(lo) || 1) * 0.5; lo = lo - (Math.abs(lo) || 1) * 0.5; }
    return [lo, hi];
  }

  function parallel() {
    var box = document.getElementById("parallel");
    if (!box || !DATA || DATA.measures.length < 2) return;
    var ms = DATA.measures, n = ms.length;
    var W = Math.max(box.clientWidth, 300), colW = Math.max(110, Math.min(320, (W - 100) / (n - 1)));
    var width = Math.max(W, colW * (n - 1) + 100), H = 300, top = 44, bottom = 30, h = H - top - bottom;
    var svg = el("svg", { viewBox: "0 0 " + width + " " + H, width: width, height: H, class: "pc" }, null);
    var ranges = ms.map(function (m, i) { return robustRange(DATA.shapes.map(function (s) { return s.values[i]; })); });
    var left = (width - colW * (n - 1)) / 2;
    function x(i) { return left + i * colW; }
    function y(i, v) {
      var r = ranges[i]; if (!r || v === null) return null;
      var t = (v - r[0]) / (r[1] - r[0]); t = Math.max(0, Math.min(1, t));
      if (ms[i].direction === "minimize") t = 1 - t;
      return top + (1 - t) * h;
    }
    ms.forEach(function (m, i) {
      el("line", { x1: x(i), x2: x(i), y1: top, y2: top + h, class: "axis" }, svg);
      var label = el("text", { x: x(i), y: 16, "text-anchor": "middle", class: "axis-name" }, svg);
      label.textContent = m.name.length > 20 ? m.name.slice(0, 19) + "…" : m.name;
      var t = el("title", {}, label); t.textContent = m.name + " (" + m.word + ")";
      var r = ranges[i]; if (!r) return;
      var best = ms[i].direction === "minimize" ? r[0] : r[1], worst = ms[i].direction === "minimize" ? r[1] : r[0];
      el("text", { x: x(i), y: 32, "text-anchor": "middle", class: "tick" }, svg).textContent = "best " + fmt(best);
      el("text", { x: x(i), y: top + h + 18, "text-anchor": "middle", class: "tick" }, svg).textContent = fmt(worst);
    });
    var order = DATA.shapes.slice().sort(function (a, b) { return (a.final ? 1 : 0) - (b.final ? 1 : 0); });
    order.forEach(function (s) {
      var pts = [];
      ms.forEach(function (m, i) { var yy = y(i, s.values[i]); if (yy !== null) pts.push(x(i) + "," + yy.toFixed(1)); });
      if (pts.length < 2) return;
      var a = el("a", { href: "shapes/" + s.slug + ".html" }, svg);
      var line = el("polyline", { points: pts.join(" "), class: s.final ? "line final" : "line", "data-slug": s.slug }, a);
      line.addEventListener("mousemove", function (ev) { line.classList.add("hot"); showPreview(s.slug, s.title, ev); });
      line.addEventListener("mouseleave", function () { line.classList.remove("hot"); hidePreview(); });
    });
    box.appendChild(svg);
  }

  function history() {
    var box = document.getElementById("history");
    if (!box || !DATA || DATA.history.length < 2) return;
    var hs = DATA.history, W = Math.max(box.clientWidth, 280), H = 240, L = 48, R = 16, T = 16, B = 34;
    var svg = el("svg", { viewBox: "0 0 " + W + " " + H, class: "hist" }, box);
    var g0 = hs[0].generation, g1 = hs[hs.length - 1].generation;
    function x(g) { return L + (g - g0) / Math.max(1, g1 - g0) * (W - L - R); }
    function y(t) { return T + (1 - t) * (H - T - B); }
    el("line", { x1: L, x2: W - R, y1: y(0), y2: y(0), class: "axis" }, svg);
    el("line", { x1: L, x2: L, y1: y(0), y2: y(1), class: "axis" }, svg);
    var step = Math.max(1, Math.ceil((g1 - g0) / 8));
    for (var g = g0; g <= g1; g += step) el("text", { x: x(g), y: H - 14, "text-anchor": "middle", class: "tick" }, svg).textContent = g;
    el("text", { x: (L + W - R) / 2, y: H - 1, "text-anchor": "middle", class: "tick" }, svg).textContent = "generation";
    var series = [];
    var hv = hs.map(function (h) { return h.hv; });
    if (hv.some(function (v) { return v !== null; })) series.push({ name: "hv", vals: hv, cls: "hv", dir: "maximize" });
    (DATA.objectives || []).forEach(function (o, k) {
      var mi = DATA.measures.map(function (m) { return m.name; }).indexOf(o);
      series.push({ name: "best " + o, vals: hs.map(function (h) { return h.best[o] === undefined ? null : h.best[o]; }),
                    cls: "obj obj" + (k % 4), dir: mi >= 0 ? DATA.measures[mi].direction : "maximize" });
    });
    var legend = document.createElement("p"); legend.className = "legend";
    series.forEach(function (s) {
      var v = s.vals.filter(function (a) { return a !== null; }); if (!v.length) return;
      var lo = Math.min.apply(null, v), hi = Math.max.apply(null, v); if (hi === lo) { hi = lo + 1; }
      var pts = [];
      s.vals.forEach(function (a, i) {
        if (a === null) return;
        var t = (a - lo) / (hi - lo); if (s.dir === "minimize") t = 1 - t;
        pts.push(x(hs[i].generation).toFixed(1) + "," + y(t * 0.9 + 0.05).toFixed(1));
      });
      el("polyline", { points: pts.join(" "), class: "series " + s.cls }, svg);
      var last = s.vals[s.vals.length - 1];
      var item = document.createElement("span"); item.className = "key " + s.cls;
      item.textContent = s.name + ": " + fmt(v[0]) + " → " + fmt(last);
      legend.appendChild(item);
    });
    box.appendChild(legend);
  }

  function setupCopy() {
    document.querySelectorAll("button.copy").forEach(function (btn) {
      btn.addEventListener("click", function () {
        var target = document.getElementById(btn.getAttribute("data-copy"));
        var text = target ? target.textContent : "";
        function done() { btn.textContent = "Copied"; setTimeout(function () { btn.textContent = "Copy"; }, 1500); }
        function fallback() {
          var range = document.createRange();
          range.selectNodeContents(target);
          var sel = window.getSelection();
          sel.removeAllRanges(); sel.addRange(range);
          try { document.execCommand("copy"); done(); } catch (e) { btn.textContent = "Select + copy"; }
        }
        if (navigator.clipboard && window.isSecureContext) navigator.clipboard.writeText(text).then(done, fallback);
        else fallback();
      });
    });
  }

  document.addEventListener("DOMContentLoaded", function () {
    preview = document.getElementById("preview");
    var d = document.getElementById("gallery-data");
    if (d) { try { DATA = JSON.parse(d.textContent); } catch (e) { DATA = null; } }
    setupIndex(); setupPlotPreviews(); parallel(); history(); setupCopy();
  });
})();
