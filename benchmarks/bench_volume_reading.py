"""What the two readings of the volume term V̄ do to a short EP run (paper 001 eq. 5).

Run: ``.venv/bin/python benchmarks/bench_volume_reading.py`` (``--pop 30 --generations 5
--seeds 1,2,3 --range 0-20``). For each seed it runs the (1 + λ) EP twice, on
``fitness_eq5_p001`` (V̄ and σ in the genome's units, the default) and on
``fitness_eq5_p001_print`` (the shape scaled to a 60 mm print, V̄ in mm³), and prints each
run's best genome with the size facts that tell the readings apart: its volume at 60 mm
(how much of its 60 mm box it fills), its share of the dividend and whether the two
readings agree on the winner.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from datetime import date

for _k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OPENCV_FOR_THREADS_NUM"):
    os.environ.setdefault(_k, "1")

import gielis.aesthetics.formula as formula  # noqa: E402
from gielis.evolve import RunConfig, run_evolution  # noqa: E402

READINGS = ("fitness_eq5_p001", "fitness_eq5_p001_print")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pop", type=int, default=30)
    ap.add_argument("--generations", type=int, default=5)
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--range", default="0-20")
    ap.add_argument("--quick", action="store_true", help="pop 6 x 2 generations, one seed")
    args = ap.parse_args()
    if args.quick:
        args.pop, args.generations, args.seeds = 6, 2, "1"
    print(f"bench_volume_reading {date.today()}: ep, range {args.range}, lambda {args.pop}, "
          f"{args.generations} generations")
    print(f"{'seed':>4} {'objective':<24} {'best F':>11} {'V̄ genome':>9} {'V̄ @60mm':>9} "
          f"{'F other':>11}  genome")
    for seed in (int(s) for s in args.seeds.split(",")):
        for obj in READINGS:
            cfg = RunConfig(algorithm="ep", objectives=(obj,), range=args.range,
                            pop=args.pop, generations=args.generations, seed=seed, workers=1)
            with tempfile.TemporaryDirectory() as tmp:
                t = time.perf_counter()
                res = run_evolution(cfg, tmp, export=False)
                secs = time.perf_counter() - t
            g = res.front[0]["genome"]
            vol = 200000 + sum(formula._formula_facts(
                tuple(float(g[k]) for k in formula.GENES) + (1.0,) * 4)[1]) - formula.dividend(
                None, g)
            d60 = formula.dividend(None, g, units="print")
            vol60 = 200000 - d60 + sum(formula._formula_facts(
                tuple(float(g[k]) for k in formula.GENES) + (1.0,) * 4)[1]) * 60 / \
                formula._formula_facts(tuple(float(g[k]) for k in formula.GENES)
                                       + (1.0,) * 4)[2]
            other = READINGS[1 - READINGS.index(obj)]
            f_other = formula.fitness_eq5_p001(None, g, units="genome" if obj.endswith(
                "print") else "print")
            f = res.front[0]["measures"][obj]
            gs = ",".join(f"{k}={v:g}" for k, v in g.items())
            print(f"{seed:>4} {obj:<24} {f:>11.5g} {vol:>9.3g} {vol60:>9.4g} {f_other:>11.5g}"
                  f"  {gs}  ({secs:.0f} s; 'F other' = {other})", flush=True)


if __name__ == "__main__":
    main()
