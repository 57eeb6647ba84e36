"""Mesh build time of a supershape at resolutions 32, 64, 128, 256.

The fast path is ``Supershape.mesh`` (log-space superformula on the U + V+1 grid angles,
one broadcast for the vertices, cached face topology). The baseline builds the same
vertices point by point with the textbook formula and a Python loop, as a naive
implementation would, and lets trimesh weld a duplicated seam.

Run: ``.venv/bin/python benchmarks/bench_shapes.py`` (``--quick``: a check that it runs)
"""

from __future__ import annotations

import argparse
import platform
import time

import numpy as np
import trimesh

from gielis import preset
from gielis.shapes.topology import sphere_faces


def naive_mesh(genome: dict, res: int) -> trimesh.Trimesh:
    def r(t, m, n1, n2, n3):
        return (abs(np.cos(m * t / 4)) ** n2 + abs(np.sin(m * t / 4)) ** n3) ** (-1 / n1)

    g = genome
    verts = []
    for j in range(1, res):
        phi = -np.pi / 2 + np.pi * j / res
        r2 = r(phi, g["m2"], g["n21"], g["n22"], g["n23"])
        for i in range(res):
            th = -np.pi + 2 * np.pi * i / res
            r1 = r(th, g["m1"], g["n11"], g["n12"], g["n13"])
            verts.append((r1 * np.cos(th) * r2 * np.cos(phi), r1 * np.sin(th) * r2 * np.cos(phi),
                          r2 * np.sin(phi)))
    verts.append((0, 0, -r(-np.pi / 2, g["m2"], g["n21"], g["n22"], g["n23"])))
    verts.append((0, 0, r(np.pi / 2, g["m2"], g["n21"], g["n22"], g["n23"])))
    return trimesh.Trimesh(np.array(verts), sphere_faces(res, res).copy(), process=True)


def best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="resolutions 32 and 64, fewer repeats")
    args = ap.parse_args()
    shape = preset("range60-run4")
    print(f"# bench_shapes  {platform.node()}  {platform.processor() or platform.machine()}  "
          f"{time.strftime('%Y-%m-%d')}")
    print(f"{'resolution':>10} {'triangles':>10} {'fast ms':>9} {'naive ms':>9} {'ratio':>7}")
    for res in (32, 64) if args.quick else (32, 64, 128, 256):
        shape.mesh(res)  # warm the topology cache once, as a run does
        fast = best_of(lambda r=res: shape.mesh(r), 3 if args.quick else 20 if res < 256 else 5)
        naive = best_of(lambda r=res: naive_mesh(shape.genome, r),
                        1 if args.quick or res == 256 else 3)
        print(f"{res:>10} {2 * res * (res - 1):>10} {fast * 1e3:>9.2f} {naive * 1e3:>9.1f} "
              f"{naive / fast:>6.0f}x")


if __name__ == "__main__":
    main()
