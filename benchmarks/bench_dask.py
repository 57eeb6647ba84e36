"""Dask backend: 1 -> 2 worker scaling, overhead against the local pool, bytes per evaluation.

The work is what `gielis evolve` sends: N random genomes of one range, each meshed,
rendered (the measures' views, 64 at 128 px) and scored with the default NSGA-II
objectives' measures in a worker; only numbers come back. Every figure comes from this
one process, alternating backends:

    python benchmarks/bench_dask.py [--genomes 120] [--rounds 2]
"""

from __future__ import annotations

import argparse
import pickle
import platform
import time

import numpy as np

from gielis.evolve.algorithms import ALGORITHMS
from gielis.evolve.evaluate import GenomeEvaluator, evaluate_task
from gielis.parallel import use_cluster
from gielis.shapes import space


def _run(genomes, sp, measures, workers, cluster=None, warm=4):
    with use_cluster(cluster), GenomeEvaluator(sp, measures, workers=workers) as ev:
        ev.evaluate(genomes[:warm])  # start the workers (and the cluster) outside the timing
        t0 = time.perf_counter()
        out = ev.evaluate(genomes[warm:])
        dt = time.perf_counter() - t0
    return dt, out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--genomes", type=int, default=120)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--quick", action="store_true",
                    help="6 genomes (2 to start the workers), one round, no dask-1")
    a = ap.parse_args()
    warm = 4  # genomes evaluated before the timing, to start the workers
    if a.quick:  # a check that it runs: seconds, not a figure to record
        a.genomes, a.rounds, warm = 6, 1, 2
    sp = space("0-60")
    rng = np.random.default_rng(7)
    measures = tuple(dict.fromkeys(ALGORITHMS["nsga2"].objectives))
    print(f"{platform.node()}: {a.genomes} genomes of 0-60, measures {', '.join(measures)}")
    backends = {"pool-2": (2, None), "dask-1": (2, "local:1"), "dask-2": (2, "local:2")}
    if a.quick:  # the baseline and the fast path; the scaling needs a third cluster
        del backends["dask-1"]
    rows: dict[str, list[float]] = {name: [] for name in backends}
    for r in range(a.rounds):
        genomes = [sp.sample(rng) for _ in range(a.genomes)]
        n = len(genomes) - warm
        for name, (workers, cluster) in backends.items():
            dt, out = _run(genomes, sp, measures, workers, cluster, warm)
            rows[name].append(n / dt)
            print(f"round {r + 1}: {name:<7} {n / dt:6.2f} evaluations/s ({dt:.1f} s)")
    med = {k: float(np.median(v)) for k, v in rows.items()}
    # what travels per evaluation: the genome out (in a batch of 16 with the task function),
    # one Evaluation dict back; the context (space, measures) goes once per map
    g = sp.sample(rng)
    out = pickle.dumps([{"genome": g, "valid": True, "reason": None,
                         "measures": {m: 0.5 for m in measures}, "reasons": {},
                         "seconds": 0.1}])
    batch = [sp.sample(rng) for _ in range(16)]
    sent = len(pickle.dumps((evaluate_task, batch))) / 16
    print("median: " + ", ".join(f"{k} {v:.2f}/s" for k, v in med.items()))
    scaling = (f"scaling dask 1 -> 2 workers: {med['dask-2'] / med['dask-1']:.2f}x; "
               if "dask-1" in med else "")
    print(f"{scaling}dask-2 against the local pool of 2: {med['dask-2'] / med['pool-2']:.2f} "
          f"(overhead {100 * (1 - med['dask-2'] / med['pool-2']):.0f} %)")
    print(f"bytes per evaluation: ~{sent:.0f} out (genome + share of the task), "
          f"~{len(out)} back (its numbers)")


if __name__ == "__main__":
    main()
