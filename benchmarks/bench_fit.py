"""``gielis fit`` on public model files: how close, how long, and the pictures.

The files are the sample shapes Debian's ``prusa-slicer`` package ships
(``/usr/share/PrusaSlicer/shapes``, installed by ``make test``): a cylinder (close to a
supershape: a squarish profile turned about an axis), the Stanford bunny (roughly round),
and a torus (not star-shaped: rays from its centre cross the tube twice), plus the bunny
refined to about 100 000 triangles (the size the README promises a fit within a minute
for). The baseline in the same process is the fit of a supershape's own mesh, whose
genes are known. ``--quick`` fits the torus and the known shape once.

Run: ``.venv/bin/python benchmarks/bench_fit.py [--quick] [--out DIR]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
import trimesh

SHAPES = Path("/usr/share/PrusaSlicer/shapes")


def _fit(path_or_mesh, out: Path, name: str, up: str = "auto") -> dict:
    from gielis.evolve.fit import fit_mesh
    from gielis.filescore.load import prepare_mesh
    from gielis.render.pictures import compare_sheet, save_png

    t0 = time.perf_counter()
    if isinstance(path_or_mesh, Path):
        mesh, _, _ = prepare_mesh(path_or_mesh)
    else:
        mesh = path_or_mesh
    fit = fit_mesh(mesh, up=up)
    seconds = time.perf_counter() - t0
    image, iou = compare_sheet(mesh, fit.mesh(128))
    save_png(out / f"fit-{name}.png", image, colors=256)
    print(f"{name:<14} {len(mesh.faces):>7} tri  {seconds:6.1f} s  chamfer "
          f"{100 * fit.chamfer_relative:5.2f} % of diagonal  radial RMS "
          f"{100 * fit.radial_rms:5.1f} %  IoU mean {iou.mean():.2f} min {iou.min():.2f}  "
          f"star {fit.star_fraction:.2f}  up {fit.up}  {fit.command().split()[3]}",
          flush=True)
    return {"seconds": seconds, "fit": fit}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="one file and the known shape")
    ap.add_argument("--out", default="out/bench-fit", help="where the pictures go")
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
        bunny = trimesh.load(SHAPES / "bunny.stl", force="mesh")
        v, f = trimesh.remesh.subdivide_loop(bunny.vertices, bunny.faces, iterations=4)
        v, f = trimesh.remesh.subdivide_to_size(v, f, max_edge=float(np.ptp(v, 0).max()) / 180)
        big = out / "bunny-100k.stl"
        trimesh.Trimesh(v, f).export(big)
        runs["bunny-100k"] = _fit(big, out, "bunny-100k")
    for n, r in runs.items():
        print(f"ratio {n} / star-preset fit time: {r['seconds'] / base['seconds']:.2f}x")
    print(f"pictures in {out}/fit-*.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
