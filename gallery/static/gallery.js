// gielis gallery: cards and table (sort, filter, folded near-duplicates, the charts'
// brushing), the phone layout's toggles, hover previews, copying commands. Plain
// JavaScript, works from file://. The charts are in charts.js (d3).
(function () {
  "use strict";
  var DATA = null;

  function better(direction) { return direction === "minimize" ? -1 : 1; }

  // --- hover preview --------------------------------------------------------------------
  var preview = null;
  function showPreview(slug, title, ev) {
    if (!preview) return;
    if (title && typeof title === "object") { ev = title; title = titleOf(slug); }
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
        count = document.getElementById("f-count"), printsOnly = document.getElementById("f-prints");
    var values = {};
    if (DATA) DATA.shapes.forEach(function (s) { values[s.slug] = s.values; });
    var brushed = null, open = {};   // the charts' selection (a Set of slugs); unfolded groups
    function keep(node) {
      if (brushed && !brushed.has(node.getAttribute("data-slug"))) return false;
      if (printsOnly && printsOnly.checked && node.getAttribute("data-prints") !== "1") return false;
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
    // A folded card (a near-duplicate) shows when its group is unfolded, or when a filter
    // or a selection is on (then every shape that matches shows, folded or not).
    function filtering() {
      return !!(brushed || (printsOnly && printsOnly.checked) || (text && text.value.trim()) ||
                (gen && gen.value !== "") || (final && final.checked) ||
                (lo && lo.value !== "") || (hi && hi.value !== ""));
    }
    function apply() {
      var shown = 0, total = cards.children.length, any = filtering();
      Array.prototype.forEach.call(cards.children, function (c) {
        var fold = c.getAttribute("data-fold");
        var ok = keep(c) && (!fold || any || open[fold]);
        c.hidden = !ok; if (ok) shown += 1;
      });
      Array.prototype.forEach.call(table.tBodies[0].rows, function (r) { r.hidden = !keep(r); });
      cards.querySelectorAll("button.fold").forEach(function (b) { b.hidden = any; });
      if (count) count.textContent = shown === total ? total + " shapes" : shown + " of " + total + " shapes";
    }
    [text, gen, final, measure, lo, hi, printsOnly].forEach(function (e) {
      if (e) { e.addEventListener("input", apply); e.addEventListener("change", apply); }
    });
    cards.querySelectorAll("button.fold").forEach(function (b) {
      var label = b.textContent;
      b.addEventListener("click", function () {
        var g = b.getAttribute("data-group");
        open[g] = !open[g];
        b.setAttribute("aria-expanded", String(!!open[g]));
        b.textContent = open[g] ? "− fold the similar ones" : label;
        apply();
      });
    });
    var note = document.getElementById("brush-note"), noteText = document.getElementById("brush-text");
    var chart = document.getElementById("parallel");
    document.addEventListener("gielis:brush", function (ev) {
      // Hiding cards above the chart moves it: keep it still under the pointer.
      var before = chart ? chart.getBoundingClientRect().top : 0;
      var slugs = ev.detail && ev.detail.slugs;
      brushed = slugs ? new Set(slugs) : null;
      if (note) {
        note.hidden = !brushed;
        if (brushed) noteText.textContent = "Showing the " + brushed.size + " shapes inside the chart's selection on " + ev.detail.axes.join(", ") + ".";
      }
      apply();
      if (chart) window.scrollBy(0, chart.getBoundingClientRect().top - before);
    });
    var clear = document.getElementById("brush-clear");
    if (clear) clear.addEventListener("click", function () { document.dispatchEvent(new CustomEvent("gielis:brush-clear")); });
    apply();
    table.querySelectorAll("tbody tr").forEach(function (r) {
      r.addEventListener("mousemove", function (ev) { if (!ev.target.closest("td.pic")) showPreview(r.getAttribute("data-slug"), titleOf(r.getAttribute("data-slug")), ev); });
      r.addEventListener("mouseleave", hidePreview);
    });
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

  // On a phone the run's facts and the filters wait behind a button each (CSS hides them
  // below 860 px unless the section is open), so the shapes come first.
  function setupToggles() {
    [["about-toggle", "intro"], ["filters-toggle", "shapes-section"]].forEach(function (p) {
      var b = document.getElementById(p[0]), sec = document.getElementById(p[1]);
      if (!b || !sec) return;
      b.addEventListener("click", function () {
        var isOpen = sec.classList.toggle("open");
        b.setAttribute("aria-expanded", String(isOpen));
      });
    });
  }

  window.gielis = { showPreview: showPreview, hidePreview: hidePreview };
  document.addEventListener("DOMContentLoaded", function () {
    preview = document.getElementById("preview");
    var d = document.getElementById("gallery-data");
    if (d) { try { DATA = JSON.parse(d.textContent); } catch (e) { DATA = null; } }
    setupToggles(); setupIndex(); setupPlotPreviews(); setupCopy();
  });
})();
