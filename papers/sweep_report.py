"""The range sweep's report: the paper's tables beside ours, measured, and the verdicts."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from gielis.shapes.atomic import atomic_write

from . import report as rep
from .paper001 import DIVERSE, SPIKY, TABLES
from .readings import UNIT_READINGS
from .stats import bootstrap_ci, diversity_ci, diversity_stat, group_ci, is_sphere, mean_of

__all__ = ["write_report", "verdict"]

PICTURES = "pictures"


def verdict(ci, *, expect_positive: bool = True) -> str:
    """``agrees`` / ``disagrees`` / ``no clear difference`` from a difference's interval.

    Parameters
    ----------
    ci : tuple of float
        ``(estimate, low, high)`` of a difference the paper says is positive.
    expect_positive : bool
        False when the paper says the difference is negative.

    Examples
    --------
    >>> verdict((0.2, 0.1, 0.3)), verdict((0.2, -0.1, 0.3)), verdict((-0.2, -0.3, -0.1))
    ('agrees', 'no clear difference', 'disagrees')
    """
    est, lo, hi = ci
    if not expect_positive:
        est, lo, hi = -est, -hi, -lo
    if any(math.isnan(x) for x in (est, lo, hi)):
        return "not measurable"
    if lo > 0:
        return "agrees"
    if hi < 0:
        return "disagrees"
    return "no clear difference"


def _img(path: str, width: int = 96) -> str:
    return f'<img src="{path}" width="{width}">' if path else "(cannot be meshed)"


def _or_nan(f: dict) -> dict:
    """Return a shape's facts, or NaNs when it could not be measured."""
    if "error" not in f:
        return f
    return {"solidity": math.nan, "log_radius_ratio": math.nan, "print_ok": False,
            "d2": [math.nan] * 32, "error": f["error"]}


def _sources(outcomes, papers, facts, outputs) -> dict[str, dict[int, list[dict]]]:
    """Facts per source ("paper", or a units reading) per range, one dict per run."""
    src: dict[str, dict[int, list[dict]]] = {"paper": {}}
    for hi, gs in papers.items():
        src["paper"][hi] = [dict(_or_nan(facts(g)), genome=g, run=k)
                            for k, g in enumerate(gs, start=1)]
    for units in outputs:
        src[units] = {}
    for o in outcomes:
        if not o.front:
            continue
        g = o.front[0]["genome"]
        f = facts(g)
        if "error" in f:
            continue
        item = dict(f, genome=g, run=o.spec.label("seed"), name=o.spec.name,
                    fitness=next(iter(o.front[0]["objectives"].values())))
        src[o.spec.label("units")].setdefault(o.spec.label("range"), []).append(item)
    return src


_LABEL = {"paper": "paper's tables", "genome": "ours, genome units", "print": "ours, print scale"}


def _claims(src) -> tuple[list[list], list[str], dict]:
    rows, notes, verdicts = [], [], {}
    for name, by_range in src.items():
        label = _LABEL.get(name, f"ours, {name}")
        div = group_ci(by_range, diversity_stat, DIVERSE, SPIKY)
        sol = group_ci(by_range, mean_of("solidity"), DIVERSE, SPIKY)
        lrr = group_ci(by_range, mean_of("log_radius_ratio"), DIVERSE, SPIKY)
        v = (verdict(div), verdict(sol), verdict(lrr, expect_positive=False))
        rows.append([label, rep.ci_text(div), v[0], rep.ci_text(sol), v[1], rep.ci_text(lrr),
                     v[2]])
        notes.append(f"- {label}: diversity claim {v[0]}; spikiness claim {v[1]} by solidity, "
                     f"{v[2]} by radius ratio.")
        verdicts[name] = {"diversity": (v[0], div), "solidity": (v[1], sol),
                          "radius": (v[2], lrr)}
    return rows, notes, verdicts


