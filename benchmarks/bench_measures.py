"""Cost of the default measure set per candidate, given the measures' precomputed views.

Run: ``.venv/bin/python benchmarks/bench_measures.py`` (``--repeat N``). The views are
rendered once per shape beforehand; each timed call gets a fresh mesh (trimesh's cached
adjacency cold, as for a new candidate), its views and genome. Next to it, in the same
process, the baselines the measures replace: view complexity with a Python loop over the
view pairs (2016 for 64 views), and scikit-image SSIM over all pairs.
Like the workers, it runs with one BLAS and one OpenCV thread (the environment overrides).
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from datetime import date

# Measured as the evolution and scoring workers run the measures: one BLAS, OpenMP and
# OpenCV thread each (render.WORKER_ENV). Set before numpy and cv2 load, the only time it
# takes effect; a value given in the environment wins.
for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OPENCV_FOR_THREADS_NUM"):
    os.environ.setdefault(_k, "1")

import numpy as np  # noqa: E402
import trimesh  # noqa: E402

import gielis.aesthetics as aesthetics  # noqa: E402
import gielis.render as render  # noqa: E402  (sets PYOPENGL_PLATFORM before OpenGL loads)
from gielis import Supershape  # noqa: E402
from gielis.aesthetics.complexity import view_descriptors  # noqa: E402
from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE  # noqa: E402

SHAPES = {
    "star": dict(m1=6, n11=5, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10),
    "cube": dict(m1=4, n11=10, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10),
    "heart": dict(m1=3, n11=1.5, n12=12, n13=3, m2=0, n21=3, n22=0, n23=0),
    "range20-run1": dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5),
    "range60-run4": dict(m1=7, n11=30.9, n12=27.0, n13=24.5, m2=6, n21=4.6, n22=24.5, n23=7.0),
}


def _fresh(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    return trimesh.Trimesh(mesh.vertices.copy(), mesh.faces.copy(), process=False)


def _best(fn, repeat: int) -> tuple[float, float]:
    """Median and minimum wall time of ``fn()`` in milliseconds."""
    return _timed(fn, repeat)[:2]


def _timed(fn, repeat: int) -> tuple[float, float, float]:
    """Median and minimum wall time and median CPU time of ``fn()``, milliseconds.

    On a shared machine the wall time includes waiting for a core; the process CPU time
    mostly does not (BLAS/OpenCV threads would add to it; with 2 cores they hardly run).
    """
    t, c = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        t.append((time.perf_counter() - t0) * 1e3)
        c.append((time.process_time() - c0) * 1e3)
    return float(np.median(t)), float(np.min(t)), float(np.median(c))


def _loop_complexity(views) -> float:
    d = view_descriptors(views).astype(np.float64)
    n = len(d)
    total = 0.0
    for i in range(n):
        for j in range(i + 1, n):
            total += float(np.sqrt(((d[i] - d[j]) ** 2).sum()))
    return total / (n * (n - 1) / 2)


def _centroid_axis_symmetry(mesh) -> float:
    """The axis symmetry before issue 18: face centroids, eigenvectors taken as they come."""
    from gielis.aesthetics.meshfacts import facts
    from gielis.aesthetics.symmetry import mirror_distance

    mf = facts(mesh)
    w, c = mf.area, mf.centers
    p = c - (w @ c) / w.sum()
    _, axes = np.linalg.eigh((p * w[:, None]).T @ p / w.sum())
    t = p @ axes
    return max(1.0 - mirror_distance(t[:, k], w, 1024) / (2.0 * float(w @ np.abs(t[:, k]))
                                                          / w.sum()) for k in range(3))


def _ssim_all_pairs(views, n: int | None = None) -> float:
    """1 - SSIM averaged over all pairs of the first ``n`` views (None: all)."""
    from skimage.metrics import structural_similarity

    s = views.silhouette[:n].astype(np.float64)
    n = len(s)
    return float(np.mean([1 - structural_similarity(s[i], s[j], data_range=1.0)
                          for i in range(n) for j in range(i + 1, n)]))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=30)
    ap.add_argument("--quick", action="store_true", help="2 repeats, SSIM over 16 views' pairs")
    args = ap.parse_args(argv)
    ssim_views = None  # all the views
    if args.quick:  # a check that it runs: seconds, not a figure to record
        args.repeat, ssim_views = 2, 16

    r = render.get_renderer(VIEW_SIZE, VIEW_SET)
    cases = []
    for name, g in SHAPES.items():
        mesh = Supershape(**g).mesh(64)
        cases.append((name, mesh, r.render(mesh, channels=("silhouette", "depth")), g))

    print(f"bench_measures: {date.today()}, {platform.node()}, {os.cpu_count()} CPUs, "
          f"{platform.processor() or platform.machine()}, Python {platform.python_version()}")
    print(f"{VIEW_SET} at {VIEW_SIZE} px precomputed; mesh 64x64 grid (8064 triangles); "
          f"median of {args.repeat}")
    print(f"default set: {', '.join(aesthetics.DEFAULT)}\n")

    totals, mins, cpus = [], [], []
    for name, mesh, vs, g in cases:
        med, lo, cpu = _timed(lambda m=mesh, v=vs, gg=g: aesthetics.score(
            _fresh(m), views=v, genome=gg), args.repeat)
        totals.append(med)
        mins.append(lo)
        cpus.append(cpu)
        print(f"  default set, {name:13s} {med:7.2f} ms wall median  (min {lo:.2f}, "
              f"CPU {cpu:.2f})")
    print(f"  default set, mean           {np.mean(totals):7.2f} ms wall median  "
          f"(min {np.mean(mins):.2f}, CPU {np.mean(cpus):.2f}) per candidate\n")

    name, mesh, vs, g = cases[0]
    print(f"per measure ({name}, fresh mesh each call):")
    for m in aesthetics.DEFAULT:
        med, _ = _best(lambda mm=m: aesthetics.score(_fresh(mesh), views=vs, genome=g,
                                                     measures=[mm]), args.repeat)
        print(f"  {m:20s} {med:7.2f} ms")
    for m in ("paper_fitness_power", "thinnest_wall"):
        med, _ = _best(lambda mm=m: aesthetics.score(_fresh(mesh), views=vs, genome=g,
                                                     measures=[mm]), max(3, args.repeat // 10))
        print(f"  {m:20s} {med:7.2f} ms  (opt-in)")

    print("\naxis_symmetry, exact surface (now) against face centroids (before), same process:")
    for name, mesh, _, _ in cases:
        now, _, now_cpu = _timed(lambda m=mesh: aesthetics.axis_symmetry(_fresh(m)),
                                 args.repeat)
        old, _, old_cpu = _timed(lambda m=mesh: _centroid_axis_symmetry(_fresh(m)),
                                 args.repeat)
        print(f"  {name:13s} {now:6.2f} ms against {old:6.2f} ms wall ({now / old:.1f}x); "
              f"CPU {now_cpu:.2f} against {old_cpu:.2f} ms ({now_cpu / old_cpu:.1f}x)")

    print("\nbaselines, same process:")
    med, _ = _best(lambda: aesthetics.view_complexity(vs), args.repeat)
    print(f"  view_complexity, matrix product      {med:8.2f} ms")
    med, _ = _best(lambda: _loop_complexity(vs), max(3, args.repeat // 10))
    print(f"  view_complexity, Python pair loop    {med:8.2f} ms")
    med, _ = _best(lambda: _ssim_all_pairs(vs, ssim_views), 1)
    n = len(vs.silhouette[:ssim_views])
    what = "all " if ssim_views is None else f"{n} views' "
    print(f"  {f'1 - SSIM over {what}{n * (n - 1) // 2} pairs (skimage)':38s} {med:7.0f} ms")


if __name__ == "__main__":
    main()
