"""Gallery build time, size and file count for a 500-shape run; 2 workers vs serial.

A synthetic run folder is written first (``config.json``, ``run.sqlite`` with 500 feasible
evaluations over 10 generations, ``summary.json`` with a 10-shape final set, no ``best/``
pictures), so every picture and download is made by the gallery itself. Its measures are
random numbers: this measures the gallery (meshing, rendering, exports, plots, pages),
not scoring. Each shape gets a page, a 256 px picture and a 3D-view mesh; the final set
gets 3MF downloads within the default budget; the default 30 get the four-view strip.

``--run DIR`` builds the gallery of a real run folder instead (``make demo``'s
``out/demo/run``: its pictures and 3MFs are reused from ``best/``), once, with 2 workers.

Size and file count are the folder's, with the bytes of each kind of file (the issue's
target: about 25 MB for a gallery of a 200-evaluation run). The figures of the demo run's
gallery before this code (``BEFORES``, measured with the old code on the same run) are
printed beside them: they cannot be re-measured once that code is gone.

Run ``python benchmarks/bench_gallery.py`` (about 3 minutes on 2 cores: the serial
baseline is the slow half), ``--quick`` (4 shapes, 1 turntable, both builds: a check that
it runs) or ``--run DIR``.
Record the output in benchmarks/RESULTS.md.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

#: The demo run's gallery (216 evaluations) with older code, measured on the same machine:
#: shapes shown, build seconds (2 workers), megabytes, files. 2026-12-15: an STL and a 3MF
#: for every shape and turntables; 2026-12-17: 24 3MFs (38.6 MB), full-colour pictures
#: (13.2 MB), view meshes that decimation left at up to 37 000 triangles (15.5 MB); that
#: build ran at load average 6-7 (176 CPU seconds).
BEFORES = {"2026-12-15": {"shapes": 209, "seconds": 30.4, "mb": 133.0, "files": 899},
           "2026-12-17": {"shapes": 213, "seconds": 258.5, "mb": 69.9, "files": 700}}
#: The kinds of file a gallery holds, by folder and name.
KINDS = (("3MF downloads", "files/*.3mf"), ("pictures", "img/*[!s].png"),
         ("four-view strips", "img/*-views.png"), ("3D-view meshes", "meshes/*.js"),
         ("pages", "**/*.html"), ("static (viewer, CSS, JS)", "static/**/*"))


class _Ev:
    def __init__(self, genome, measures):
        self.genome, self.measures, self.reasons = genome, measures, {}
        self.valid, self.reason, self.seconds = True, None, 0.1


def make_run(run_dir: Path, n: int, seed: int = 0) -> None:
    """A run folder with ``n`` distinct feasible random supershapes and made-up scores."""
    import gielis
    from gielis.evolve.store import RunStore

    space = gielis.space("0-20")
    rng = np.random.default_rng(seed)
    run_dir.mkdir(parents=True)
    objectives = ["view_complexity", "mirror_symmetry", "paper_fitness"]
    pop = max(1, n // 10)
    cfg = {"config": {"algorithm": "nsga2", "objectives": objectives, "genome": "supershape",
                      "range": "0-20", "pop": pop, "generations": 10, "seed": seed,
                      "resolution": 64}}
    (run_dir / "config.json").write_text(json.dumps(cfg))
    store = RunStore(run_dir / "run.sqlite")
    front, seen = [], set()
    while len(seen) < n:
        g = space.sample(rng)
        key = ",".join(f"{k}={float(v):.12g}" for k, v in g.items())
        if key in seen:
            continue
        try:
            space.shape(g).mesh(16)
        except gielis.GielisError:
            continue
        i = len(seen)
        seen.add(key)
        m = {"view_complexity": float(rng.uniform(0.1, 0.5)),
             "mirror_symmetry": float(rng.uniform(0.8, 1.0)),
             "paper_fitness": float(rng.uniform(1e3, 2e5))}
        store.add_evaluation(i // pop, i % pop, key, _Ev(g, m),
                             [-m[o] for o in objectives], False)
        if len(front) < 10:
            front.append({"genome": g, "measures": m, "objectives": m})
    store.commit()
    store.db.close()
    (run_dir / "summary.json").write_text(json.dumps(
        {"generations": 10, "evaluations": n, "invalid": 0, "front": front}))


def by_kind(out: Path) -> list[tuple[str, int, int]]:
    """``(kind, files, bytes)`` of each kind of file in a gallery folder."""
    rows = []
    for name, pattern in KINDS:
        files = [f for f in out.glob(pattern) if f.is_file()]
        rows.append((name, len(files), sum(f.stat().st_size for f in files)))
    return rows


def build(run_dir: Path, out: Path, workers: int, turntables: int) -> dict:
    from gielis.gallery import build_run_gallery

    if out.exists():
        shutil.rmtree(out)
    load = os.getloadavg()[0]
    cpu0 = _cpu_seconds()
    t0 = time.perf_counter()
    rep = build_run_gallery(run_dir, out, workers=workers, turntables=turntables,
                            progress=False)
    wall = time.perf_counter() - t0
    cpu = _cpu_seconds() - cpu0
    assert not rep["failed"], rep["failed"][:3]
    n_pages = len(list((out / "shapes").glob("*.html")))
    files = [f for f in out.rglob("*") if f.is_file()]
    mb = sum(f.stat().st_size for f in files) / 1e6
    return {"wall": wall, "n_pages": n_pages, "cpu": cpu, "load": load, "mb": mb,
            "files": len(files), "kinds": by_kind(out), **rep["seconds"]}


def _cpu_seconds() -> float:
    """User + system CPU seconds of this process and its finished children (the workers)."""
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(
        resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def _table(rows: list[tuple[str, dict]]) -> None:
    print(f"{'build':<20}{'total s':>9}{'read':>7}{'render':>8}{'plots':>7}"
          f"{'pages':>7}{'shape pages':>13}{'CPU s':>8}{'MB':>7}{'files':>7}"
          f"{'load before':>13}")
    for name, r in rows:
        print(f"{name:<20}{r['wall']:>9.1f}{r['read']:>7.2f}{r['render']:>8.1f}"
              f"{r['plots']:>7.2f}{r['pages']:>7.2f}{r['n_pages']:>13}{r['cpu']:>8.1f}"
              f"{r['mb']:>7.1f}{r['files']:>7}{r['load']:>13.2f}")
    for kind, n, size in rows[0][1]["kinds"]:
        print(f"  {kind:<26}{n:>6} files {size / 1e6:>7.2f} MB")
    for date, b in BEFORES.items():
        print(f"BEFORE ({date}, the demo run, {b['shapes']} shapes): {b['mb']:.1f} MB, "
              f"{b['files']} files, {b['seconds']:.0f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shapes", type=int, default=None, help="shapes (default 500; quick 4)")
    ap.add_argument("--turntables", type=int, default=30)
    ap.add_argument("--quick", action="store_true", help="4 shapes, 1 turntable")
    ap.add_argument("--run", metavar="DIR", help="the gallery of this run folder instead")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, no GPU (OSMesa); "
          f"{time.strftime('%Y-%m-%d')}")
    tmp = Path(tempfile.mkdtemp(prefix="bench-gallery-"))
    try:
        if args.run:
            _table([(f"{Path(args.run).name}, 2 workers",
                     build(Path(args.run), tmp / "g2", 2, args.turntables))])
            print(f"load average after: {os.getloadavg()[0]:.2f}")
            return
        n = args.shapes or (4 if args.quick else 500)
        turntables = min(args.turntables, 1) if args.quick else args.turntables
        t0 = time.perf_counter()
        make_run(tmp / "run", n)
        print(f"synthetic run of {n} shapes written in {time.perf_counter() - t0:.1f} s")
        rows = [("2 workers", build(tmp / "run", tmp / "g2", 2, turntables)),
                ("serial (1 process)", build(tmp / "run", tmp / "g1", 1, turntables))]
        _table(rows)
        r = rows[0][1]
        per = 200 / r["n_pages"]
        print(f"per 200 shapes: {r['mb'] * per:.1f} MB, {r['files'] * per:.0f} files "
              "(target about 25 MB)")
        if len(rows) == 2:
            print(f"serial / 2 workers = {rows[1][1]['wall'] / rows[0][1]['wall']:.2f}x")
        verdict = "under" if rows[0][1]["wall"] < 60 else "OVER"
        print(f"{n} shapes with 2 workers: {rows[0][1]['wall']:.1f} s, {verdict} a minute; "
              f"load average after: {os.getloadavg()[0]:.2f}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