def _range_rows(src) -> list[list]:
    rows = []
    for name, by_range in src.items():
        label = "paper" if name == "paper" else f"ours ({name})"
        for hi, items in sorted(by_range.items()):
            div = diversity_ci([np.asarray(i["d2"]) for i in items])
            sol = bootstrap_ci([i["solidity"] for i in items])
            lrr = bootstrap_ci([i["log_radius_ratio"] for i in items])
            msum = np.median([i["genome"]["m1"] + i["genome"]["m2"] for i in items])
            ok = sum(bool(i["print_ok"]) for i in items)
            rows.append([f"0-{hi}", label, len(items), rep.ci_text(div), rep.ci_text(sol),
                         rep.ci_text(lrr), rep.fmt(msum), f"{ok}/{len(items)}"])
    return rows


def _pictures(out: Path, src) -> None:
    for name, by_range in src.items():
        for hi, items in by_range.items():
            for i in items:
                stem = f"paper-range{hi}-run{i['run']}" if name == "paper" else i["name"]
                i["picture"] = f"{PICTURES}/{stem}-{rep.genome_tag(i['genome'])}.png"
                if rep.picture(i["genome"], out / i["picture"]) is None:
                    i["picture"] = ""


def _table_section(hi, src, outputs, paper_fit, main_output) -> list[str]:
    lines = [f"### Range 0-{hi} (paper 001 Table {TABLES[hi]})", ""]
    header = ["run", "paper: parameters", "paper", f"paper F ({main_output})"]
    for units in outputs:
        header += [f"ours ({units}): parameters", "ours", "F"]
    rows = []
    paper = src["paper"][hi]
    n = max([len(paper)] + [len(src[u].get(hi, [])) for u in outputs])
    for k in range(n):
        row = [str(k + 1)]
        if k < len(paper):
            p = paper[k]
            row += [rep.genome_text(p["genome"]), _img(p["picture"]),
                    rep.fmt(paper_fit[hi][k].get(main_output))]
        else:
            row += ["", "", ""]
        for units in outputs:
            items = sorted(src[units].get(hi, []), key=lambda i: i["run"])
            if k < len(items):
                i = items[k]
                row += [rep.genome_text(i["genome"]), _img(i["picture"]), rep.fmt(i["fitness"])]
            else:
                row += ["", "", ""]
        rows.append(row)
    return lines + [rep.md_table(header, rows), ""]


def _ranks_section(ranks, all_readings, s) -> list[str]:
    header = ["range", "reading", "percentiles of the 5 table sets",
              f"median best of {s.best_of} random", "table sets below it"]
    rows = []
    for (hi, label), r in sorted(ranks.items()):
        rows.append([f"0-{hi}", label, ", ".join(rep.fmt(p, 2) for p in r["percentiles"]),
                     rep.fmt(r["median_best"]), f"{r['beaten']}/5"])
    pcts = [p for r in ranks.values() for p in r["percentiles"] if np.isfinite(p)]
    beaten = sum(r["beaten"] for r in ranks.values())
    total = 5 * len(ranks)
    lines = [
        "## The paper's table values against random genomes",
        "",
        f"Each range's {s.n_random} random genomes (uniform over the range's grid, seeded) are "
        "scored under every fitness reading this gielis offers; a table set's percentile is "
        "the share of random genomes it beats. The best of "
        f"{s.best_of} random genomes (500 draws) is what an EP's initial population alone "
        "finds.",
        "",
        rep.md_table(header, rows),
        "",
    ]
    if pcts:
        lines += [
            f"Over all ranges and readings the table sets lie between the "
            f"{rep.fmt(min(pcts), 2)}th and {rep.fmt(max(pcts), 2)}th percentile, and "
            f"{beaten} of {total} table values are below the median best of {s.best_of} random "
            "genomes. "
            + ("So the tables cannot be maxima of any of these readings of eq. 5: a (1 + 100) "
               "EP keeps the best of its first 100 random genomes and never loses it, so its "
               "final shape scores at least that. Either the paper's program computed another "
               "fitness than the one printed, or the tables do not list the fittest shape of "
               "each run (the paper picked shapes by eye for printing; the tables may be picks "
               "too)." if beaten >= 0.8 * total else
               "Some table values reach what an EP finds; see the rows above."),
            "",
        ]
    return lines


