"""Benchmark the print checks per check, against a candidate's render and the old wall estimate.

Each check of :func:`gielis.aesthetics.printability` is timed alone on fresh meshes of
random genomes (8064 triangles, the evolution's resolution 64), so trimesh's caches and
the ray engine's scene are cold as they are for a new candidate. In the same process:

- the render of the same candidates (the measures' views, silhouette and depth), the budget
  the default checks must stay under;
- the baseline: the thinnest-wall estimate the project had before, 512 area-weighted
  rays against all triangles by a vectorized Möller-Trumbore in numpy.

Usage::

    .venv/bin/python benchmarks/bench_print.py            # 20 genomes
    .venv/bin/python benchmarks/bench_print.py --quick    # 3 genomes
"""

from __future__ import annotations

import argparse
import importlib
import os
import platform
import time

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

import numpy as np  # noqa: E402

from gielis.aesthetics.meshfacts import facts  # noqa: E402
from gielis.shapes import PRINT_SIZE_MM, print_scale, space  # noqa: E402

# The module (the package re-exports its function under the same name).
pr = importlib.import_module("gielis.aesthetics.printability")


def old_thinnest_wall(mesh, n_rays=512, seed=0, chunk=64):
    """The previous estimate: 512 sampled faces, every ray against every triangle."""
    mf = facts(mesh)
    rng = np.random.default_rng(seed)
    w = mf.area / mf.area.sum()
    idx = rng.choice(len(mesh.faces), size=n_rays, replace=False, p=w)
    d = -mf.normals[idx]
    o = mf.centers[idx] + 1e-6 * float(mesh.scale) * d
    tris = np.asarray(mesh.vertices)[mesh.faces]
    v0, e1, e2 = tris[:, 0], tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0]
    best = np.inf
    for s in range(0, n_rays, chunk):
        oo, dd = o[s:s + chunk, None], d[s:s + chunk, None]
        p = np.cross(dd, e2[None])
        det = np.einsum("rfk,fk->rf", p, e1)
        inv = 1.0 / np.where(np.abs(det) > 1e-14, det, np.inf)
        tv = oo - v0[None]
        u = np.einsum("rfk,rfk->rf", tv, p) * inv
        q = np.cross(tv, e1[None])
        v = np.einsum("rk,rfk->rf", dd[:, 0], q) * inv
        t = np.einsum("fk,rfk->rf", e2, q) * inv
        hit = (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
        best = min(best, float(np.where(hit, t, np.inf).min()))
    return best


def timed(fn, meshes, fresh=True):
    """Median ms of ``fn(mesh)`` over ``meshes`` (each a cold copy when ``fresh``)."""
    out = []
    for m in meshes:
        m = m.copy() if fresh else m
        t = time.perf_counter()
        fn(m)
        out.append(time.perf_counter() - t)
    return 1000 * float(np.median(out))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="3 genomes")
    args = ap.parse_args()
    n = 3 if args.quick else 20
    sp = space("0-60")
    rng = np.random.default_rng(1)
    meshes = []
    while len(meshes) < n:
        try:
            meshes.append(sp.shape(sp.sample(rng)).mesh(64))
        except Exception:  # noqa: BLE001  (an unmeshable random genome: draw another)
            continue
    pr.printability(meshes[0].copy())  # import and warm the ray engine once

    def scaled(m):
        s = print_scale(m, size_mm=PRINT_SIZE_MM)
        return s, np.asarray(m.vertices) * s

    def orientations(m):
        s, v = scaled(m)
        pr._orientations(m, v, np.asarray(m.faces), facts(m), s, pr.OVERHANG_DEG, pr.LAYER_MM)

    def stability(m):
        s, v = scaled(m)
        r = {}
        pr._bodies(r, m, facts(m), v, pr.NOZZLE_MM)
        com, f = r["_com"], np.asarray(m.faces)
        for u, _ in pr.ORIENTATIONS:
            pr._stability(v, f, facts(m), com, np.asarray(u, float), pr.LAYER_MM,
                          pr.FOOT_NOZZLES * pr.NOZZLE_MM)

    def bodies(m):
        _, v = scaled(m)
        pr._bodies({}, m, facts(m), v, pr.NOZZLE_MM)

    def walls(m):
        pr._walls(m, facts(m), print_scale(m, size_mm=PRINT_SIZE_MM), pr.NOZZLE_MM,
                  pr.LAYER_MM, pr.TIP_MM)

    rows = [("closed, wound, volume (edge facts)", lambda m: facts(m)),
            ("parts and their sizes", bodies),
            ("thinnest wall (ray per face, Embree)", walls),
            ("overhang share, six orientations", orientations),
            ("stability, six orientations (+ parts)", stability),
            ("printability(): every check + verdict", lambda m: pr.printability(m))]
    print(f"{platform.node()} {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} cores, {n} random 0-60 genomes, {len(meshes[0].faces)} triangles")
    for name, fn in rows:
        print(f"  {name:40s} {timed(fn, meshes):8.2f} ms")

    import gielis.render as render  # noqa: E402  (OpenGL only for the budget figure)
    from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE  # noqa: E402  (as above)

    r = render.get_renderer(VIEW_SIZE, VIEW_SET)
    r.render(meshes[0], channels=("silhouette", "depth"))
    rt = timed(lambda m: r.render(m, channels=("silhouette", "depth")), meshes)
    full = timed(lambda m: pr.printability(m), meshes)
    old = timed(old_thinnest_wall, meshes)
    print(f"  {f'render, {VIEW_SET} {VIEW_SIZE} px (the budget)':40s} {rt:8.2f} ms")
    print(f"  {'baseline: old 512-ray wall estimate':40s} {old:8.2f} ms")
    print(f"all checks / render = {full / rt:.2f}; old wall estimate / all checks = "
          f"{old / full:.1f}x")


if __name__ == "__main__":
    main()
