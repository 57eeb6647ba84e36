"""Interactive evolution: the wait for the next generation, and how well the taste learns.

1. **Wait.** Through the real server: every shape rated over HTTP, the turntables left
   to finish (a person takes longer than that to rate), then the time from POST
   ``api/next`` until the new state is back *and* every new picture has been fetched:
   the page is ready. Median over generations, for 9 shapes (target < 3 s on the 2-core
   machine) and 25, with 2 spawned workers (the fast path) and with the pictures made in
   the session's own process (the baseline), same seeds, same process.
2. **Taste.** A measure plays the person (``--rater``): ``faces`` (U + V, the paper's
   finding about its raters; not among the model's features, so it must be learned from
   the others) and ``view_complexity`` (one of the features). After 30, 60 and 90 ratings:
   the cross-validated Spearman rho the page shows, and the honest one: rho between the
   model's predictions for the *next* generation, made before its ratings, and those
   ratings.
3. **Assist.** The same runs with ``--assist``: how many ratings the person was asked
   for, and the result: the best and mean true measure value of the last generation and
   of all shapes rated.

Run: ``.venv/bin/python benchmarks/bench_interactive.py [--quick]`` (``--quick``: a check
that it runs, in seconds: the wait for pop 2, one generation, one turntable looked at; the
taste of one rater with ``--assist`` (assisted from 8 ratings on), pop 4 over 4
generations in the session's own process)
"""

from __future__ import annotations

import argparse
import http.client
import json
import math
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import psutil
from scipy.stats import spearmanr

from gielis.interactive import Session, SessionConfig
from gielis.interactive.server import RatingServer


def _call(port, method, path, doc=None):
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=600)
    body = None if doc is None else json.dumps(doc).encode()
    c.request(method, path, body, {"Content-Type": "application/json"} if body else {})
    r = c.getresponse()
    data = r.read()
    c.close()
    if r.status != 200:
        raise RuntimeError(f"{path}: {r.status} {data[:200]!r}")
    return json.loads(data) if r.getheader("Content-Type") == "application/json" else data


def _cpu() -> float:
    """CPU seconds of this process and its worker processes so far."""
    me = psutil.Process()
    total = sum(me.cpu_times()[:2])
    for c in me.children(recursive=True):
        try:
            total += sum(c.cpu_times()[:2])
        except psutil.NoSuchProcess:
            pass
    return total


def wait_times(pop: int, workers: int, generations: int, seed: int,
               turntables: int | None = None) -> list[tuple]:
    """(wall, CPU) seconds from 'next generation' to the page ready, per generation.

    The person looks at the first ``turntables`` turntables (None: all) before "next".
    """
    with tempfile.TemporaryDirectory() as tmp:
        srv = RatingServer(Path(tmp) / "run", SessionConfig(pop=pop, generations=generations
                                                            + 1, seed=seed),
                           workers=workers).start()
        base = f"/{srv.token}/"
        out = []
        try:
            state = _call(srv.port, "GET", base + "api/state")
            for _ in range(generations):
                for s in state["shapes"]:
                    if s["valid"]:
                        _call(srv.port, "POST", base + "api/rate",
                              {"generation": state["generation"], "shape": s["idx"],
                               "rating": 1 + (s["idx"] * 7) % 10})
                # the person looks at the turntables meanwhile
                for s in [s for s in state["shapes"] if s["valid"]][:turntables]:
                    if workers > 1:
                        _call(srv.port, "GET", base + s["turntable"])
                c0, t0 = _cpu(), time.perf_counter()
                state = _call(srv.port, "POST", base + "api/next",
                              {"generation": state["generation"]})
                for s in state["shapes"]:
                    if s["valid"]:
                        _call(srv.port, "GET", base + s["thumb"])
                out.append((time.perf_counter() - t0, _cpu() - c0))
        finally:
            srv.stop()
    return out


