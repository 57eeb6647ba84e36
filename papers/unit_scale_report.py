"""The unit-scale sweep's report, a pure function of its ``results.json`` (plus pictures).

:func:`report_text` turns the committed results into the report's Markdown, so a test can
rebuild every table from the committed file and compare; :func:`write_report` also draws a
picture of each final shape of eq. 5 (kept if it exists).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from gielis.shapes.atomic import atomic_write

from . import report as rep
from .paper001 import TABLES
from .stats import is_sphere, t_ci
from .unit_scale import EXP1_RANGE, f_from_facts, reproduces

__all__ = ["report_text", "write_report", "summary"]

PICTURES = "pictures"


#: Every sphere looks the same: one picture serves them all.
SPHERE_PICTURE = f"{PICTURES}/sphere.png"


def _picture_name(k: float, hi: int, seed: int, genome: dict | None = None) -> str:
    if genome is not None and is_sphere(genome):
        return SPHERE_PICTURE
    return f"{PICTURES}/k{k:g}-0-{hi}-seed{seed}.png"


def _percentile_stats(rnd: list, tables: list[dict], k: float, best_of: int) -> dict:
    a = np.asarray(rnd, dtype=object)
    ok = np.array([r[0] is not None for r in rnd])
    vol = np.array([r[0] for r in a[ok]], float)
    sd = np.array([r[1] for r in a[ok]], float)
    msum = np.array([r[2] for r in a[ok]], float)
    dn = np.array([r[3] for r in a[ok]], float)
    v = f_from_facts(vol, sd, msum, dn, k)
    v = v[np.isfinite(v)]
    t = np.array([float(f_from_facts(r["vol"], r["sd"], r["genome"]["m1"] + r["genome"]["m2"],
                                     abs(r["genome"]["n22"] - r["genome"]["n23"]), k))
                  for r in tables])
    rng = np.random.default_rng(7)
    bests = [v[rng.integers(0, len(v), best_of)].max() for _ in range(500)]
    med_best = float(np.median(bests))
    pct = [float((v < x).mean() * 100) for x in t]
    return {"percentiles": pct, "median_best": med_best,
            "below": int(sum(1 for x in t if x < med_best))}


def summary(results: dict) -> dict:
    """Every figure of the report, computed from ``results`` (the parsed results.json).

    Returns
    -------
    dict
        Per k: ``ranges`` (mean m1 + m2 with t-interval, spheres, runs), ``exp1``,
        ``percentiles``, ``reproduces``; and the tables' mean m1 + m2 per range.
    """
    s = results["settings"]
    runs = results["runs"]
    ranges = [int(h) for h in s["ranges"]]
    tables = {int(h): rows for h, rows in results["tables"].items()}
    tables_mean = {h: float(np.mean([r["genome"]["m1"] + r["genome"]["m2"] for r in tables[h]]))
                   for h in ranges}
    random_mean = {h: float(np.mean([r[2] for r in results["random"][str(h)]]))
                   for h in ranges}
    out = {"tables_mean": tables_mean, "random_mean": random_mean, "ks": {}}
    for k in s["ks"]:
        k = float(k)
        per = {}
        for h in ranges:
            rs = sorted((r for r in runs if r["k"] == k and r["equation"] == "eq5"
                         and r["range"] == h), key=lambda r: r["seed"])
            per[h] = {"m_sum": t_ci([r["m_sum"] for r in rs]),
                      "spheres": sum(is_sphere(r["genome"]) for r in rs),
                      "flat": sum(r["genome"]["n22"] == r["genome"]["n23"] for r in rs),
                      "runs": rs}
        exp1 = {}
        for eq in ("eq2", "eq3"):
            rs = sorted((r for r in runs if r["k"] == k and r["equation"] == eq),
                        key=lambda r: r["seed"])
            if not rs:
                continue
            upper = sum(r["genome"] is not None and r["genome"]["m1"] > EXP1_RANGE / 2
                        and r["genome"]["m2"] > EXP1_RANGE / 2 for r in rs)
            either = sum(r["genome"] is not None and max(r["genome"]["m1"], r["genome"]["m2"])
                         > EXP1_RANGE / 2 for r in rs)
            exp1[eq] = {"m_sum": t_ci([r["m_sum"] for r in rs if r["genome"] is not None]),
                        "upper": upper, "upper_either": either, "runs": rs,
                        "undefined": sum(r["genome"] is None for r in rs)}
        pct = {h: _percentile_stats(results["random"][str(h)], tables[h], k, s["best_of"])
               for h in ranges}
        rep_ok = reproduces({h: per[h]["m_sum"] for h in ranges}, tables_mean,
                            {h: per[h]["spheres"] for h in ranges},
                            {h: per[h]["flat"] for h in ranges})
        out["ks"][k] = {"ranges": per, "exp1": exp1, "percentiles": pct, "reproduces": rep_ok}
    return out


def _ci(c, digits=3) -> str:
    return rep.ci_text(c, digits)


def report_text(results: dict) -> str:
    """Return the report's Markdown, from the parsed ``results.json`` alone.

    Parameters
    ----------
    results : dict
        What :func:`gielis.papers.unit_scale.run_unit_scale` writes to ``results.json``.
    """
    s = results["settings"]
    sm = summary(results)
    ranges = [int(h) for h in s["ranges"]]
    n_runs = len(results["runs"])
    secs = sum(r["seconds"] for r in results["runs"])
    versions = sorted({r["code_version"] for r in results["runs"]})
    lines = [
        "# Paper 001's units, swept: coordinates × k before V̄ is taken",
        "",
        "Eq. 5 as printed, with the shape's coordinates multiplied by k before the volume and "
        "the spreads are taken: F_k = ((200000 − k³·V̄) + k·(σx + σy + σz))·|n22 − n23| / "
        "(m1 + m2 + 1), V̄ and σ in genome units from the formula (`gielis.aesthetics.formula."
        "dividend(..., scale=k)`; k = 1 is `fitness_eq5_p001`). A unit sphere has V̄ = 4.19, "
        "so 200000 is the volume of a sphere of radius 36.3 / k: at k ≈ 36 the volume term "
        "cancels the constant for a sphere, and above it D < 0 for every shape but thin ones.",
        "",
        f"(1 + {s['lam']}) EP (gielis's `ep` builder: the sampling, Gaussian mutation, "
        f"repair and survival of `gielis evolve --algorithm ep`; formula-only fitness), "
        f"{s['generations']} generations, seeds 1-{s['seeds']} per range and k (the same seed "
        f"starts from the same random genomes at every k). Exponents n ≥ 0.1 (n ∈ R⁺). "
        f"{n_runs} runs"
        + (f" (of {results['planned_runs']} planned: the sweep was stopped there, see "
           "the tables for which are missing)" if n_runs < results.get("planned_runs", n_runs)
           else "")
        + f", {secs:.0f} s of run time on a shared 2-core machine; code "
        f"{', '.join(versions)}. Every run's seed, settings, final genome and fitness are in "
        f"`results.json`, from which a test rebuilds this report "
        f"(tests/papers/test_results_recompute.py).",
        "",
        "Intervals: 95 % Student t-intervals of the mean over the seeds (with 5 seeds a "
        "percentile bootstrap would be about 0.63x as wide). A **sphere** here is m1 = m2 = 0 "
        "(with n > 0 each radius is 1 everywhere).",
        "",
        "## The EP's final m1 + m2 per range",
        "",
        "The paper's tables: mean m1 + m2 "
        + ", ".join(f"0-{h}: {sm['tables_mean'][h]:.1f}" for h in ranges)
        + "; none is a sphere and none has n22 = n23 (smallest |n22 − n23|: 0.8). Uniform "
        "random genomes of the ranges have mean m1 + m2 "
        + ", ".join(f"{sm['random_mean'][h]:.1f}" for h in ranges)
        + ". A k **reproduces the tables' pattern** when in every range the tables' mean lies "
        "in our interval and none of our runs ends at a sphere or with n22 = n23 (where "
        "D < 0 for every shape, F_k ≤ 0 and its maximum 0 is any genome with n22 = n23).",
        "",
    ]
    header = ["k"] + [f"0-{h}: mean m1 + m2 [95 % t]" for h in ranges] + [
        "spheres", "n22 = n23", "pattern"]
    rows = []
    for k, d in sm["ks"].items():
        sph = sum(d["ranges"][h]["spheres"] for h in ranges)
        flat = sum(d["ranges"][h]["flat"] for h in ranges)
        n = sum(len(d["ranges"][h]["runs"]) for h in ranges)
        rows.append([f"{k:g}"] + [_ci(d["ranges"][h]["m_sum"], 3) for h in ranges]
                    + [f"{sph}/{n}", f"{flat}/{n}",
                       "reproduced" if d["reproduces"] else "no"])
    lines += [rep.md_table(header, rows), ""]
    lines += ["## The tables' sets among random genomes, under F_k", "",
              f"{len(results['random'][str(ranges[0])])} random genomes per range (uniform over "
              "the range's grid, seeded); a set's percentile is the share of random genomes it "
              f"beats under F_k. \"below\": sets below the median best of {s['best_of']} random "
              "genomes, which an elitist EP's first generation alone reaches.", ""]
    header = ["k"] + [f"0-{h}: percentiles (below)" for h in ranges]
    rows = []
    for k, d in sm["ks"].items():
        rows.append([f"{k:g}"] + [", ".join(f"{p:.0f}" for p in d["percentiles"][h]["percentiles"])
                                  + f" ({d['percentiles'][h]['below']}/5)" for h in ranges])
    lines += [rep.md_table(header, rows), ""]
    if any(d["exp1"] for d in sm["ks"].values()):
        lines += ["## Paper 000 Experiment 1 at the same k", "",
                  f"EP on eq. 2 and eq. 3 (power, log10) in 0-{EXP1_RANGE}. Paper 000 §4.1: "
                  "\"the large majority of the best evolved objects had m1 and m2 values from "
                  "the upper region of the search range\". Upper region, read two ways: m1 "
                  f"and m2 both above {EXP1_RANGE // 2} (\"m1 and m2 values\" both), or either "
                  f"above {EXP1_RANGE // 2}. \"undefined\": eq. 3 needs D > 0 and no genome the "
                  "run tried had one (the EP then has no best).", ""]
        header = ["k", "equation", "final (m1, m2) per seed", "mean m1 + m2 [95 % t]",
                  "upper region (both)", "upper region (either)"]
        rows = []
        for k, d in sm["ks"].items():
            for eq, e in d["exp1"].items():
                rows.append([f"{k:g}", eq, ", ".join(
                    f"({r['genome']['m1']}, {r['genome']['m2']})" if r["genome"] else
                    "undefined" for r in e["runs"]),
                             _ci(e["m_sum"], 3), f"{e['upper']}/{len(e['runs'])}",
                             f"{e['upper_either']}/{len(e['runs'])}"])
        lines += [rep.md_table(header, rows), ""]
    lines += ["## Conclusions", ""] + _conclusions(sm, ranges) + [""]
    lines += ["## The final shapes per k", "",
              "One lit view of each run's final genome (eq. 5); rows are ranges, columns seeds.",
              ""]
    for k, d in sm["ks"].items():
        lines += [f"### k = {k:g}", ""]
        header = ["range"] + [f"seed {i}" for i in range(1, s["seeds"] + 1)]
        rows = []
        for h in ranges:
            cells = [f"0-{h} (Table {TABLES.get(h, '?')})"]
            for r in d["ranges"][h]["runs"]:
                cells.append(f'<img src="{_picture_name(k, h, r["seed"], r["genome"])}" '
                             'width="96"><br>'
                             f"{rep.genome_text(r['genome'])}")
            rows.append(cells)
        lines += [rep.md_table(header, rows), ""]
    return "\n".join(lines)


def _conclusions(sm: dict, ranges: list[int]) -> list[str]:
    ks = list(sm["ks"])
    repro = [k for k in ks if sm["ks"][k]["reproduces"]]
    all_sph = [k for k in ks if all(sm["ks"][k]["ranges"][h]["spheres"]
                                    == len(sm["ks"][k]["ranges"][h]["runs"]) for h in ranges)]
    none_sph = [k for k in ks if not any(sm["ks"][k]["ranges"][h]["spheres"] for h in ranges)]
    below = {k: sum(sm["ks"][k]["percentiles"][h]["below"] for h in ranges) for k in ks}
    total = 5 * len(ranges)
    out = ["1. **Which k reproduces the tables' pattern:** "
           + (", ".join(f"{k:g}" for k in repro) if repro else "none of "
              + ", ".join(f"{k:g}" for k in ks)) + "."]
    counts = [f"{sum(sm['ks'][k]['ranges'][h]['spheres'] for h in ranges)} of "
              f"{sum(len(sm['ks'][k]['ranges'][h]['runs']) for h in ranges)} eq5 runs end at a "
              f"sphere at k = {k:g}" for k in ks]
    out.append("2. " + "; ".join(counts) + " (all at k = "
               + (", ".join(f"{k:g}" for k in all_sph) or "none")
               + "; none at k = " + (", ".join(f"{k:g}" for k in none_sph) or "none") + ").")
    out.append("3. Table sets below the median best of a random first generation: "
               + ", ".join(f"k = {k:g}: {below[k]}/{total}" for k in ks) + ".")
    up = []
    for k in ks:
        e = sm["ks"][k]["exp1"]
        if e:
            up.append(f"k = {k:g}: " + ", ".join(
                f"{eq} {v['upper']}/{len(v['runs'])} ({v['upper_either']}/{len(v['runs'])})"
                for eq, v in e.items()))
    if up:
        out.append("4. Paper 000 Experiment 1 runs ending in the upper region, m1 and m2 both "
                   "above the middle (either above it): " + "; ".join(up) + ".")
    return out


def write_report(out: Path, results: dict, *, say=None) -> Path:
    """Draw the missing pictures and write ``report.md`` from ``results``.

    Parameters
    ----------
    out : path
        The experiment folder.
    results : dict
        The parsed ``results.json``.
    say : callable(str), optional
        Progress lines.
    """
    out = Path(out)
    for r in results["runs"]:
        if r["equation"] == "eq5":
            rep.picture(r["genome"], out / _picture_name(r["k"], r["range"], r["seed"],
                                                         r["genome"]), size=128)
    path = out / "report.md"
    atomic_write(path, report_text(results))
    return path
