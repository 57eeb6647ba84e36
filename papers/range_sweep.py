"""Paper 001's range study: (1 + 100) EP on eq. 5 in five parameter ranges, measured.

For each range 0-20, 0-40, 0-60, 0-120, 0-240 and each reading of the units (genome units,
print scale) the EP runs once per seed (paper: 5 runs, 10 generations). The report sets the
paper's Tables I-V (from :mod:`gielis.shapes.presets`) beside our results and measures
what the paper judged by eye, for its shapes and ours alike:

- diversity: mean pairwise D2 shape distance between the runs' results
  (:func:`gielis.papers.stats.diversity_ci`);
- spikiness: solidity (volume / convex-hull volume) and log10 radius ratio on the formula's
  converged grids (:func:`gielis.papers.stats.formula_solidity`);
- printability: ``print_ok`` of :func:`gielis.aesthetics.print_checks` at 60 mm.

The paper's claims are tested as group differences (0-20, 0-60, 0-120 against 0-40 and
0-240) with bootstrap intervals over runs. The paper's own table values are also ranked
against random genomes of their range under every fitness reading.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import gielis.aesthetics as aesthetics
from gielis.evolve import RunConfig
from gielis.shapes import Supershape
from gielis.shapes.errors import GielisError
from gielis.shapes.jsonfile import read_json, write_json
from gielis.shapes.spaces import space as make_space

from . import readings
from .paper001 import RANGES, paper_table
from .runs import RunSpec, parallel_map, run_all, write_results
from .stats import FINE_GRID, bootstrap_ci, diff_ci, formula_solidity, shape_facts
from .sweep_report import report_inputs, write_report

__all__ = ["SweepSettings", "run_range_sweep", "random_baseline", "M120_READINGS",
           "M120_SENTENCE", "m_above_120"]

#: Mesh resolution of the meshes handed to the fitness measures when the paper's shapes and
#: random genomes are scored (the formula measures read V̄ and σ from the formula's grid).
EVAL_GRID = 64


@dataclass(frozen=True)
class SweepSettings:
    """The experiment's size: the paper's (default) or ``--quick``."""

    ranges: tuple[int, ...] = RANGES
    seeds: int = 5
    generations: int = 10
    lam: int = 100
    n_random: int = 1000
    best_of: int = 100
    units: tuple[str, ...] = field(default=("genome", "print"))

    @classmethod
    def quick(cls, seeds: int | None = None) -> SweepSettings:
        """2 ranges × 2 seeds × 2 generations × λ = 10, 60 random genomes (for tests)."""
        return cls(ranges=(20, 240), seeds=seeds or 2, generations=2, lam=10, n_random=60,
                   best_of=10)


def _specs(s: SweepSettings, outputs: dict[str, str]) -> list[RunSpec]:
    out = []
    for units, output in outputs.items():
        for hi in s.ranges:
            for seed in range(1, s.seeds + 1):
                cfg = RunConfig(algorithm="ep", objectives=(output,), range=f"0-{hi}",
                                pop=s.lam, generations=s.generations, seed=seed, workers=1)
                # the output is in the name: a run under another measure is another run
                out.append(RunSpec(f"{output}-0-{hi}-seed{seed}", cfg,
                                   (("units", units), ("range", hi), ("seed", seed),
                                    ("output", output))))
    return out


# --- facts about shapes ---------------------------------------------------------------------
def _facts_task(genome: dict) -> dict:
    """Spikiness, descriptor and print verdict of one genome (a worker task)."""
    try:
        f = shape_facts(genome, grid=FINE_GRID)
        mesh = Supershape.from_dict(genome).mesh(96)
        f["print_ok"] = bool(aesthetics.print_checks(mesh)["print_ok"])
    except (GielisError, ValueError) as e:
        return {"error": str(e)}
    f["d2"] = f["d2"].tolist()
    return f


def _solidity_task(genome: dict) -> float:
    """Solidity of one genome on the formula's converged grids, NaN if undefined (a task)."""
    try:
        return formula_solidity(genome)
    except (GielisError, ValueError):
        return float("nan")