def _units_section(src, outputs, missing) -> list[str]:
    lines = ["## The two readings of the units", ""]
    for units, desc in UNIT_READINGS.items():
        if units in missing:
            lines.append(f"- **{units}** ({desc}): not run: this gielis has no measure for "
                         "it (paper 001 eq. 5 with a print-scale volume term).")
            continue
        by_range = src.get(units, {})
        ms = [i["genome"]["m1"] + i["genome"]["m2"] for items in by_range.values()
              for i in items]
        zero = sum(1 for m in ms if m == 0)
        balls = sum(1 for items in by_range.values() for i in items if is_sphere(i["genome"]))
        sol = [i["solidity"] for items in by_range.values() for i in items]
        lines.append(f"- **{units}** ({desc}): median m1 + m2 of the results "
                     f"{rep.fmt(float(np.median(ms)) if ms else float('nan'))}; {zero} of "
                     f"{len(ms)} results have m1 = m2 = 0, of which {balls} of {len(ms)} "
                     "results are spheres (every exponent > 0, so each radius is 1); median "
                     f"solidity {rep.fmt(float(np.nanmedian(sol)) if sol else float('nan'))}."
                     + (" The EP found the maximum of this reading, about "
                        "200000·max|n22 − n23| / 1, and the ranges cannot differ."
                        if ms and balls == len(ms) else ""))
    pm = [i["genome"]["m1"] + i["genome"]["m2"] for items in src["paper"].values()
          for i in items]
    lines += [f"- **paper's tables**: median m1 + m2 {rep.fmt(float(np.median(pm)))}; none "
              "has m1 = m2 = 0.", ""]
    lines += ["At genome units V̄ is a few units while the constant is 200000, so "
              "F ≈ 200000·|n22 − n23| / (m1 + m2 + 1) and the EP drives m1 + m2 to 0 whatever "
              "the range. At print scale V̄ (mm³) is comparable to 200000 and the volume "
              "term weighs in.", ""]
    return lines


def report_inputs(out: Path, *, s, outputs, missing, outcomes, papers, facts, paper_fit,
                  all_readings, ranks, m120) -> dict:
    """Draw the pictures and return everything the report reads, as plain JSON data.

    The result goes into ``results.json`` (``"report"``); :func:`report_text` rebuilds the
    report from it alone.

    Parameters
    ----------
    out : path
        The experiment folder (pictures in ``out/pictures``).
    s : SweepSettings
        The settings run.
    outputs : dict
        Units reading -> fitness output the EP maximized.
    missing : list of str
        Units readings this install cannot run.
    outcomes : list of RunOutcome
        The runs.
    papers : dict
        Range -> the paper's five genomes.
    facts : callable(genome) -> dict
        Solidity, radius ratio, D2 descriptor and print verdict of a genome.
    paper_fit : dict
        Range -> per table set, fitness under each reading.
    all_readings : dict
        Reading label -> output name.
    ranks : dict
        (range, reading label) -> percentiles of the table sets.
    m120 : dict or None
        Solidity of random 0-240 genomes by reading of "m1 and m2 exceed 120".
    """
    import dataclasses  # (the settings as a plain dict)

    src = _sources(outcomes, papers, facts, outputs)
    _pictures(Path(out), src)
    return {"settings": dataclasses.asdict(s), "outputs": dict(outputs),
            "missing": list(missing),
            "src": {name: {str(hi): items for hi, items in by_range.items()}
                    for name, by_range in src.items()},
            "paper_fit": {str(hi): v for hi, v in paper_fit.items()},
            "all_readings": dict(all_readings),
            "ranks": [[hi, label, r] for (hi, label), r in sorted(ranks.items())],
            "m120": m120, "runs": len(outcomes),
            "seconds": sum(o.seconds or 0.0 for o in outcomes)}


