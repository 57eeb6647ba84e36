// gielis gallery: sort and filter the index table, turn the turntable, copy commands.
// Plain JavaScript, no libraries, works from file://.
(function () {
  "use strict";

  function cellValue(row, col, type) {
    var cell = row.cells[col];
    var raw = cell ? cell.getAttribute("data-value") : "";
    if (type === "num") {
      var v = parseFloat(raw);
      return isNaN(v) ? null : v;
    }
    return (raw || "").toLowerCase();
  }

  function sortTable(table, th) {
    var col = th.cellIndex, type = th.getAttribute("data-type") || "text";
    var ascending = th.getAttribute("aria-sort") !== "ascending";
    table.querySelectorAll("th[aria-sort]").forEach(function (h) { h.removeAttribute("aria-sort"); });
    th.setAttribute("aria-sort", ascending ? "ascending" : "descending");
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    rows.sort(function (a, b) {
      var x = cellValue(a, col, type), y = cellValue(b, col, type);
      if (x === null && y === null) return 0;
      if (x === null) return 1;            // missing values last either way
      if (y === null) return -1;
      var c = x < y ? -1 : x > y ? 1 : 0;
      return ascending ? c : -c;
    });
    rows.forEach(function (r) { body.appendChild(r); });
  }

  function setupTable() {
    var table = document.getElementById("shapes");
    if (!table) return;
    table.querySelectorAll("th.sortable").forEach(function (th) {
      th.addEventListener("click", function () { sortTable(table, th); });
    });
    var text = document.getElementById("f-text"), gen = document.getElementById("f-gen"),
        final = document.getElementById("f-final"), measure = document.getElementById("f-measure"),
        lo = document.getElementById("f-min"), hi = document.getElementById("f-max"),
        count = document.getElementById("f-count");
    var measureCols = Array.prototype.map.call(table.querySelectorAll("th.measure-col"),
                                               function (th) { return th.cellIndex; });
    function apply() {
      var q = text && text.value.trim().toLowerCase();
      var g = gen ? gen.value : "";
      var onlyFinal = final && final.checked;
      var col = measure && measureCols.length ? measureCols[parseInt(measure.value, 10) || 0] : -1;
      var min = lo && lo.value !== "" ? parseFloat(lo.value) : null;
      var max = hi && hi.value !== "" ? parseFloat(hi.value) : null;
      var shown = 0;
      Array.prototype.forEach.call(table.tBodies[0].rows, function (row) {
        var ok = true;
        if (q && row.getAttribute("data-name").indexOf(q) < 0) ok = false;
        if (g !== "" && row.getAttribute("data-gen") !== g) ok = false;
        if (onlyFinal && row.getAttribute("data-final") !== "1") ok = false;
        if (ok && col >= 0 && (min !== null || max !== null)) {
          var v = cellValue(row, col, "num");
          if (v === null || (min !== null && v < min) || (max !== null && v > max)) ok = false;
        }
        row.hidden = !ok;
        if (ok) shown += 1;
      });
      if (count) count.textContent = shown + " of " + table.tBodies[0].rows.length + " shapes";
    }
    [text, gen, final, measure, lo, hi].forEach(function (el) {
      if (el) { el.addEventListener("input", apply); el.addEventListener("change", apply); }
    });
  }

  function setupTurntable() {
    var el = document.getElementById("turntable");
    if (!el) return;
    var frames = parseInt(el.getAttribute("data-frames"), 10) || 1;
    var frame = 0, startX = 0, startFrame = 0, dragging = false;
    var pixelsPerFrame = 8;
    function show(f) {
      frame = ((f % frames) + frames) % frames;
      // The sprite is scaled to the element: one frame is exactly the element's width.
      el.style.backgroundPosition = (-frame * el.clientWidth) + "px 0px";
      el.setAttribute("data-frame", String(frame));
    }
    el.addEventListener("pointerdown", function (ev) {
      dragging = true; startX = ev.clientX; startFrame = frame;
      el.classList.add("dragging");
      if (el.setPointerCapture) el.setPointerCapture(ev.pointerId);
      ev.preventDefault();
    });
    el.addEventListener("pointermove", function (ev) {
      if (!dragging) return;
      show(startFrame - Math.round((ev.clientX - startX) / pixelsPerFrame));
    });
    function stop() { dragging = false; el.classList.remove("dragging"); }
    el.addEventListener("pointerup", stop);
    el.addEventListener("pointercancel", stop);
    el.tabIndex = 0;
    el.addEventListener("keydown", function (ev) {
      if (ev.key === "ArrowLeft") show(frame + 1);
      if (ev.key === "ArrowRight") show(frame - 1);
    });
    show(0);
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
        if (navigator.clipboard && window.isSecureContext) {
          navigator.clipboard.writeText(text).then(done, fallback);
        } else {
          fallback();
        }
      });
    });
  }

  document.addEventListener("DOMContentLoaded", function () {
    setupTable(); setupTurntable(); setupCopy();
  });
})();
