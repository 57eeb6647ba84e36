// gielis gallery: the index's charts, drawn with d3 (vendored in static/vendor, ISC
// licence): parallel coordinates with ticks, brushing that filters the cards (the
// "gielis:brush" event gallery.js listens to) and axes reordered by dragging their names;
// the hypervolume and each objective's best per generation on labelled axes.
(function () {
  "use strict";
  if (!window.d3) return;
  var DATA = null;

  function finite(v) { return v !== null && v !== undefined && isFinite(v); }
  // Tick labels people read: 0.25, 1500, 12k, 3.4M (never 2e+03).
  function tickFormat(scale) {
    var d = scale.domain(), big = Math.max(Math.abs(d[0]), Math.abs(d[1]));
    if (big >= 1e4) return function (v) { return d3.format(".3~s")(v).replace("G", "B"); };
    return scale.tickFormat(5);
  }
  function shortValue(v) {
    if (!finite(v)) return "—";
    var a = Math.abs(v);
    if (a >= 1e4) return d3.format(".3~s")(v).replace("G", "B");
    if (a !== 0 && a < 1e-3) return d3.format(".1~e")(v);
    return String(Number(v.toPrecision(3)));
  }
  // An axis that one outlier cannot squash: the data's range, or the 3-IQR fences when
  // points lie beyond them (those sit on the axis end, past a dashed stretch).
  function robustDomain(vals) {
    var s = vals.filter(finite).sort(d3.ascending);
    if (!s.length) return null;
    var lo = s[0], hi = s[s.length - 1];
    if (s.length >= 8) {
      var q1 = d3.quantileSorted(s, 0.25), q3 = d3.quantileSorted(s, 0.75), iqr = q3 - q1;
      if (iqr > 0) {
        var inside = s.filter(function (v) { return v >= q1 - 3 * iqr && v <= q3 + 3 * iqr; });
        lo = inside[0]; hi = inside[inside.length - 1];
      }
    }
    // Values equal but for rounding (1 - 1e-13) read as one value, not as 13-digit ticks.
    if (hi - lo <= 1e-9 * Math.max(1, Math.abs(lo), Math.abs(hi))) {
      var pad = Math.abs(lo) * 0.05 || 0.5, mid = (lo + hi) / 2; lo = mid - pad; hi = mid + pad;
    }
    return [lo, hi];
  }
  function preview(slug, ev) { if (window.gielis) window.gielis.showPreview(slug, ev); }
  function unpreview() { if (window.gielis) window.gielis.hidePreview(); }

  // --- parallel coordinates ------------------------------------------------------------
  function parallel() {
    var box = document.getElementById("parallel");
    if (!box || !DATA || DATA.measures.length < 2) return;
    box.replaceChildren();
    var ms = DATA.measures, n = ms.length;
    var W = Math.max(box.clientWidth, 300), colW = Math.max(140, Math.min(300, (W - 90) / (n - 1)));
    var width = Math.max(W, colW * (n - 1) + 90), H = 330, top = 58, bottom = 26, h = H - top - bottom;
    var left = (width - colW * (n - 1)) / 2;
    var dims = ms.map(function (m, i) {
      var vals = DATA.shapes.map(function (s) { return s.values[i]; });
      var dom = robustDomain(vals);
      var y = d3.scaleLinear().domain(dom || [0, 1]).range(m.direction === "minimize" ? [0, h] : [h, 0]);
      if (dom) y.nice(5);
      var lo = d3.min(y.domain()), hi = d3.max(y.domain());
      return { i: i, m: m, y: y, has: !!dom, lo: lo, hi: hi,
               below: vals.filter(function (v) { return finite(v) && v < lo; }).length,
               above: vals.filter(function (v) { return finite(v) && v > hi; }).length };
    });
    var order = dims.slice(), pos = {};
    function place() { order.forEach(function (d, k) { pos[d.i] = left + k * colW; }); }
    place();
    var STRETCH = 14;
    function yOf(d, v) {
      if (!finite(v) || !d.has) return null;
      if (v < d.lo) return d.y(d.lo) + (d.y(d.lo) > d.y(d.hi) ? STRETCH : -STRETCH);
      if (v > d.hi) return d.y(d.hi) + (d.y(d.hi) > d.y(d.lo) ? STRETCH : -STRETCH);
      return d.y(v);
    }
    var svg = d3.select(box).append("svg").attr("class", "pc").attr("width", width).attr("height", H)
      .attr("viewBox", "0 0 " + width + " " + H);
    var plot = svg.append("g").attr("transform", "translate(0," + top + ")");
    var shapes = DATA.shapes.slice().sort(function (a, b) { return (a.final ? 1 : 0) - (b.final ? 1 : 0); });
    function path(s) {
      var pts = [];
      order.forEach(function (d) { var yy = yOf(d, s.values[d.i]); if (yy !== null) pts.push([pos[d.i], yy]); });
      return pts.length >= 2 ? d3.line()(pts) : null;
    }
    var lines = plot.append("g").attr("class", "lines").selectAll("path").data(shapes).join("path")
      .attr("class", function (s) { return s.final ? "line final" : "line"; })
      .attr("data-slug", function (s) { return s.slug; })
      .attr("d", path)
      .on("mousemove", function (ev, s) { d3.select(this).classed("hot", true).raise(); preview(s.slug, ev); })
      .on("mouseleave", function () { d3.select(this).classed("hot", false); unpreview(); })
      .on("click", function (ev, s) { window.location.href = "shapes/" + s.slug + ".html"; });

    var selections = {};
    function inside(s) {
      return Object.keys(selections).every(function (k) {
        var d = dims[k], yy = yOf(d, s.values[d.i]), r = selections[k];
        return yy !== null && yy >= r[0] && yy <= r[1];
      });
    }
    function brushed() {
      var active = Object.keys(selections).length > 0;
      var keep = active ? DATA.shapes.filter(inside).map(function (s) { return s.slug; }) : null;
      var set = keep ? new Set(keep) : null;
      lines.classed("dim", function (s) { return set !== null && !set.has(s.slug); });
      var names = Object.keys(selections).map(function (k) { return dims[k].m.name; });
      document.dispatchEvent(new CustomEvent("gielis:brush", { detail: { slugs: keep, axes: names } }));
      box.setAttribute("data-selected", keep ? String(keep.length) : "");
    }
    var axes = plot.selectAll("g.axis").data(dims).join("g").attr("class", "axis")
      .attr("data-name", function (d) { return d.m.name; })
      .attr("transform", function (d) { return "translate(" + pos[d.i] + ",0)"; });
    axes.each(function (d) {
      var g = d3.select(this);
      if (d.has) g.call(d3.axisLeft(d.y).ticks(5).tickFormat(tickFormat(d.y)).tickSizeOuter(0));
      [["below", d.lo], ["above", d.hi]].forEach(function (p) {
        if (!d[p[0]]) return;
        var y0 = d.y(p[1]), y1 = yOf(d, p[0] === "below" ? d.lo - 1 : d.hi + 1);
        g.append("line").attr("class", "stretch").attr("y1", y0).attr("y2", y1);
        g.append("text").attr("class", "beyond").attr("x", 6).attr("y", y1 + (y1 > y0 ? 10 : -3))
          .text(d[p[0]] + (p[0] === "below" ? " below" : " above"));
      });
      var title = g.append("g").attr("class", "axis-title").attr("transform", "translate(0," + (-34) + ")");
      title.append("text").attr("class", "axis-name").attr("text-anchor", "middle")
        .text(d.m.label + " " + (d.m.direction === "minimize" ? "↓" : d.m.direction === "target" ? "◎" : "↑"));
      title.append("text").attr("class", "axis-sub").attr("y", 14).attr("text-anchor", "middle").text(d.m.word);
      title.append("title").text(d.m.name + " (" + d.m.word + "): drag to move this axis");
      var brush = d3.brushY().extent([[-12, -STRETCH], [12, h + STRETCH]])
        .on("start brush end", function (ev) {
          if (ev.selection) selections[d.i] = ev.selection; else delete selections[d.i];
          brushed();
        });
      g.append("g").attr("class", "brush").call(brush);
    });
    // Reorder: drag an axis by its name.
    axes.select(".axis-title").style("cursor", "ew-resize").call(d3.drag()
      .subject(function (ev, d) { return { x: pos[d.i], y: 0 }; })
      .on("drag", function (ev, d) {
        pos[d.i] = Math.max(left - colW / 2, Math.min(left + (n - 1) * colW + colW / 2, ev.x));
        order.sort(function (a, b) { return pos[a.i] - pos[b.i]; });
        axes.attr("transform", function (e) { return "translate(" + pos[e.i] + ",0)"; });
        lines.attr("d", path);
      })
      .on("end", function () {
        place();
        axes.transition().duration(150).attr("transform", function (e) { return "translate(" + pos[e.i] + ",0)"; });
        lines.attr("d", path);
        box.setAttribute("data-order", order.map(function (e) { return e.m.name; }).join(","));
      }));
    box.setAttribute("data-order", order.map(function (e) { return e.m.name; }).join(","));
    document.addEventListener("gielis:brush-clear", function () {
      axes.selectAll(".brush").each(function () { d3.select(this).call(d3.brushY().clear); });
      selections = {}; brushed();
    });
  }

  // --- history -------------------------------------------------------------------------
  function lineChart(parent, series, opts) {
    var W = Math.max(parent.clientWidth || 0, 260), H = opts.height || 220;
    var M = { top: 12, right: 16, bottom: 42, left: 62 };
    var gens = series.map(function (p) { return p[0]; });
    var x = d3.scaleLinear().domain(d3.extent(gens)).range([M.left, W - M.right]);
    var ys = series.map(function (p) { return p[1]; });
    var ext = d3.extent(ys);
    if (ext[0] === ext[1]) { var pad = Math.abs(ext[0]) * 0.05 || 0.5; ext = [ext[0] - pad, ext[1] + pad]; }
    var y = d3.scaleLinear().domain(ext).nice(5).range([H - M.bottom, M.top]);
    var svg = d3.select(parent).append("svg").attr("class", "hist " + (opts.cls || ""))
      .attr("viewBox", "0 0 " + W + " " + H).attr("width", W).attr("height", H);
    var span = x.domain()[1] - x.domain()[0];
    svg.append("g").attr("class", "x axis").attr("transform", "translate(0," + (H - M.bottom) + ")")
      .call(d3.axisBottom(x).ticks(Math.min(span, 8)).tickFormat(d3.format("d")));
    svg.append("g").attr("class", "y axis").attr("transform", "translate(" + M.left + ",0)")
      .call(d3.axisLeft(y).ticks(5).tickFormat(tickFormat(y)));
    svg.append("g").attr("class", "grid").attr("transform", "translate(" + M.left + ",0)")
      .call(d3.axisLeft(y).ticks(5).tickSize(-(W - M.left - M.right)).tickFormat(""));
    svg.append("text").attr("class", "axis-label").attr("x", (M.left + W - M.right) / 2).attr("y", H - 6)
      .attr("text-anchor", "middle").text("generation");
    svg.append("text").attr("class", "axis-label").attr("transform", "rotate(-90)")
      .attr("x", -(M.top + H - M.bottom) / 2).attr("y", 14).attr("text-anchor", "middle").text(opts.yLabel);
    svg.append("path").datum(series).attr("class", "series " + (opts.cls || ""))
      .attr("d", d3.line().x(function (p) { return x(p[0]); }).y(function (p) { return y(p[1]); }));
    svg.append("g").selectAll("circle").data(series).join("circle").attr("class", "pt " + (opts.cls || ""))
      .attr("r", 3).attr("cx", function (p) { return x(p[0]); }).attr("cy", function (p) { return y(p[1]); })
      .append("title").text(function (p) { return "generation " + p[0] + ": " + shortValue(p[1]); });
    return svg;
  }

  function history() {
    var box = document.getElementById("history");
    if (!box || !DATA || DATA.history.length < 2) return;
    box.replaceChildren();
    var hs = DATA.history;
    var hv = hs.filter(function (h) { return finite(h.hv); }).map(function (h) { return [h.generation, h.hv]; });
    var grid = document.createElement("div"); grid.className = "hist-grid"; box.appendChild(grid);
    function panel(title, sub) {
      var f = document.createElement("figure"); f.className = "hist-panel";
      var c = document.createElement("figcaption"); c.textContent = title;
      if (sub) { var s = document.createElement("span"); s.className = "muted"; s.textContent = " " + sub; c.appendChild(s); }
      f.appendChild(c); grid.appendChild(f); return f;
    }
    if (hv.length >= 2) {
      var last = hv[hv.length - 1][1], first = hv[0][1];
      lineChart(panel("Hypervolume", shortValue(first) + " → " + shortValue(last) + " (higher is better)"),
                hv, { yLabel: "hypervolume", cls: "hv" });
    }
    (DATA.objectives || []).forEach(function (o, k) {
      var m = DATA.measures.filter(function (x) { return x.name === o; })[0];
      var pts = hs.filter(function (h) { return finite(h.best[o]); }).map(function (h) { return [h.generation, h.best[o]]; });
      if (pts.length < 2) return;
      var label = m ? m.label : o;
      lineChart(panel("Best " + label + " per generation", o + (m ? ", " + m.word : "")), pts,
                { yLabel: "best " + label, cls: "obj obj" + (k % 4) });
    });
  }

  function drawAll() { parallel(); history(); }
  document.addEventListener("DOMContentLoaded", function () {
    var d = document.getElementById("gallery-data");
    if (d) { try { DATA = JSON.parse(d.textContent); } catch (e) { DATA = null; } }
    drawAll();
    var w = window.innerWidth, timer = null;
    window.addEventListener("resize", function () {
      if (Math.abs(window.innerWidth - w) < 40) return;
      w = window.innerWidth; clearTimeout(timer);
      timer = setTimeout(function () { document.dispatchEvent(new CustomEvent("gielis:brush", { detail: { slugs: null, axes: [] } })); drawAll(); }, 200);
    });
  });
})();