def taste_run(rater: str, assist: bool, seed: int, pop: int, generations: int,
              workers: int = 2, assist_min: int | None = None) -> dict:
    """One simulated session; the taste's figures after each generation."""
    with tempfile.TemporaryDirectory() as tmp:
        more = {} if assist_min is None else {"assist_min": assist_min}
        cfg = SessionConfig(pop=pop, generations=generations, seed=seed, rater=rater,
                            assist=assist, **more)
        s = Session(Path(tmp) / "run", cfg, workers=workers, gallery=False)
        rows, truth = [], []
        try:
            while not s.finished:
                valid = [i for i, sh in enumerate(s.shapes) if sh["valid"]]
                true = s.rater.rate([s.shapes[i]["measures"] for i in valid])
                vals = [s.rater.value(s.shapes[i]["measures"]) for i in valid]
                truth.append(vals)
                pred = s.predictions()
                ahead = math.nan
                if len(pred) == len(valid) and np.ptp(true) > 0:
                    ahead = float(spearmanr([pred[i] for i in valid], true).statistic)
                model = [(i, r) for i, (r, src) in s.current_ratings().items() if src == "model"]
                model_err = [abs(r - true[valid.index(i)]) for i, r in model]
                s.rate_with_rater()
                s.advance()
                rows.append({"n": s.taste.n, "cv": s.taste.spearman, "ahead": ahead,
                             "asked": s.asked(), "model_rated": len(model),
                             "model_err": float(np.mean(model_err)) if model_err else None})
        finally:
            s.close()
    allv = [v for g in truth for v in g if math.isfinite(v)]
    last = [v for v in truth[-1] if math.isfinite(v)]
    return {"rows": rows, "asked": rows[-1]["asked"], "best": max(allv),
            "last_mean": float(np.mean(last)), "last_best": max(last)}


def _fmt(x) -> str:
    return "  -  " if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:5.2f}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true",
                    help="a check that it runs: the smallest sessions (see the docstring)")
    ap.add_argument("--part", choices=("all", "wait", "taste"), default="all")
    args = ap.parse_args()
    print(f"# bench_interactive  {time.strftime('%Y-%m-%d %H:%M')}  {platform.node()}  "
          f"{platform.processor() or platform.machine()}")
    gens = 1 if args.quick else 4
    pops = (2,) if args.quick else (9, 25)
    looked_at = 1 if args.quick else None  # turntables looked at before "next"
    if args.part in ("all", "wait"):
        print("\n## wait: 'next generation' -> page ready (new state + every picture fetched)")
        print("CPU = CPU seconds of the server and its workers in that time; on an idle 2-core "
              "machine the wait is about CPU / 2 with workers, CPU without")
        for pop in pops:
            fast = wait_times(pop, 2, gens, seed=1, turntables=looked_at)
            base = wait_times(pop, 1, gens, seed=1, turntables=looked_at)
            mf, mb = (statistics.median(w for w, _ in x) for x in (fast, base))
            cf, cb = (statistics.median(c for _, c in x) for x in (fast, base))
            load = os.getloadavg()[0]
            print(f"pop {pop:>2} (load average {load:4.1f}): 2 workers median {mf:5.2f} s "
                  f"(CPU {cf:5.2f} s), in-process median {mb:5.2f} s (CPU {cb:5.2f} s); "
                  f"ratio {mb / mf:4.2f}x")
    if args.part == "wait":
        return

    pop, generations, seeds, raters = 10, 10, (1, 2, 3), ("faces", "view_complexity")
    marks = (2, 5, 8)  # the rows after 30, 60, 90 ratings (without --assist)
    workers, assist_min, assists = 2, None, (False, True)
    if args.quick:  # in the session's process: no pool to start, no turntables drawn
        pop, generations, seeds, raters, marks = 4, 4, (1,), ("view_complexity",), (1, 2)
        workers, assist_min, assists = 1, 8, (True,)
    print(f"\n## taste: a measure as the person, pop {pop}, {generations} generations, "
          f"seeds {seeds}")
    for rater in raters:
        for assist in assists:
            runs = [taste_run(rater, assist, sd, pop, generations, workers, assist_min)
                    for sd in seeds]
            print(f"\nrater {rater}{'  --assist' if assist else ''}")
            print("ratings  cv_rho  ahead_rho  asked  model-rated (mean |error|)")
            for g in marks:
                r = [run["rows"][g] for run in runs]
                cv = np.nanmean([x["cv"] for x in r])
                # predictions for the next generation, made from these ratings
                nxt = [run["rows"][g + 1]["ahead"] for run in runs]
                ahead = np.nanmean(nxt) if any(math.isfinite(x) for x in nxt) else math.nan
                errs = [x["model_err"] for x in r if x["model_err"] is not None]
                print(f"{np.mean([x['n'] for x in r]):7.0f}  {_fmt(cv)}   {_fmt(ahead)}     "
                      f"{np.mean([x['asked'] for x in r]):5.0f}  "
                      f"{sum(x['model_rated'] for x in r) / len(r):4.1f} "
                      f"({_fmt(np.mean(errs) if errs else None)})")
            print(f"result: asked {np.mean([x['asked'] for x in runs]):.0f} ratings; best "
                  f"value found {np.mean([x['best'] for x in runs]):.3g}; last generation "
                  f"mean {np.mean([x['last_mean'] for x in runs]):.3g}, best "
                  f"{np.mean([x['last_best'] for x in runs]):.3g}")


if __name__ == "__main__":
    main()
