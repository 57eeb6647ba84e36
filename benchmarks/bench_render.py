"""Rendering throughput: the fast path, two spawned workers, and pyrender as it comes.

Candidates per second at 42 views (icosphere-42), 128 px, silhouette + depth, for 8k-triangle
supershapes (resolution 64), plus the resident memory over many candidates. Meshes are built
before timing in every path: this measures rendering, not meshing.

Run ``python benchmarks/bench_render.py`` (about a minute and a half on 2 cores) or
``--quick`` for a short check. Record the output in benchmarks/RESULTS.md.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import time

import numpy as np

SIZE, VIEWS, RESOLUTION = 128, "icosphere-42", 64


def genomes(n: int = 8, seed: int = 0) -> list[dict[str, float]]:
    """The same varied genomes for every path: two presets and seeded random ones."""
    from gielis import InvalidShape, Supershape

    out = [dict(m1=6, n11=5, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10),
           dict(m1=4, n11=10, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10)]
    rng = np.random.default_rng(seed)
    while len(out) < n:
        g = dict(m1=float(rng.integers(1, 9)), n11=rng.uniform(1, 20), n12=rng.uniform(1, 20),
                 n13=rng.uniform(1, 20), m2=float(rng.integers(1, 9)), n21=rng.uniform(1, 20),
                 n22=rng.uniform(1, 20), n23=rng.uniform(1, 20))
        try:
            Supershape(**g).mesh(RESOLUTION)
        except InvalidShape:
            continue
        out.append(g)
    return out


def meshes(gs):
    from gielis import Supershape

    return [Supershape(**g).mesh(RESOLUTION) for g in gs]


def _number(vs) -> float:
    # Workers return numbers, not images (DESIGN.md: shipping depth stacks back costs 35-40 %).
    return float(vs.silhouette.mean() + vs.depth.mean())


# -- (a) fast path, one process ------------------------------------------------------------
def fast_path(ms, n: int) -> tuple[float, float]:
    """(candidates per wall-clock second, candidates per CPU second of this process)."""
    import gielis.render as render
    r = render.get_renderer(SIZE, VIEWS)
    for m in ms:
        r.render(m)  # warm-up: compile the program, fault in the buffers
    t, c = time.perf_counter(), time.process_time()
    for i in range(n):
        r.render(ms[i % len(ms)])
    return n / (time.perf_counter() - t), n / (time.process_time() - c)


# -- (b) two spawned workers -------------------------------------------------------------
_W: dict = {}


def _worker_init(gs, barrier):
    import gielis.render as render
    _W["meshes"] = meshes(gs)
    _W["renderer"] = render.get_renderer(SIZE, VIEWS)
    for m in _W["meshes"]:
        _W["renderer"].render(m)
    barrier.wait()  # no worker takes a task before all are ready


def _worker_task(i: int) -> tuple[float, float]:
    c = time.process_time()
    x = _number(_W["renderer"].render(_W["meshes"][i % len(_W["meshes"])]))
    return x, time.process_time() - c


def workers(gs, n: int, processes: int = 2) -> tuple[float, float]:
    """(candidates per wall-clock second, ``processes`` / mean CPU seconds per candidate)."""
    import gielis.render as render
    ctx = mp.get_context("spawn")  # a process that made an OSMesa context deadlocks a fork
    barrier = ctx.Barrier(processes + 1)
    with render.worker_environment(), ctx.Pool(processes, initializer=_worker_init,
                                               initargs=(gs, barrier)) as pool:
        barrier.wait()
        t = time.perf_counter()
        out = pool.map(_worker_task, range(n), chunksize=8)
        wall = n / (time.perf_counter() - t)
    return wall, processes * n / sum(cpu for _, cpu in out)


# -- (c) pyrender as it comes -------------------------------------------------------------
def _naive(gs, n: int, q) -> None:
    # A fresh interpreter that never imports `render`: no cache fix, llvmpipe's own threads.
    if os.environ.get("_BENCH_USER_LP") is None:
        os.environ.pop("LP_NUM_THREADS", None)
    os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    import pyrender

    from gielis.render.camera import look_at_poses
    from gielis.render.viewpoints import viewpoints

    ms = meshes(gs)
    poses = look_at_poses(viewpoints(VIEWS))

    def one(mesh):
        m = mesh.copy()
        m.apply_translation(-m.centroid)
        m.apply_scale(1 / np.linalg.norm(m.vertices, axis=1).max())
        r = pyrender.OffscreenRenderer(SIZE, SIZE)
        scene = pyrender.Scene()
        scene.add(pyrender.Mesh.from_trimesh(m))
        cam = scene.add(pyrender.OrthographicCamera(1.0, 1.0, znear=0.5, zfar=3.5))
        out = [r.render(scene, flags=pyrender.RenderFlags.DEPTH_ONLY)
               for _ in [scene.set_pose(cam, p) for p in poses]]
        r.delete()
        return out

    one(ms[0])
    t, c = time.perf_counter(), time.process_time()
    for i in range(n):
        one(ms[i % len(ms)])
    q.put((n / (time.perf_counter() - t), n / (time.process_time() - c)))


def naive(gs, n: int) -> tuple[float, float]:
    ctx = mp.get_context("spawn")
    q = ctx.Queue()
    p = ctx.Process(target=_naive, args=(gs, n, q))
    p.start()
    rate = q.get()
    p.join()
    return rate


# -- memory --------------------------------------------------------------------------------
def memory(ms, n: int, warmup: int = 50) -> tuple[float, float, float]:
    """(RSS after warm-up, peak RSS after it, growth) in MB over ``n`` candidates."""
    import psutil

    import gielis.render as render
    proc = psutil.Process()
    r = render.get_renderer(SIZE, VIEWS)
    for i in range(warmup):
        r.render(ms[i % len(ms)])
    base = peak = proc.memory_info().rss
    for i in range(n):
        r.render(ms[i % len(ms)])
        if i % 10 == 0:
            peak = max(peak, proc.memory_info().rss)
    peak = max(peak, proc.memory_info().rss)
    mb = 1 / 2**20
    return base * mb, peak * mb, (peak - base) * mb


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="4 supershapes, 4 candidates a path (2 for pyrender's), 10 for "
                    "memory (a check)")
    ap.add_argument("--candidates", type=int, help="candidates per timed path")
    ap.add_argument("--memory", type=int, help="candidates for the memory check (1000)")
    args = ap.parse_args(argv)
    n = args.candidates or (4 if args.quick else 300)
    n_naive = max(2 if args.quick else 5, n // 10)
    n_mem = args.memory or (10 if args.quick else 1000)
    warmup = 10 if args.quick else 50
    if "LP_NUM_THREADS" in os.environ:
        os.environ["_BENCH_USER_LP"] = "1"
    import gielis.render  # noqa: F401  (sets the platform before any OpenGL import)

    gs = genomes(4 if args.quick else 8)
    ms = meshes(gs)
    tris = sorted({len(m.faces) for m in ms})
    print(f"{len(gs)} supershapes, {tris} triangles, {VIEWS}, {SIZE} px, silhouette + depth")
    print(f"PYOPENGL_PLATFORM={os.environ['PYOPENGL_PLATFORM']} "
          f"LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS')} cpus={os.cpu_count()}")
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    print("path                          wall cand/s   cand per CPU-second")
    a, a_cpu = fast_path(ms, n)
    print(f"(a) fast path, one process  : {a:6.1f}        {a_cpu:6.1f}   ({n} candidates)")
    b, b_cpu = workers(gs, n * 2)
    print(f"(b) two spawned workers     : {b:6.1f}        {b_cpu:6.1f}   ({2 * n} candidates;"
          " CPU figure = 2 / CPU s per candidate)")
    c, c_cpu = naive(gs, n_naive)
    print(f"(c) pyrender as it comes    : {c:6.1f}        {c_cpu:6.1f}   ({n_naive} candidates)")
    print(f"ratios (wall): fast/naive {a / c:.1f}x, workers/naive {b / c:.1f}x, "
          f"workers/fast {b / a:.2f}x")
    print(f"ratios (CPU) : fast/naive {a_cpu / c_cpu:.1f}x, workers/naive {b_cpu / c_cpu:.1f}x")
    print(f"load average after timing: {os.getloadavg()[0]:.2f} (other work on the machine "
          "lowers the wall-clock figures; the CPU-second ones are steadier)")
    base, peak, growth = memory(ms, n_mem, warmup)
    print(f"memory over {n_mem} candidates after {warmup} warm-up: RSS {base:.1f} MB -> peak "
          f"{peak:.1f} MB, growth {growth:.2f} MB")
    ok = a >= 20 and b >= 38 and a / c >= 4 and growth < 5
    print("targets (>= 20, >= 38, >= 4x naive, growth < 5 MB):", "met" if ok else "NOT all met")
    return 0


if __name__ == "__main__":
    sys.exit(main())