def _cached_map(fn, genomes: list[dict], workers: int, path: Path) -> list:
    """Map ``fn`` over ``genomes`` in parallel, results kept in ``path`` (JSON) for reruns."""
    cache = read_json(path) if path.exists() else {}
    keys = [json.dumps(g, sort_keys=True) for g in genomes]
    todo = list(dict.fromkeys(k for k in keys if k not in cache))
    if todo:
        for k, r in zip(todo, parallel_map(fn, [json.loads(k) for k in todo], workers),
                        strict=True):
            cache[k] = r
        write_json(path, cache, indent=None)
    return [cache[k] for k in keys]


def _fitness(genome: dict, outputs: list[str]) -> dict[str, float]:
    mesh = Supershape.from_dict(genome).mesh(EVAL_GRID)
    names = list(dict.fromkeys(readings.measure_of(o) for o in outputs))
    scores = aesthetics.score(mesh, genome=genome, measures=names)
    return {o: float(scores.get(o, np.nan)) for o in outputs}


def _random_task(task: tuple) -> dict:
    """Fitness of ``n`` random genomes of a range under every reading (a worker task)."""
    hi, n, outputs, seed = task
    rng = np.random.default_rng(seed)
    sp = make_space(f"0-{hi}")
    rows, invalid = [], 0
    for x in sp.sample_array(rng, n):
        g = sp.to_genome(x)
        try:
            rows.append({"genome": g, **_fitness(g, outputs)})
        except GielisError:
            invalid += 1
    return {"range": hi, "rows": rows, "invalid": invalid}


def random_baseline(s: SweepSettings, outputs: list[str], out: Path, workers: int) -> dict:
    """Random genomes per range scored under every reading; cached in ``out``.

    Parameters
    ----------
    s : SweepSettings
    outputs : list of str
        The fitness outputs (readings) to score.
    out : path
        The experiment folder (``random-genomes.json`` is the cache).
    workers : int
        Processes at once.
    """
    path = Path(out) / "random-genomes.json"
    key = {"ranges": list(s.ranges), "n": s.n_random, "outputs": outputs}
    if path.exists():
        cached = read_json(path)
        if cached.get("key") == key:
            return {int(k): v for k, v in cached["data"].items()}
    tasks = [(hi, s.n_random, outputs, 1000 + hi) for hi in s.ranges]
    data = {r["range"]: r for r in parallel_map(_random_task, tasks, workers)}
    write_json(path, {"key": key, "data": data}, indent=None)
    return data


def _percentiles(values: np.ndarray, table: list[float], best_of: int) -> dict:
    v = values[np.isfinite(values)]
    rng = np.random.default_rng(7)
    bests = [v[rng.integers(0, len(v), best_of)].max() for _ in range(500)] if len(v) else []
    med_best = float(np.median(bests)) if bests else float("nan")
    pct = [float((v < t).mean() * 100) if np.isfinite(t) and len(v) else float("nan")
           for t in table]
    return {"percentiles": pct, "median_best": med_best,
            "beaten": int(sum(1 for t in table if np.isfinite(t) and t < med_best))}


# --- the experiment -------------------------------------------------------------------------
def _readings_available(s: SweepSettings) -> tuple[dict[str, str], list[str]]:
    outputs, missing = {}, []
    for units in s.units:
        o = readings.resolve(readings.EQ5[units])
        if o is None:
            missing.append(units)
        else:
            outputs[units] = o
    return outputs, missing


def _all_readings() -> dict[str, str]:
    out = {}
    for eq, table in (("eq. 5 as printed", readings.EQ5), ("eq. 2", readings.EQ2),
                      ("eq. 3 (power, log10)", readings.EQ3)):
        for units in ("genome", "print"):
            o = readings.resolve(table[units])
            if o is not None:
                out[f"{eq}, {units}"] = o
    return out


