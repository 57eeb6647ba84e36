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
    var geom = new THREE.BufferGeometry();
    geom.setAttribute("position", new THREE.BufferAttribute(m.positions, 3));
    geom.setIndex(new THREE.BufferAttribute(m.indices, 1));
    geom.computeVertexNormals();
    geom.computeBoundingSphere();
    var c = geom.boundingSphere.center, r = geom.boundingSphere.radius || 1;
    geom.translate(-c.x, -c.y, -c.z);

    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf0f0f2);
    var material = new THREE.MeshStandardMaterial({ color: 0xd08a5c, roughness: 0.55, metalness: 0.05,
                                                    side: THREE.DoubleSide });
    scene.add(new THREE.Mesh(geom, material));
    scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a99, 1.6));
    var key = new THREE.DirectionalLight(0xffffff, 1.8);
    key.position.set(2, -3, 4);
    scene.add(key);
    var rim = new THREE.DirectionalLight(0xffffff, 0.6);
    rim.position.set(-3, 2, -1);
    scene.add(rim);

    var camera = new THREE.PerspectiveCamera(35, 1, r / 100, r * 100);
    camera.up.set(0, 0, 1);  // the shapes stand on z, as printed
    var home = new THREE.Vector3(r * 2.2, -r * 2.2, r * 1.5);
    camera.position.copy(home);
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    var canvas = renderer.domElement;
    canvas.setAttribute("aria-label", "3D view: drag to turn, scroll to zoom");
    canvas.tabIndex = 0;
    box.appendChild(canvas);
    box.setAttribute("data-state", "3d");

    var controls = new THREE.OrbitControls(camera, canvas);
    controls.enableDamping = false;
    controls.minDistance = r * 1.2;
    controls.maxDistance = r * 8;
    controls.enablePan = false;
    controls.listenToKeyEvents(canvas);

    function size() {
      var w = box.clientWidth || 300;
      renderer.setSize(w, w, false);
      canvas.style.width = "100%";
      canvas.style.height = "auto";
      camera.aspect = 1;
      camera.updateProjectionMatrix();
      draw();
    }
    function draw() {
      renderer.render(scene, camera);
      box.setAttribute("data-azimuth", controls.getAzimuthalAngle().toFixed(4));
      box.setAttribute("data-polar", controls.getPolarAngle().toFixed(4));
      box.setAttribute("data-distance", camera.position.length().toFixed(4));
    }
    controls.addEventListener("change", draw);
    canvas.addEventListener("dblclick", function () {
      camera.position.copy(home);
      controls.target.set(0, 0, 0);
      controls.update();
    });
    window.addEventListener("resize", size);
    size();
  };
})();
