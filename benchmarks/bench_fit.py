"""``gielis fit`` on public model files: how close, how long, and the pictures.

The files are public models read where their packages install them (none is copied into
the repository):

- Debian's ``prusa-slicer`` package's sample shapes (``/usr/share/PrusaSlicer/shapes``,
  installed by ``make test``): a cylinder (close to a supershape: a squarish profile
  turned about an axis), the Stanford bunny (roughly round), and a torus (not star-shaped:
  rays from its centre cross the tube twice);
- from npm (``npm install --prefix out/models teapot@1.0.0 bunny@1.0.1``; ``--models``
  names another prefix), both public domain: Martin Newell's Utah teapot (not star-shaped:
  its handle and spout, the kind a mug with a handle is) and the Stanford bunny as a
  scanned mesh (the PrusaSlicer one has 292 triangles);
- from Debian's ``povray-examples`` package (CC BY-SA 3.0, Persistence of Vision Raytracer
  Pty. Ltd.; made by Jaime Vives Piqueres in Wings 3D, 2011), the two vases of POV-Ray's
  mesh-camera demo, ``vase1.inc`` (a slender vase with a flared neck) and ``vase2.inc`` (a
  round-bellied jar), each a ``mesh2`` of 3 136 triangles: thin-walled open vessels, so no
  ray from the centre crosses the surface only once (the fit follows the outer envelope).
  Read where the package installs them or from the package unpacked under ``--models``,
  without installing it::

      (mkdir -p out/models && cd out/models &&
        apt-get download povray-examples=1:3.7.0.10-2 &&
        dpkg-deb -x povray-examples_*.deb povray-examples)

- the bunny refined to about 196 000 triangles (over the 100 000 the README promises a fit within
  a minute for).

A file that is not installed is named with the command that installs it, and skipped. The
baseline in the same process is the fit of a supershape's own mesh, whose genes are known.
``--quick`` fits the torus and the known shape once.

Run: ``.venv/bin/python benchmarks/bench_fit.py [--quick] [--out DIR] [--models DIR]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import sys
import time
from pathlib import Path

import numpy as np
import trimesh

SHAPES = Path("/usr/share/PrusaSlicer/shapes")
#: npm packages holding public models as ``positions`` and ``cells`` arrays (a CommonJS
#: module each): name -> (version, module file). Both are public domain.
NPM_MODELS = {"teapot": ("1.0.0", "teapot.js"), "bunny": ("1.0.1", "index.js")}
#: where ``povray-examples`` keeps its mesh-camera demo, below ``/`` when installed or below
#: ``MODELS/povray-examples`` when unpacked there with ``dpkg-deb -x``
POVRAY_VASES = Path("usr/share/doc/povray/examples/camera/mesh_camera")
POVRAY_FETCH = ("(mkdir -p {models} && cd {models} "
                "&& apt-get download povray-examples=1:3.7.0.10-2 "
                "&& dpkg-deb -x povray-examples_*.deb povray-examples)")


def povray_mesh2(src: Path) -> trimesh.Trimesh:
    """The ``mesh2`` of a POV-Ray include file: its vertex_vectors and face_indices.

    Normals, uv maps and textures are left out; faces are turned outwards (Wings 3D's
    export winds them the other way round, for POV-Ray's left-handed axes).
    """
    text = src.read_text()

    def vectors(block: str) -> np.ndarray:
        found = re.search(block + r"\s*\{\s*(\d+)\s*,([^}]*)\}", text)
        if found is None:
            raise ValueError(f"{src}: no {block} in a mesh2")
        rows = [[float(x) for x in t.split(",")] for t in re.findall(r"<([^>]*)>", found[2])]
        if len(rows) != int(found[1]):
            raise ValueError(f"{src}: {block} holds {len(rows)} vectors, not {found[1]}")
        return np.array(rows)

    mesh = trimesh.Trimesh(vectors("vertex_vectors"), vectors("face_indices").astype(int))
    if mesh.volume < 0:
        mesh.invert()
    return mesh


def povray_vase_stl(models: Path, name: str, out: Path) -> Path | None:
    """Write POV-Ray's ``name``.inc vase as STL; None when the package is not found."""
    for root in (Path("/"), models / "povray-examples"):
        src = root / POVRAY_VASES / f"{name}.inc"
        if src.is_file():
            path = out / f"{name}-povray.stl"
            povray_mesh2(src).export(path)
            return path
    return None


def npm_stl(models: Path, name: str, out: Path) -> Path | None:
    """Write the mesh of the npm package ``name`` installed under ``models`` as STL.

    Returns None when the package is not installed there.
    """
    version, module = NPM_MODELS[name]
    src = models / "node_modules" / name / module
    if not src.is_file():
        return None
    arrays = {k: json.loads(v) for k, v in re.findall(
        r"exports\.(positions|cells)\s*=\s*(\[.*?\]\])\s*;?", src.read_text(), re.S)}
    path = out / f"{name}-npm.stl"
    trimesh.Trimesh(arrays["positions"], arrays["cells"], process=False).export(path)
    return path


def _fit(path_or_mesh, out: Path, name: str, up: str = "auto") -> dict:
    from gielis.evolve.fit import fit_mesh
    from gielis.filescore.load import prepare_mesh
    from gielis.render.pictures import compare_sheet, save_png

    t0, c0 = time.perf_counter(), time.process_time()
    if isinstance(path_or_mesh, Path):
        mesh, _, _ = prepare_mesh(path_or_mesh)
    else:
        mesh = path_or_mesh
    fit = fit_mesh(mesh, up=up)
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    image, iou = compare_sheet(mesh, fit.mesh(128))
    save_png(out / f"fit-{name}.png", image, colors=256)
    # CPU seconds beside the wall's: on a shared machine the wall time is mostly waiting
    print(f"{name:<14} {len(mesh.faces):>7} tri  {seconds:6.1f} s (CPU {cpu:5.1f} s)  chamfer "
          f"{100 * fit.chamfer_relative:5.2f} % of diagonal  radial RMS "
          f"{100 * fit.radial_rms:5.1f} %  IoU mean {iou.mean():.2f} min {iou.min():.2f}  "
          f"star {fit.star_fraction:.2f}  up {fit.up}  {fit.command().split()[3]}",
          flush=True)
    return {"seconds": seconds, "cpu": cpu, "fit": fit}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one file and the known shape")
    ap.add_argument("--out", default="out/bench-fit", help="where the pictures go")
    ap.add_argument("--models", default="out/models",
                    help="npm prefix holding the teapot and bunny packages, and where "
                         "povray-examples may be unpacked (default out/models)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"bench_fit on {platform.node()} ({os.cpu_count()} cores), "
          f"load {os.getloadavg()[0]:.1f}, {time.strftime('%Y-%m-%d')}")
    import gielis

    known = gielis.preset("star").mesh(128)
    known.apply_scale(30.0)
    base = _fit(known, out, "star-preset")
    if not SHAPES.is_dir():
        print(f"{SHAPES} is missing (Debian's prusa-slicer package): only the baseline ran")
        return 0
    names = ["torus"] if args.quick else ["cylinder", "bunny", "torus"]
    runs = {n: _fit(SHAPES / f"{n}.stl", out, n) for n in names}
    if not args.quick:
        for name, (version, _) in NPM_MODELS.items():
            path = npm_stl(Path(args.models), name, out)
            if path is None:
                print(f"{name}: not installed under {args.models}; install it with `npm "
                      f"install --prefix {args.models} {name}@{version}` (skipped)")
            else:
                runs[f"{name}-npm"] = _fit(path, out, f"{name}-npm")
        for name in ("vase1", "vase2"):
            path = povray_vase_stl(Path(args.models), name, out)
            if path is None:
                fetch = POVRAY_FETCH.format(models=args.models)
                print(f"{name}: POV-Ray's povray-examples is neither installed nor unpacked "
                      f"under {args.models}; unpack it with `{fetch}` (skipped)")
            else:
                runs[f"{name}-povray"] = _fit(path, out, f"{name}-povray")
        bunny = trimesh.load(SHAPES / "bunny.stl", force="mesh")
        v, f = trimesh.remesh.subdivide_loop(bunny.vertices, bunny.faces, iterations=4)
        v, f = trimesh.remesh.subdivide_to_size(v, f, max_edge=float(np.ptp(v, 0).max()) / 180)
        big = out / "bunny-fine.stl"
        trimesh.Trimesh(v, f).export(big)
        runs["bunny-fine"] = _fit(big, out, "bunny-fine")
    for n, r in runs.items():
        print(f"ratio {n} / star-preset fit time: {r['seconds'] / base['seconds']:.2f}x")
    print(f"pictures in {out}/fit-*.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
