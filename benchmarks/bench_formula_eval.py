"""Formula-only evaluation: scored without the render mesh (fast path) or with it (baseline).

The papers' experiments evolve on formula measures alone (eq. 2, eq. 3, eq. 5, the MOEA's
symmetry and radius differential). Their genomes need no mesh, only the same validity
verdict, which ``Supershape.check`` gives from the radii. Both paths score the same genomes
in this process, alternating rounds; the values are checked equal.

    python benchmarks/bench_formula_eval.py [--genomes 300] [--rounds 3]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np

from gielis.evolve import evaluate as ev
from gielis.shapes import space

MEASURES = ("formula_symmetry", "radius_differential")


def _round(genomes, sp, force_mesh: bool) -> tuple[float, list]:
    saved = ev._needs_mesh
    if force_mesh:
        ev._needs_mesh = lambda measures: True
    try:
        t0 = time.perf_counter()
        out = [ev.evaluate_genome(sp, g, MEASURES) for g in genomes]
        return time.perf_counter() - t0, out
    finally:
        ev._needs_mesh = saved


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--genomes", type=int, default=300)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--range", default="0-60")
    ap.add_argument("--quick", action="store_true", help="20 genomes, one round")
    args = ap.parse_args()
    if args.quick:
        args.genomes, args.rounds = 20, 1
    sp = space(args.range)
    rng = np.random.default_rng(1)
    genomes = [sp.sample(rng) for _ in range(args.genomes)]
    _round(genomes[:5], sp, False)  # imports and caches outside the timing
    fast, base = [], []
    for _ in range(args.rounds):
        tf, a = _round(genomes, sp, False)
        tb, b = _round(genomes, sp, True)
        assert [(e.valid, e.measures) for e in a] == [(e.valid, e.measures) for e in b]
        fast.append(tf / len(genomes) * 1e3)
        base.append(tb / len(genomes) * 1e3)
    mf, mb = statistics.median(fast), statistics.median(base)
    print(f"{platform.node()} {time.strftime('%Y-%m-%d %H:%M')} load {os.getloadavg()[0]:.1f}: "
          f"{args.genomes} genomes of {args.range}, measures {', '.join(MEASURES)}")
    print(f"without the mesh {mf:.2f} ms/genome, with it {mb:.2f} ms/genome "
          f"(medians of {args.rounds} rounds); ratio {mb / mf:.2f}x; values equal")


if __name__ == "__main__":
    main()
