// gielis gallery: the shape page's 3D view (three.js + OrbitControls, vendored in
// static/vendor). The mesh comes from meshes/SLUG.js, which calls gielisMesh("<base64>"):
// a <script> tag works from file://, where fetch() of a local file is refused.
// Format (little-endian): "GLM1", uint32 vertices, uint32 triangles, float32 box lo[3]
// hi[3], uint16 positions quantised in the box, uint16 (uint32 past 65535) indices.
(function () {
  "use strict";

  function decode(b64) {
    var bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    var view = new DataView(bytes.buffer);
    var nv = view.getUint32(4, true), nf = view.getUint32(8, true);
    var lo = [], hi = [];
    for (var k = 0; k < 3; k++) {
      lo.push(view.getFloat32(12 + 4 * k, true));
      hi.push(view.getFloat32(24 + 4 * k, true));
    }
    var pos = new Float32Array(nv * 3), off = 36;
    for (var v = 0; v < nv * 3; v++) {
      var a = v % 3;
      pos[v] = lo[a] + view.getUint16(off + 2 * v, true) / 65535 * (hi[a] - lo[a]);
    }
    off += nv * 6;
    var wide = nv >= 65536, idx = wide ? new Uint32Array(nf * 3) : new Uint16Array(nf * 3);
    for (var t = 0; t < nf * 3; t++) {
      idx[t] = wide ? view.getUint32(off + 4 * t, true) : view.getUint16(off + 2 * t, true);
    }
    return { positions: pos, indices: idx, lo: lo, hi: hi };
  }

  function webglOK() {
    try {
      var c = document.createElement("canvas");
      return !!(window.WebGLRenderingContext && (c.getContext("webgl2") || c.getContext("webgl")));
    } catch (e) { return false; }
  }

  // Crease-aware normals: each corner averages the (area-weighted) normals of the faces
  // around its vertex that lie within CREASE degrees of its own face, so smooth parts
  // shade smooth (no facets, no stripes from long thin triangles) and sharp edges stay.
  var CREASE = 45;
  function creased(pos, idx) {
    var nf = idx.length / 3, nv = pos.length / 3, k, f, g;
    var fn = new Float32Array(nf * 3), un = new Float32Array(nf * 3);
    for (f = 0; f < nf; f++) {
      var a = idx[3 * f] * 3, b = idx[3 * f + 1] * 3, c = idx[3 * f + 2] * 3;
      var ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
      var vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
      var nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      var len = Math.sqrt(nx * nx + ny * ny + nz * nz) || 1;
      fn[3 * f] = nx; fn[3 * f + 1] = ny; fn[3 * f + 2] = nz;
      un[3 * f] = nx / len; un[3 * f + 1] = ny / len; un[3 * f + 2] = nz / len;
    }
    var start = new Uint32Array(nv + 1), list = new Uint32Array(nf * 3), fill;
    for (k = 0; k < nf * 3; k++) start[idx[k] + 1]++;
    for (k = 0; k < nv; k++) start[k + 1] += start[k];
    fill = start.slice(0, nv);
    for (k = 0; k < nf * 3; k++) list[fill[idx[k]]++] = Math.floor(k / 3);
    var cosT = Math.cos(CREASE * Math.PI / 180);
    var outP = new Float32Array(nf * 9), outN = new Float32Array(nf * 9);
    for (f = 0; f < nf; f++) {
      for (var j = 0; j < 3; j++) {
        var v = idx[3 * f + j], o = 9 * f + 3 * j, sx = 0, sy = 0, sz = 0;
        outP[o] = pos[3 * v]; outP[o + 1] = pos[3 * v + 1]; outP[o + 2] = pos[3 * v + 2];
        for (k = start[v]; k < start[v + 1]; k++) {
          g = list[k];
          if (un[3 * f] * un[3 * g] + un[3 * f + 1] * un[3 * g + 1] + un[3 * f + 2] * un[3 * g + 2] >= cosT) {
            sx += fn[3 * g]; sy += fn[3 * g + 1]; sz += fn[3 * g + 2];
          }
        }
        var l = Math.sqrt(sx * sx + sy * sy + sz * sz);
        if (l > 0) { outN[o] = sx / l; outN[o + 1] = sy / l; outN[o + 2] = sz / l; }
        else { outN[o] = un[3 * f]; outN[o + 1] = un[3 * f + 1]; outN[o + 2] = un[3 * f + 2]; }
      }
    }
    var geom = new THREE.BufferGeometry();
    geom.setAttribute("position", new THREE.BufferAttribute(outP, 3));
    geom.setAttribute("normal", new THREE.BufferAttribute(outN, 3));
    return geom;
  }

  // A soft round shadow under the shape (a radial gradient, no shadow maps: cheap, calm).
  function contactShadow(w, d) {
    var c = document.createElement("canvas"); c.width = c.height = 128;
    var x = c.getContext("2d"), grad = x.createRadialGradient(64, 64, 4, 64, 64, 64);
    grad.addColorStop(0, "rgba(30,36,48,0.42)"); grad.addColorStop(0.55, "rgba(30,36,48,0.18)");
    grad.addColorStop(1, "rgba(30,36,48,0)");
    x.fillStyle = grad; x.fillRect(0, 0, 128, 128);
    var tex = new THREE.CanvasTexture(c);
    var m = new THREE.Mesh(new THREE.PlaneGeometry(w * 1.35, d * 1.35),
                           new THREE.MeshBasicMaterial({ map: tex, transparent: true, depthWrite: false }));
    m.position.z = 0.05;
    return m;
  }

  function fmtMM(v) { return (v >= 9.95 ? v.toFixed(0) : v.toFixed(1).replace(/\.0$/, "")) + " mm"; }

  window.gielisMesh = function (b64) {
    var box = document.getElementById("view3d");
    var hint = document.getElementById("view-hint");
    if (!box || !window.THREE || !THREE.OrbitControls) return;
    if (!webglOK()) {
      box.setAttribute("data-state", "still");
      if (hint) hint.textContent = "The 3D view needs WebGL, which this browser lacks: a still picture instead.";
      return;
    }
    var m = decode(b64);
    // In millimetres on the plate: the print size the page states (data-size-mm), the
    // shape standing on z = 0 and centred over the plate's middle.
    var ext = [0, 1, 2].map(function (a) { return m.hi[a] - m.lo[a]; });
    var longest = Math.max(ext[0], ext[1], ext[2]) || 1;
    var sizeMM = (box.getAttribute("data-size-mm") || "").split(" ").map(parseFloat).filter(isFinite);
    var scale = sizeMM.length === 3 ? Math.max(sizeMM[0], sizeMM[1], sizeMM[2]) / longest : 60 / longest;
    for (var i = 0; i < m.positions.length; i++) {
      var a = i % 3, mid = (m.lo[a] + m.hi[a]) / 2;
      m.positions[i] = a === 2 ? (m.positions[i] - m.lo[2]) * scale : (m.positions[i] - mid) * scale;
    }
    var W = ext[0] * scale, D = ext[1] * scale, Hh = ext[2] * scale;
    var geom = creased(m.positions, m.indices);
    var r = Math.sqrt(W * W + D * D + Hh * Hh) / 2 || 1;

    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf3f4f6);
    var material = new THREE.MeshStandardMaterial({ color: 0xd08a5c, roughness: 0.62, metalness: 0.0,
                                                    side: THREE.DoubleSide });
    scene.add(new THREE.Mesh(geom, material));
    // Soft light: a sky/ground hemisphere, a broad key from the front, a fill from behind.
    scene.add(new THREE.HemisphereLight(0xffffff, 0xb9b1a6, 1.5));
    var key = new THREE.DirectionalLight(0xffffff, 1.25);
    key.position.set(1.5, -2.5, 3.5);
    scene.add(key);
    var fill = new THREE.DirectionalLight(0xffffff, 0.45);
    fill.position.set(-3, 2, 1.5);
    scene.add(fill);

    // The build plate: a slab with a 10 mm grid (50 mm lines darker), wider than the shape.
    var plate = Math.max(100, Math.ceil(Math.max(W, D) * 1.6 / 10) * 10);
    var slab = new THREE.Mesh(new THREE.BoxGeometry(plate, plate, 2),
                              new THREE.MeshStandardMaterial({ color: 0xdfe2e8, roughness: 0.9 }));
    slab.position.z = -1.01;
    scene.add(slab);
    var grid = new THREE.GridHelper(plate, plate / 10, 0x9aa3b2, 0xc3c8d1);
    grid.rotation.x = Math.PI / 2;
    grid.position.z = 0.02;
    scene.add(grid);
    scene.add(contactShadow(W, D));

    // Dimension lines along the box's front and side and up its front-left edge (off to
    // the side from the home view, never across the shape), labelled in mm.
    var off = Math.max(W, D, Hh) * 0.08 + 2, x0 = -W / 2, x1 = W / 2, y0 = -D / 2, y1 = D / 2;
    var t = off * 0.35, segs = [], dims = [
      { a: [x0, y0 - off, 0.3], b: [x1, y0 - off, 0.3], tick: [0, t, 0], text: fmtMM(W), name: "width" },
      { a: [x1 + off, y0, 0.3], b: [x1 + off, y1, 0.3], tick: [t, 0, 0], text: fmtMM(D), name: "depth" },
      { a: [x0 - off, y0 - off, 0], b: [x0 - off, y0 - off, Hh], tick: [t, t, 0], text: fmtMM(Hh), name: "height" }];
    dims.forEach(function (d) {
      segs.push.apply(segs, d.a.concat(d.b));
      [d.a, d.b].forEach(function (p) {
        segs.push(p[0] - d.tick[0], p[1] - d.tick[1], p[2] - d.tick[2], p[0] + d.tick[0], p[1] + d.tick[1], p[2] + d.tick[2]);
      });
    });
    var lineGeom = new THREE.BufferGeometry();
    lineGeom.setAttribute("position", new THREE.BufferAttribute(new Float32Array(segs), 3));
    var lines = new THREE.LineSegments(lineGeom, new THREE.LineBasicMaterial({ color: 0x1d4ed8, depthTest: false }));
    lines.renderOrder = 2;
    scene.add(lines);
    var labels = dims.map(function (d) {
      var span = document.createElement("span");
      span.className = "dim-label"; span.textContent = d.text; span.setAttribute("data-dim", d.name);
      box.appendChild(span);
      return { el: span, at: new THREE.Vector3((d.a[0] + d.b[0]) / 2, (d.a[1] + d.b[1]) / 2, (d.a[2] + d.b[2]) / 2) };
    });

    var target = new THREE.Vector3(0, 0, Hh / 2);
    var camera = new THREE.PerspectiveCamera(35, 1, r / 100, r * 200);
    camera.up.set(0, 0, 1);  // the shapes stand on z, as printed
    var home = new THREE.Vector3(r * 2.3, -r * 2.9, Hh / 2 + r * 1.8);
    camera.position.copy(home);
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    var canvas = renderer.domElement;
    canvas.setAttribute("aria-label", "3D view: drag to turn, scroll to zoom");
    canvas.tabIndex = 0;
    box.appendChild(canvas);
    box.setAttribute("data-state", "3d");
    box.setAttribute("data-plate", String(plate));
    box.setAttribute("data-dims", [W, D, Hh].map(function (v) { return v.toFixed(1); }).join(" "));

    var controls = new THREE.OrbitControls(camera, canvas);
    controls.target.copy(target);
    controls.enableDamping = false;
    controls.minDistance = r * 1.2;
    controls.maxDistance = r * 9;
    controls.enablePan = false;
    controls.listenToKeyEvents(canvas);
    controls.update();

    var side = 300;
    function size() {
      side = box.clientWidth || 300;
      renderer.setSize(side, side, false);
      canvas.style.width = "100%";
      canvas.style.height = "auto";
      camera.aspect = 1;
      camera.updateProjectionMatrix();
      draw();
    }
    var v = new THREE.Vector3();
    function draw() {
      renderer.render(scene, camera);
      labels.forEach(function (l) {
        v.copy(l.at).project(camera);
        var show = v.z < 1 && Math.abs(v.x) < 1.1 && Math.abs(v.y) < 1.1;
        l.el.hidden = !show;
        // Kept whole inside the view, however the shape is turned.
        var hw = l.el.offsetWidth / 2 + 2, hh = l.el.offsetHeight / 2 + 2;
        l.el.style.left = Math.max(hw, Math.min(side - hw, (v.x + 1) / 2 * side)) + "px";
        l.el.style.top = Math.max(hh, Math.min(side - hh, (1 - v.y) / 2 * side)) + "px";
      });
      box.setAttribute("data-azimuth", controls.getAzimuthalAngle().toFixed(4));
      box.setAttribute("data-polar", controls.getPolarAngle().toFixed(4));
      box.setAttribute("data-distance", camera.position.distanceTo(controls.target).toFixed(4));
    }
    controls.addEventListener("change", draw);
    canvas.addEventListener("dblclick", function () {
      camera.position.copy(home);
      controls.target.copy(target);
      controls.update();
    });
    window.addEventListener("resize", size);
    size();
  };
})();