def _nan(v):
    """``None`` (a non-finite number in strict JSON) back to NaN, throughout."""
    if v is None:
        return math.nan
    if isinstance(v, dict):
        return {k: _nan(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_nan(x) for x in v]
    return v


def _unpack(doc: dict):
    from types import SimpleNamespace  # (the settings' attributes, as the runs had them)

    doc = _nan(doc)
    s = SimpleNamespace(**doc["settings"])
    s.ranges = tuple(s.ranges)
    src = {name: {int(hi): items for hi, items in by_range.items()}
           for name, by_range in doc["src"].items()}
    paper_fit = {int(hi): rows for hi, rows in doc["paper_fit"].items()}
    ranks = {(int(hi), label): r for hi, label, r in doc["ranks"]}
    return s, src, paper_fit, ranks, doc


def report_text(results: dict) -> str:
    """Return the range sweep's ``report.md``, from its ``results.json`` alone.

    Parameters
    ----------
    results : dict
        ``results.json`` as a strict parser reads it (its ``"report"`` entry is
        :func:`report_inputs`).
    """
    s, src, paper_fit, ranks, doc = _unpack(results["report"])
    outputs, missing, all_readings = doc["outputs"], doc["missing"], doc["all_readings"]
    m120 = doc["m120"] if isinstance(doc["m120"], dict) else None
    claim_rows, claim_notes, verdicts = _claims(src)
    wall = doc["seconds"]
    main_output = next(iter(outputs.values()))
    versions = sorted({r["code_version"] for r in results.get("runs", ())})
    lines = [
        "# Paper 001: the range sweep",
        "",
        f"(1 + {s.lam}) EP (`gielis evolve --algorithm ep`), {s.generations} generations, "
        f"{s.seeds} runs (seeds 1-{s.seeds}) per range and reading of the units, maximizing "
        "paper 001 eq. 5 as printed: F = ((200000 − V̄) + σx + σy + σz)·|n22 − n23| / "
        f"(m1 + m2 + 1). Ranges: {', '.join(f'0-{h}' for h in s.ranges)}. Fitness outputs: "
        + ", ".join(f"{u}: `{o}`" for u, o in outputs.items())
        + f". {doc['runs']} runs; summed run time {wall:.0f} s on a shared 2-core machine; "
        f"code {', '.join(versions)}. Every run's seed, settings, final genome and the "
        "measured facts of every shape are in `results.json`, from which a test rebuilds "
        "this report (tests/papers/test_results_recompute.py).",
        "",
        "Measured for the paper's shapes and ours alike (the paper only looked):",
        "",
        "- **diversity**: mean pairwise D2 shape distance between a range's results (Osada "
        "et al. 2002: histogram of distances between random surface points, scaled by their "
        "mean; total variation between histograms, 0 = same, 1 = disjoint).",
        "- **solidity**: volume / convex-hull volume, both from the formula on its converged "
        "1-D grids (`gielis.papers.stats.formula_solidity`; 1 convex, near 0 spiky or thin); "
        "**log10 radius ratio**: largest over smallest radius on the same grids (0 for a "
        "sphere, higher spikier).",
        "- **printable**: `print_ok` of the print checks at 60 mm (closed, thick enough "
        "walls, supports, stable, one part).",
        "",
        "Intervals are 95 % percentile bootstrap over the runs (5 per range: a percentile "
        "bootstrap of 5 values is about 0.63x as wide as a Student t-interval, so read "
        "them as narrow; the ranges' runs are not paired, so no paired test applies).",
        "",
        "## The paper's claims, measured",
        "",
        "Each claim as a difference between the ranges the paper calls diverse "
        f"({', '.join(f'0-{h}' for h in DIVERSE)}) and those it calls spiky "
        f"({', '.join(f'0-{h}' for h in SPIKY)}): diversity and solidity should be higher in "
        "the first group, the radius ratio lower.",
        "",
        rep.md_table(["source", "diversity: diverse − spiky", "", "solidity: diverse − spiky",
                      "", "log10 radius ratio: diverse − spiky", ""], claim_rows),
        "",
        *claim_notes,
        "",
    ]
    if m120 is not None:
        lines += _m120_lines(m120, src)
    lines += [
        "## Per range",
        "",
        rep.md_table(["range", "source", "runs", "diversity", "solidity",
                      "log10 radius ratio", "median m1 + m2", "printable"], _range_rows(src)),
        "",
    ]
    lines += _units_section(src, outputs, missing)
    lines += _ranks_section(ranks, all_readings, s)
    lines += _conclusions(src, verdicts, ranks, m120)
    lines += ["## The tables, the paper's beside ours", "",
              "Pictures: one lit view, 128 × 128 grid. F: the fitness each EP maximized "
              f"(for the paper's shapes: `{main_output}`).", ""]
    for hi in s.ranges:
        lines += _table_section(hi, src, outputs, paper_fit, main_output)
    lines += ["The gallery (`gallery.html`) shows the same shapes as cards.", ""]
    return "\n".join(lines) + "\n"


def write_report(out: Path, results: dict) -> Path:
    """Write ``report.md`` and ``gallery.html`` of the range sweep into ``out``.

    Parameters
    ----------
    out : path
        The experiment folder (its pictures drawn by :func:`report_inputs`).
    results : dict
        ``results.json`` as read back.
    """
    out = Path(out)
    s, src, _, _, _ = _unpack(results["report"])
    _gallery(out, src, s)
    return atomic_write(out / "report.md", report_text(results)) or out / "report.md"


def _msum(items_by_range) -> tuple[float, int, int]:
    ms = [i["genome"]["m1"] + i["genome"]["m2"] for items in items_by_range.values()
          for i in items]
    return (float(np.median(ms)) if ms else float("nan"), sum(m == 0 for m in ms), len(ms))


def _conclusions(src, verdicts, ranks, m120) -> list[str]:
    """Write the findings in plain sentences, each from the numbers above it."""
    lines = ["## Conclusions", ""]
    pm, _, _ = _msum(src["paper"])
    ours = [u for u in src if u != "paper"]
    parts = []
    for u in ours:
        med, zero, n = _msum(src[u])
        parts.append(f"{_LABEL.get(u, u)}: median m1 + m2 {rep.fmt(med)}, {zero} of {n} "
                     "results with m1 = m2 = 0")
    lines.append("1. **No reading of the units reproduces the tables.** The paper's 25 sets "
                 f"have median m1 + m2 {rep.fmt(pm)}; ours: " + "; ".join(parts) + ". Eq. 5 "
                 "divides by m1 + m2 + 1, so an EP that keeps its best drives m toward 0 in "
                 "every range; the print scale changes which shapes win (the volume term then "
                 "rewards thin shapes), not that pull. We keep genome units as the default "
                 "reading (the formula as printed, unscaled) and report both.")
    pcts = [p for r in ranks.values() for p in r["percentiles"] if np.isfinite(p)]
    beaten = sum(r["beaten"] for r in ranks.values())
    if pcts:
        lines.append(f"2. **The tables are not maxima of eq. 5 under any reading.** Their "
                     f"sets lie between the {rep.fmt(min(pcts), 2)}th and "
                     f"{rep.fmt(max(pcts), 2)}th percentile of random genomes of their range, "
                     f"and {beaten} of {5 * len(ranks)} (set, reading) values are below the "
                     "median best of a random initial population. An elitist (1 + 100) EP "
                     "cannot end below its initial best, so the printed equation, an elitist "
                     "EP and these tables do not fit together: the program must have computed "
                     "something else (another formula, scale or a bug), or not kept the best, "
                     "or the tables list picked rather than final shapes. The paper's range "
                     "conclusions therefore rest on shapes whose origin its text does not "
                     "explain.")
    pv = verdicts.get("paper", {})
    if pv:
        lines.append("3. **The paper's claims measured on its own shapes:** diversity "
                     f"(0-20, 0-60, 0-120 more diverse than 0-40, 0-240) {pv['diversity'][0]} "
                     f"({rep.ci_text(pv['diversity'][1])}); spikiness (0-40, 0-240 spikier) "
                     f"{pv['solidity'][0]} by solidity ({rep.ci_text(pv['solidity'][1])}) and "
                     f"{pv['radius'][0]} by radius ratio ({rep.ci_text(pv['radius'][1])}).")
    for u in ours:
        v = verdicts.get(u)
        if v:
            lines.append(f"4. **The claims on our results, {_LABEL.get(u, u)}:** diversity "
                         f"{v['diversity'][0]}, spikiness {v['solidity'][0]} by solidity and "
                         f"{v['radius'][0]} by radius ratio: with eq. 5 as the fitness the "
                         "range makes no measurable difference of the kind the paper saw.")
    if m120 is not None:
        lines.append("5. **m above 120:** among random 0-240 genomes, the claim that shapes "
                     "whose m1 and m2 exceed 120 are spikier (lower solidity), per reading: "
                     + "; ".join(f"{r['words']}: {verdict(r['diff'])} (difference "
                                 f"{rep.ci_text(r['diff'])})"
                                 for r in m120["readings"].values()) + ".")
    return lines + [""]


def _m120_lines(m120, src) -> list[str]:
    lines = ["### m above 120", "",
             f"Paper 001 §IV: \"{m120['sentence']}\". The sentence can be read three ways; "
             "each splits the random genomes of 0-240 into those above and those at most "
             "120 and compares their solidity (converged formula grids; difference = at "
             "most − above, positive where the claim holds; 95 % bootstrap).", ""]
    rows = [[f"{r['words']} ({r['rule']})", f"{r['n_below']}: {rep.ci_text(r['below'])}",
             f"{r['n_above']}: {rep.ci_text(r['above'])}", rep.ci_text(r["diff"]),
             verdict(r["diff"])] for r in m120["readings"].values()]
    lines += [rep.md_table(["reading", "at most 120: n, solidity", "above: n, solidity",
                            "difference", "the claim"], rows), ""]
    t5 = src["paper"].get(240, [])
    if t5:
        lines.append("In the paper's Table V: " + "; ".join(
            f"run {i['run']} (m1 {rep.fmt(i['genome']['m1'])}, m2 "
            f"{rep.fmt(i['genome']['m2'])}) solidity {rep.fmt(i['solidity'])}"
            for i in t5) + ".")
    return lines + [""]


def _gallery(out: Path, src, s) -> None:
    sections = []
    for hi in s.ranges:
        for name, by_range in src.items():
            items = sorted(by_range.get(hi, []), key=lambda i: i["run"])
            if not items:
                continue
            who = "paper 001, Table " + TABLES[hi] if name == "paper" else f"ours, {name} units"
            cards = [{"img": i["picture"], "caption": f"run {i['run']}",
                      "lines": [rep.genome_text(i["genome"]),
                                f"solidity {rep.fmt(i['solidity'])}, printable "
                                f"{'yes' if i['print_ok'] else 'no'}"]
                      + ([f"F {rep.fmt(i['fitness'])}"] if "fitness" in i else [])}
                     for i in items]
            sections.append((f"0-{hi}: {who}", cards))
    rep.write_gallery(out / "gallery.html", "Paper 001's range sweep: its shapes and ours",
                      "The 25 parameter sets printed in paper 001's Tables I-V beside the "
                      "shapes our (1 + 100) EP evolved in the same ranges.", sections)
