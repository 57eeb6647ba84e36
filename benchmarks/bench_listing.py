"""Benchmark ``gielis measures``: the listing from the cache against building it afresh.

The baseline is what every listing did before the cache: import every measure module
(numpy, SciPy, trimesh, OpenCV) and read the registry. Each command is a fresh
interpreter (``python -m gielis.cli``), as a user runs it; ``gielis --help`` is the
reference the cached listing should match.

Usage::

    .venv/bin/python benchmarks/bench_listing.py            # best of 5
    .venv/bin/python benchmarks/bench_listing.py --quick    # best of 1

Prints the best wall time of each command, the ratio cold / cached, and whether the cached
text equals the fresh one.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time


def _run(args: list[str], cache: str) -> tuple[float, str]:
    env = dict(os.environ, XDG_CACHE_HOME=cache)
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "gielis.cli", *args], env=env, check=True,
                         capture_output=True, text=True).stdout
    return time.perf_counter() - t0, out


def main() -> None:
    """Run the benchmark (see the module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="one repeat")
    repeat = 1 if ap.parse_args().quick else 5
    with tempfile.TemporaryDirectory() as warm:
        cold, text = [], None
        for _ in range(repeat):
            with tempfile.TemporaryDirectory() as empty:
                t, text = _run(["measures"], empty)
                cold.append(t)
        _run(["measures"], warm)
        cached = [_run(["measures"], warm) for _ in range(repeat)]
        helps = [_run(["--help"], warm)[0] for _ in range(repeat)]
    best = min(t for t, _ in cached)
    print(f"{platform.node()} {platform.machine()}, load {os.getloadavg()[0]:.1f}, "
          f"{time.strftime('%Y-%m-%d')}")
    print(f"gielis measures, built afresh   {min(cold):7.3f} s")
    print(f"gielis measures, from the cache {best:7.3f} s   ({min(cold) / best:.1f}x)")
    print(f"gielis --help                   {min(helps):7.3f} s")
    print(f"same text: {all(out == text for _, out in cached)}")


if __name__ == "__main__":
    main()
