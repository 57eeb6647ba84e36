"""Benchmark ``score_files`` on a folder of generated STL files against a plain serial loop.

The plain loop is what a user would write first: for each file load it, make a renderer,
render, score, close the renderer. ``score_files`` keeps one renderer per spawned worker
and ships only numbers back. Both run in the same process, on the same files, with the
same measures (the file default set) and printability report.

Usage::

    .venv/bin/python benchmarks/bench_score.py            # 200 files of ~20k triangles
    .venv/bin/python benchmarks/bench_score.py --quick    # 4 files of ~5k triangles

Prints files/s for each, the ratio, and the peak resident memory of this process plus its
children (psutil, sampled every 50 ms), with the memory at each quarter of the batch to
show whether it stays flat.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import threading
import time
from pathlib import Path

os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")

import psutil  # noqa: E402

import gielis  # noqa: E402


class MemorySampler:
    """Peak RSS of this process and all its descendants, sampled in a thread."""

    def __init__(self, every: float = 0.05):
        self.every, self.peak = every, 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    @staticmethod
    def now() -> int:
        me = psutil.Process()
        total = me.memory_info().rss
        for c in me.children(recursive=True):
            try:
                total += c.memory_info().rss
            except psutil.Error:  # a child that just exited
                pass
        return total

    def _run(self) -> None:
        while not self._stop.is_set():
            self.peak = max(self.peak, self.now())
            self._stop.wait(self.every)

    def __enter__(self) -> MemorySampler:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()


def cpu_seconds() -> float:
    """CPU time of this process and its finished children (the joined workers)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def make_files(folder: Path, n: int, resolution: int) -> list[Path]:
    """``n`` random 0-60 supershapes as binary STL (2·U·(U−1) triangles each)."""
    sp = gielis.space("0-60")
    paths, seed = [], 0
    while len(paths) < n:
        seed += 1
        try:
            mesh = sp.shape(sp.sample(seed)).mesh(resolution)
        except gielis.InvalidShape:  # a degenerate genome: draw another
            continue
        p = folder / f"shape{len(paths):04d}.stl"
        gielis.export_mesh(mesh, p)
        paths.append(p)
    return paths


def plain_loop(paths: list[Path], names: tuple[str, ...]) -> list[dict]:
    """Load, new renderer, render, score, close: one file at a time, in this process."""
    import gielis.aesthetics as aesthetics
    import gielis.render as render
    from gielis.aesthetics import POLICY_FILE
    from gielis.aesthetics.printability import printability
    from gielis.filescore.scorer import RENDER_SIZE, RENDER_VIEWS

    # a file prints at its own size, as score_files checks it (not at the 60 mm default)
    sized = {m: POLICY_FILE.print_options for m in names if m in ("print_checks", "thinnest_wall")}
    out = []
    for p in paths:
        mesh = gielis.load_mesh(p)
        r = render.Renderer(RENDER_SIZE, RENDER_VIEWS)  # the views score_files renders
        try:
            cull = bool(mesh.is_watertight and mesh.is_winding_consistent)
            views = r.render(mesh, channels=("silhouette", "depth"), cull=cull)
            s = dict(aesthetics.score(mesh, views=views, measures=list(names),
                                      options=sized or None))
        finally:
            r.close()
        printability(mesh, **POLICY_FILE.print_options)
        out.append(s)
    return out


def batch(paths: list[Path], names: tuple[str, ...], workers: int, marks: list[int]
          ) -> tuple[list, list[int]]:
    from gielis.filescore.batch import score_files

    recs, mem = [], []
    for rec in score_files(paths, names, workers=workers):
        recs.append(rec)
        if len(recs) in marks:
            mem.append(MemorySampler.now())
    return recs, mem


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="4 files of 4900 triangles instead of 200 of 19800 (a check)")
    ap.add_argument("--files", type=int, default=None, help="number of files (default 200)")
    ap.add_argument("--resolution", type=int, default=None,
                    help="supershape grid U = V (default 100: 19800 triangles; quick 50)")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    n = args.files or (4 if args.quick else 200)
    args.resolution = args.resolution or (50 if args.quick else 100)

    from gielis.filescore.batch import file_measures

    names = file_measures()
    with tempfile.TemporaryDirectory(prefix="bench_score_") as tmp:
        t = time.perf_counter()
        paths = make_files(Path(tmp), n, args.resolution)
        tri = len(gielis.load_mesh(paths[0]).faces)
        print(f"{n} STL files of {tri} triangles generated in {time.perf_counter() - t:.1f} s")
        print(f"measures: {', '.join(names)}")
        print(f"machine: {platform.machine()}, {os.cpu_count()} CPUs, "
              f"PYOPENGL_PLATFORM={os.environ['PYOPENGL_PLATFORM']}")

        load_before = os.getloadavg()[0]
        # The batch first, while this process is small: the plain loop's renderers grow it.
        marks = [max(1, round(n * q)) for q in (0.25, 0.5, 0.75, 1.0)]
        with MemorySampler() as mem_batch:
            t, c = time.perf_counter(), cpu_seconds()
            recs, at_marks = batch(paths, names, args.workers, marks)
            t_batch, c_batch = time.perf_counter() - t, cpu_seconds() - c
        t, c = time.perf_counter(), cpu_seconds()
        one, _ = batch(paths, names, 1, [])
        t_one, c_one = time.perf_counter() - t, cpu_seconds() - c
        with MemorySampler() as mem_plain:
            t, c = time.perf_counter(), cpu_seconds()
            plain = plain_loop(paths, names)
            t_plain, c_plain = time.perf_counter() - t, cpu_seconds() - c
        load_after = os.getloadavg()[0]

    failed = [r for r in recs if not r.ok]
    diffs = [(abs(a[k] - r.scores[k]), k, r.file) for a, r in zip(plain, recs, strict=True)
             for k in a if a[k] == a[k]]
    worst = max(diffs, default=(0.0, "-", "-"))
    per_file = sum(r.seconds for r in recs) / max(1, len(recs))
    mb = 1 / 2**20
    print(f"load average before {load_before:.2f}, after {load_after:.2f} (other users of the "
          "CPUs slow every figure)")
    print("mode              files/s  CPU s per file  wall s")
    print(f"plain loop      : {n / t_plain:7.2f}  {c_plain / n:14.3f}  {t_plain:6.1f}   peak "
          f"{mem_plain.peak * mb:.0f} MB")
    print(f"score_files x1  : {n / t_one:7.2f}  {c_one / n:14.3f}  {t_one:6.1f}   in-process")
    print(f"score_files x{args.workers}  : {n / t_batch:7.2f}  {c_batch / n:14.3f}  "
          f"{t_batch:6.1f}   peak {mem_batch.peak * mb:.0f} MB incl. workers")
    print(f"ratio x{args.workers} / plain: wall {t_plain / t_batch:.2f}x, "
          f"CPU per file {c_plain / c_batch:.2f}x; x1 / plain: wall {t_plain / t_one:.2f}x")
    print("memory at 25/50/75/100 % of the batch: "
          + ", ".join(f"{m * mb:.0f}" for m in at_marks) + " MB")
    print(f"mean time per file inside a worker: {per_file:.3f} s")
    print(f"failed files: {len(failed)}; largest score difference plain vs batch: "
          f"{worst[0]:.2e} ({worst[1]}, {Path(worst[2]).name})")


if __name__ == "__main__":
    main()
