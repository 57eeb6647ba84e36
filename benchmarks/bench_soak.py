"""Soak: a long ``gielis evolve`` run keeps its memory flat, and a ``kill -9`` in its export
phase followed by ``--resume`` finishes the export with the same files.

1. A child process runs NSGA-II (2 spawned workers, the store, a checkpoint per
   generation) for ``--evaluations`` evaluations and reports, every ``--every``
   evaluations, the resident memory (RSS) of itself and of its workers.
2. When the run reaches its export phase (the final set's pictures, STL and 3MF files in
   ``best/``), the child is killed with SIGKILL after the first shapes are written.
3. ``--resume`` in a fresh child finishes the run.
4. The final set is exported again, undisturbed, into another folder (the baseline), and
   every file of ``best/`` (and the final set in ``summary.json``) is compared byte for
   byte.

The run is cheaper per evaluation than the defaults (a 32 x 32 grid, 16 views at 64 px):
the soak is about memory and lifecycle over many evaluations, not about the measures.

Run: ``.venv/bin/python benchmarks/bench_soak.py [--quick]`` (``--quick``: pop 8, 24
evaluations, RSS every 8: a check that it runs, kill and resume included).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import platform
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: The soak run (pop x (generations + 1) = evaluations asked for).
POP = 100
OBJECTIVES = ("view_complexity", "fitness_eq5_p001")
SETTINGS = dict(resolution=32, render_size=64, views="fibonacci-16", workers=2, seed=1)


def _rss_mb(pid: int) -> tuple[float, float]:
    """Return (RSS of ``pid``, summed RSS of its children), in MB."""
    import psutil

    p = psutil.Process(pid)
    kids = 0.0
    for c in p.children(recursive=True):
        try:
            kids += c.memory_info().rss
        except psutil.Error:
            pass
    return p.memory_info().rss / 1e6, kids / 1e6


def _child(run_dir: str, pop: int, generations: int, every: int, log: str,
           resume: bool) -> None:
    """Run (or resume) the soak run, appending one JSON line per RSS sample to ``log``."""
    from gielis.evolve import RunConfig, run_evolution
    from gielis.evolve.callback import Callback

    class Sampler(Callback):
        def __init__(self):
            self.next = every

        def notify(self, run) -> None:
            n = run.store.count()
            if n >= self.next:
                me, kids = _rss_mb(os.getpid())
                with open(log, "a") as f:
                    f.write(json.dumps({"evaluations": n, "parent_mb": me,
                                        "workers_mb": kids, "t": time.time()}) + "\n")
                while self.next <= n:
                    self.next += every

    cfg = RunConfig(algorithm="nsga2", pop=pop, generations=generations,
                    objectives=OBJECTIVES, **SETTINGS)
    run_evolution(None if resume else cfg, run_dir, resume=resume,
                  progress=lambda s: print(s, flush=True), callbacks=(Sampler(),),
                  best_files=4)


def _spawn(args: list[str]) -> subprocess.Popen:
    # -X faulthandler: a child that dies of a signal (a --resume once exited -11 after its
    # export, not reproduced since) prints every thread's Python stack into its output
    return subprocess.Popen([sys.executable, "-X", "faulthandler", __file__, "--child", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            bufsize=1)


def _hashes(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.iterdir()) if p.is_file()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="pop 8, 24 evaluations, RSS every 8")
    ap.add_argument("--evaluations", type=int, default=5000)
    ap.add_argument("--every", type=int, default=500)
    ap.add_argument("--pop", type=int, default=POP)
    ap.add_argument("--child", nargs=6,
                    metavar=("RUN", "POP", "GENS", "EVERY", "LOG", "RESUME"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        run_dir, pop, gens, every, log, resume = args.child
        _child(run_dir, int(pop), int(gens), int(every), log, resume == "1")
        return 0
    if args.quick:
        args.pop, args.evaluations, args.every = 8, 24, 8
    pop = args.pop
    generations = max(1, args.evaluations // pop - 1)
    print(f"# bench_soak  {platform.node()}  {os.cpu_count()} cores  "
          f"{time.strftime('%Y-%m-%d %H:%M')}  load {os.getloadavg()[0]:.1f}  "
          f"{pop * (generations + 1)} evaluations asked (pop {pop}), {SETTINGS}")
    with tempfile.TemporaryDirectory() as tmp:
        run_dir, log = Path(tmp) / "run", Path(tmp) / "rss.jsonl"
        t0 = time.perf_counter()
        child = _spawn([str(run_dir), str(pop), str(generations), str(args.every), str(log),
                        "0"])
        killed_at = None
        for line in child.stdout:
            if "exported" in line and killed_at is None:  # the first shapes are written
                child.send_signal(signal.SIGKILL)
                killed_at = line.strip()
        child.wait()
        t_run = time.perf_counter() - t0
        if killed_at is None:
            print(f"FAIL: the run ended (exit {child.returncode}) before its export phase")
            return 1
        written = sorted(p.name for p in (run_dir / "best").iterdir())
        print(f"killed (SIGKILL) during the export at '{killed_at}', after {t_run:.0f} s; "
              f"best/ then held {len(written)} files; summary.json: "
              f"{(run_dir / 'summary.json').exists()}")
        t0 = time.perf_counter()
        child = _spawn([str(run_dir), str(pop), str(generations), str(args.every), str(log),
                        "1"])
        out, _ = child.communicate()
        t_resume = time.perf_counter() - t0
        if child.returncode != 0:
            print(f"FAIL: --resume exited {child.returncode}:\n{out}")
            return 1
        from gielis.shapes.jsonfile import read_json

        summary = read_json(run_dir / "summary.json")
        asked = pop * (generations + 1)
        print(f"--resume finished the run in {t_resume:.0f} s: {summary['evaluations']} "
              f"evaluations stored ({asked} asked), final set of {len(summary['front'])}")
        if summary["evaluations"] != asked:
            print("FAIL: the resumed run did not end where the killed one would have")
            return 1

        # The baseline: the same final set exported by a process that was never killed.
        from gielis.evolve.export import export_front
        from gielis.shapes.spaces import space

        ref = Path(tmp) / "ref"
        export_front(ref, space("0-60"), summary["front"], files=4,
                     resolution=SETTINGS["resolution"])  # as the run's finish() does
        got, want = _hashes(run_dir / "best"), _hashes(ref / "best")
        same = got == want
        print(f"best/ after the kill and --resume: {len(got)} files, "
              + ("byte-identical to an undisturbed export" if same else
                 f"DIFFERENT from an undisturbed export: "
                 f"{sorted(k for k in set(got) | set(want) if got.get(k) != want.get(k))}"))

        samples = [json.loads(s) for s in log.read_text().splitlines()]
        print("\nevaluations  parent RSS MB  workers RSS MB")
        for s in samples:
            print(f"{s['evaluations']:11d}  {s['parent_mb']:13.1f}  {s['workers_mb']:14.1f}")
        first = samples[min(1, len(samples) - 1)]  # after the first sample's warm-up
        last = samples[-1]
        print(f"growth from {first['evaluations']} to {last['evaluations']} evaluations: "
              f"parent {last['parent_mb'] - first['parent_mb']:+.1f} MB, workers "
              f"{last['workers_mb'] - first['workers_mb']:+.1f} MB "
              f"(the resumed process's samples follow a fresh start)")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