def run_range_sweep(out: Path, *, settings: SweepSettings | None = None, workers: int = 1,
                    say=None) -> Path:
    """Run (or resume) the range sweep in ``out``; write ``report.md`` and ``gallery.html``.

    Parameters
    ----------
    out : path
        The experiment folder (run folders in ``out/runs``).
    settings : SweepSettings
        The paper's size by default.
    workers : int
        Runs (and shape measurements) at once.
    say : callable(str), optional
        Progress lines.

    Returns
    -------
    Path
        The report.
    """
    s = settings or SweepSettings()
    out = Path(out)
    outputs, missing = _readings_available(s)
    if not outputs:
        raise GielisError("no reading of paper 001 eq. 5 is registered on this install")
    outcomes = run_all(_specs(s, outputs), out, workers=workers, say=say)
    all_readings = _all_readings()
    baseline = random_baseline(s, list(all_readings.values()), out, workers)
    # every genome to measure: the paper's tables and our results
    papers = {hi: paper_table(hi) for hi in s.ranges}
    ours = [o.front[0]["genome"] if o.front else None for o in outcomes]
    genomes = [g for hi in s.ranges for g in papers[hi]] + [g for g in ours if g]
    facts = _cached_map(_facts_task, genomes, workers, out / "shape-facts-formula.json")
    by_key = {json.dumps(g, sort_keys=True): f for g, f in zip(genomes, facts, strict=True)}
    paper_fit = {hi: [_fitness(g, list(all_readings.values())) for g in papers[hi]]
                 for hi in s.ranges}
    ranks = {}
    for hi in s.ranges:
        rows = baseline[hi]["rows"]
        for label, o in all_readings.items():
            vals = np.array([r[o] for r in rows], dtype=np.float64)
            ranks[(hi, label)] = _percentiles(vals, [f[o] for f in paper_fit[hi]], s.best_of)
    m120 = _m_above_120(baseline, s, workers, out) if 240 in s.ranges else None
    doc = report_inputs(out, s=s, outputs=outputs, missing=missing, outcomes=outcomes,
                        papers=papers, facts=lambda g: by_key[json.dumps(g, sort_keys=True)],
                        paper_fit=paper_fit, all_readings=all_readings, ranks=ranks, m120=m120)
    path = write_results(out, "range-sweep", outcomes, settings=dataclasses.asdict(s),
                         extra={"report": doc})
    return write_report(out, read_json(path))


#: Paper 001 §IV's sentence, and the ways its "m1 and m2 exceed" can be read: each is a
#: split of random 0-240 genomes whose solidity is compared.
M120_SENTENCE = ("From the parameter values shown in Table 5, when the value for m_1 and m_2 "
                 "exceed the 120 mark, spiky shapes will appear")
M120_READINGS = {
    "either": ("max(m1, m2) > 120", "m1 or m2 exceeds 120"),
    "both": ("min(m1, m2) > 120", "m1 and m2 both exceed 120"),
    "sum": ("m1 + m2 > 120", "their sum (eq. 5 adds them) exceeds 120"),
}


def m_above_120(genome: dict, reading: str) -> bool:
    """Tell whether a genome's m1 and m2 "exceed the 120 mark" under one reading.

    Parameters
    ----------
    genome : dict
        A supershape genome.
    reading : {"either", "both", "sum"}
        A key of :data:`M120_READINGS`.

    Examples
    --------
    >>> g = dict(m1=130, m2=40)
    >>> [m_above_120(g, r) for r in ("either", "both", "sum")]
    [True, False, True]
    """
    m1, m2 = genome["m1"], genome["m2"]
    if reading == "either":
        return max(m1, m2) > 120
    if reading == "both":
        return min(m1, m2) > 120
    if reading == "sum":
        return m1 + m2 > 120
    raise ValueError(f"reading={reading!r} is not one of {', '.join(M120_READINGS)}")


def _m_above_120(baseline: dict, s: SweepSettings, workers: int, out: Path) -> dict:
    """Solidity of random 0-240 genomes above and at most 120, per reading of the sentence."""
    path_genomes = [r["genome"] for r in baseline[240]["rows"]]
    values = _cached_map(_solidity_task, path_genomes, workers, out / "solidity-formula-0-240.json")
    by_reading = {}
    for reading, (rule, words) in M120_READINGS.items():
        hi_m, lo_m = [], []
        for g, v in zip(path_genomes, values, strict=True):
            if np.isfinite(v):
                (hi_m if m_above_120(g, reading) else lo_m).append(v)
        by_reading[reading] = {"rule": rule, "words": words, "n": len(hi_m) + len(lo_m),
                               "above": bootstrap_ci(hi_m), "below": bootstrap_ci(lo_m),
                               "diff": diff_ci(lo_m, hi_m), "n_above": len(hi_m),
                               "n_below": len(lo_m)}
    return {"sentence": M120_SENTENCE, "readings": by_reading}
