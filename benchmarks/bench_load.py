"""Benchmark ``load_mesh`` (own STL reader, weld by position) against trimesh's own path.

The baseline is what load_mesh did before: ``trimesh.load(process=False)`` then
``merge_vertices()`` (which welds by index and UV, at an absolute 1e-8 grid). Both read the
same binary and ASCII STLs, and a seam-split OBJ, in the same process.

Usage::

    .venv/bin/python benchmarks/bench_load.py            # ~200k triangles
    .venv/bin/python benchmarks/bench_load.py --quick    # ~10k, best of 1

Prints seconds per file for each path, the ratio, and whether each result is watertight.
"""

from __future__ import annotations

import argparse
import platform
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh

from gielis.shapes import load_mesh


def _baseline(path: Path) -> trimesh.Trimesh:
    m = trimesh.load(str(path), force="mesh", process=False)
    m.merge_vertices()
    return m


def _best(fn, path: Path, repeat: int) -> tuple[float, trimesh.Trimesh]:
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn(path)
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    """Run the benchmark and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="~10k triangles, best of 1")
    args = ap.parse_args()
    sub = 4 if args.quick else 6  # icosphere(4): 5k faces, (6): 82k; two spheres below
    repeat = 1 if args.quick else 3
    sphere = trimesh.creation.icosphere(sub)
    mesh = trimesh.util.concatenate([sphere, sphere.copy().apply_translation([3, 0, 0])])
    print(f"{platform.node()} {platform.processor() or platform.machine()}, "
          f"{len(mesh.faces)} triangles")
    with tempfile.TemporaryDirectory() as d:
        files = {"binary STL": Path(d) / "m.stl", "ASCII STL": Path(d) / "a.stl",
                 "seam OBJ": Path(d) / "m.obj"}
        mesh.export(files["binary STL"])
        files["ASCII STL"].write_text(mesh.export(file_type="stl_ascii"))
        v = mesh.vertices[mesh.faces].reshape(-1, 3)
        trimesh.Trimesh(v, np.arange(len(v)).reshape(-1, 3), process=False).export(
            files["seam OBJ"])
        print(f"{'file':<12} {'load_mesh s':>12} {'baseline s':>11} {'ratio':>6}  watertight")
        for name, p in files.items():
            ours, a = _best(load_mesh, p, repeat)
            base, b = _best(_baseline, p, repeat)
            print(f"{name:<12} {ours:12.3f} {base:11.3f} {base / ours:5.2f}x  "
                  f"{a.is_watertight} / {b.is_watertight}")


if __name__ == "__main__":
    main()
