"""Paper 001's units, swept: the shape's coordinates times k before V̄ and σ are taken.

Eq. 5 subtracts the enclosed volume V̄ from 200000 but names no unit. Genome units (k = 1,
a shape spans about 2) make V̄ negligible and every EP ends at m1 = m2 = 0; 60 mm prints
rescale every shape to one size. Between them is one fixed unit for all shapes: the
coordinates times k, so that V̄ · k³ and σ · k enter the formula (paper 001's 200000 is
then the volume of a sphere of radius about 36 / k genome units). This experiment sweeps
k and, for each, reports:

- the (1 + 100) EP's final m1 + m2 per range (paper 001: 5 runs, 10 generations) with
  intervals, and how many runs end at a sphere (m1 = m2 = 0, radius 1 everywhere);
- the percentiles of paper 001's table sets among random genomes of their range under F_k,
  and how many lie below the median best of 100 random genomes (an EP's start);
- paper 000 Experiment 1 (EP on eq. 2 and on eq. 3, range 0-60) at the same k: whether
  its runs end "from the upper region of the search range";
- whether the k reproduces the tables' pattern (stated in :func:`reproduces`).

The EP is gielis's (``build_algorithm`` for ``ep``: the same sampling, mutation, repair
and (1 + λ) survival as ``gielis evolve --algorithm ep``), driven by pymoo with the
formula-only fitness :func:`scaled_fitness` (no mesh, no render, no run store), so a run
costs seconds. Each run's result is one JSON file in ``runs/``, written when it ends: the
experiment resumes after a kill and never redoes a finished run.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

from gielis.aesthetics.formula import VOLUME_CONSTANT, dividend
from gielis.aesthetics.registry import NotApplicable
from gielis.evolve import RunConfig
from gielis.evolve.algorithms import build_algorithm
from gielis.shapes.errors import GielisError
from gielis.shapes.jsonfile import read_json, write_json
from gielis.shapes.spaces import space as make_space

from .paper001 import RANGES, paper_table
from .runs import code_version, parallel_map

__all__ = ["UnitScaleSettings", "K_VALUES", "EQUATIONS", "scaled_fitness", "run_ep",
           "run_unit_scale", "reproduces", "code_version"]

#: The scales swept: genome units (1), the print reading's order (30), the sphere whose
#: volume is 200000 (k ≈ 36), just past it (40: D < 0 for all but thin shapes), and 100.
K_VALUES = (1, 30, 36, 40, 100)
#: The equations, by name: paper 001 eq. 5 as printed, paper 000 eq. 2 and eq. 3 (power,
#: as log10).
EQUATIONS = ("eq5", "eq2", "eq3")
#: Paper 000 names no range for Experiment 1; paper 001's favoured 0-60, as in
#: :mod:`gielis.papers.single_objective`.
EXP1_RANGE = 60
#: Objective value of a genome whose fitness is undefined (pymoo ranks by violation first).
_INFEASIBLE = 1e30


@dataclass(frozen=True)
class UnitScaleSettings:
    """The experiment's size: the papers' (default) or ``--quick``."""

    ks: tuple[float, ...] = K_VALUES
    ranges: tuple[int, ...] = RANGES
    seeds: int = 5
    generations: int = 10
    lam: int = 100
    n_random: int = 500
    best_of: int = 100
    exp1: bool = True

    @classmethod
    def quick(cls, seeds: int | None = None) -> UnitScaleSettings:
        """2 scales × 2 ranges × 2 seeds × 2 generations × λ = 8 (for tests)."""
        return cls(ks=(1, 30), ranges=(20, 60), seeds=seeds or 2, generations=2, lam=8,
                   n_random=40, best_of=10)


def scaled_fitness(genome: dict, k: float, equation: str = "eq5") -> float:
    """F_k: an equation with V̄ · k³ and σ · k (the coordinates times k); higher is fitter.

    ``eq5``: ((200000 − k³V̄) + kΣσ)·|n22 − n23| / (m1 + m2 + 1) (paper 001 eq. 5 as
    printed); ``eq2``: the same without |n22 − n23|; ``eq3``: |n22 − n23|·log10 D −
    log10(m1 + m2 + 1), undefined (NaN) when D <= 0. V̄ and σ are the formula's
    (:func:`gielis.aesthetics.formula.dividend`); k = 1 is ``fitness_eq5_p001`` etc.

    Parameters
    ----------
    genome : dict
        A supershape genome.
    k : float
        The scale, > 0.
    equation : {"eq5", "eq2", "eq3"}

    Returns
    -------
    float
        NaN when the formula is undefined for the genome.

    Examples
    --------
    >>> g = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5)
    >>> scaled_fitness(g, 1.0) > scaled_fitness(g, 30.0)
    True
    """
    if equation not in EQUATIONS:
        raise ValueError(f"equation={equation!r} is not one of {EQUATIONS}")
    try:
        d = dividend(None, genome, scale=float(k))
    except (NotApplicable, GielisError):
        return float("nan")
    den = genome["m1"] + genome["m2"] + 1.0
    dn = abs(genome["n22"] - genome["n23"])
    if equation == "eq5":
        return d * dn / den
    if equation == "eq2":
        return d / den
    if d <= 0:
        return float("nan")
    return -math.inf if dn == 0 else dn * math.log10(d) - math.log10(den)


#: V̄ and Σσ per quantized genome, shared by every run of a worker process: runs at other k
#: from the same seed start from the same random genomes and often share children.
_FACTS: dict[tuple, tuple[float, float]] = {}


def _facts_of(space, row: np.ndarray) -> tuple[float, float]:
    key = tuple(row)
    if key not in _FACTS:
        f = _vol_sd(space.to_genome(row))
        _FACTS[key] = (np.nan, np.nan) if f["vol"] is None else (f["vol"], f["sd"])
    return _FACTS[key]


class _ScaledProblem(Problem):
    """Minimize −F_k over a space; one constraint: 1 where F_k is undefined."""

    def __init__(self, space, k: float, equation: str):
        super().__init__(n_var=len(space), n_obj=1, n_ieq_constr=1, xl=space.lower,
                         xu=space.upper)
        self.space, self.k, self.equation = space, k, equation
        self.seen: set[tuple] = set()
        self.evaluated = 0
        names = space.names
        self._m = [names.index("m1"), names.index("m2")]
        self._n = [names.index("n22"), names.index("n23")]

    def _evaluate(self, x, out, *args, **kwargs):
        x = self.space.quantize(x)
        facts = np.array([_facts_of(self.space, row) for row in x])
        self.seen.update(tuple(row) for row in x)
        self.evaluated += len(x)
        f = f_from_facts(facts[:, 0], facts[:, 1], x[:, self._m].sum(1),
                         np.abs(x[:, self._n[0]] - x[:, self._n[1]]), self.k, self.equation)
        ok = np.isfinite(f) | (f == -np.inf)
        out["F"] = np.where(ok, -f, _INFEASIBLE).reshape(-1, 1)
        out["G"] = np.where(ok, 0.0, 1.0).reshape(-1, 1)


def run_ep(k: float, equation: str, hi: int, seed: int, *, generations: int = 10,
           lam: int = 100) -> dict:
    """One (1 + λ) EP run on F_k over range 0-``hi``; its final genome and values.

    Parameters
    ----------
    k : float
        The scale.
    equation : {"eq5", "eq2", "eq3"}
    hi : int
        The range's upper bound.
    seed : int
        The run's seed (the same seed draws the same initial population at every k).
    generations, lam : int
        Rounds of λ children after the λ random genomes (paper 001: 10 and 100).

    Returns
    -------
    dict
        ``genome``, ``fitness``, ``m_sum``, ``evaluations``, ``distinct``, ``seconds``.
    """
    t0 = time.perf_counter()
    sp = make_space(f"0-{hi}")
    cfg = RunConfig(algorithm="ep", objectives=("fitness_eq5_p001",), range=f"0-{hi}",
                    pop=lam, generations=generations, seed=seed, workers=1)
    problem = _ScaledProblem(sp, k, equation)
    res = minimize(problem, build_algorithm(sp, cfg), ("n_gen", generations + 1), seed=seed,
                   verbose=False)
    if res.opt is None:  # F_k undefined for every genome tried (eq3 with D <= 0 throughout)
        return {"genome": None, "fitness": None, "m_sum": None,
                "evaluations": problem.evaluated, "distinct": len(problem.seen),
                "seconds": time.perf_counter() - t0}
    genome = sp.to_genome(sp.quantize(res.opt[0].X)[0])
    fit = scaled_fitness(genome, k, equation)
    return {"genome": genome, "fitness": fit if math.isfinite(fit) else None,
            "m_sum": genome["m1"] + genome["m2"], "evaluations": problem.evaluated,
            "distinct": len(problem.seen), "seconds": time.perf_counter() - t0}


def _run_name(k, equation, hi, seed) -> str:
    return f"k{k:g}-{equation}-0-{hi}-seed{seed}"


def _group_task(task: tuple) -> int:
    """Every pending run of one (range, seed), each written to its JSON (a worker task)."""
    runs, version, items = task
    for k, equation, hi, seed, generations, lam in items:
        r = {"k": k, "equation": equation, "range": hi, "seed": seed,
             **run_ep(k, equation, hi, seed, generations=generations, lam=lam),
             "code_version": version, "settings": {"generations": generations, "lam": lam}}
        write_json(Path(runs) / f"{_run_name(k, equation, hi, seed)}.json", r, indent=None)
    return len(items)


def _tasks(s: UnitScaleSettings) -> list[tuple]:
    out = []
    for k in s.ks:
        for hi in s.ranges:
            for seed in range(1, s.seeds + 1):
                out.append((float(k), "eq5", hi, seed, s.generations, s.lam))
        if s.exp1:
            for eq in ("eq2", "eq3"):
                for seed in range(1, s.seeds + 1):
                    out.append((float(k), eq, EXP1_RANGE, seed, s.generations, s.lam))
    return out


def run_all_eps(s: UnitScaleSettings, out: Path, workers: int, say=None, *,
                run: bool = True) -> list[dict]:
    """Every EP run of the sweep, resumed from ``out/runs/*.json``; the finished results.

    ``run=False`` only reads the runs already finished (a sweep stopped early).
    """
    runs = Path(out) / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    tasks = _tasks(s)
    if not run:
        return [read_json(p) for t in tasks
                if (p := runs / f"{_run_name(*t[:4])}.json").exists()]
    todo = [t for t in tasks if not (runs / f"{_run_name(*t[:4])}.json").exists()]
    groups: dict[tuple, list] = {}
    for t in todo:  # one worker task per (range, seed): its runs share V̄ and Σσ
        groups.setdefault((t[2], t[3]), []).append(t)
    if say and todo:
        say(f"{len(todo)} of {len(tasks)} runs to do, in {len(groups)} groups")
    version = code_version()
    t0, done = time.perf_counter(), 0
    # seed-major: a sweep stopped early holds every range at its first seeds
    items = [(str(runs), version, groups[key])
             for key in sorted(groups, key=lambda hs: (hs[1], hs[0]))]
    for n in parallel_map(_group_task, items, workers):
        done += n
        if say:
            say(f"{done}/{len(todo)} runs done ({time.perf_counter() - t0:.0f} s)")
    return [read_json(p) for t in tasks
            if (p := runs / f"{_run_name(*t[:4])}.json").exists()]


# --- random genomes: V̄, Σσ per genome, F_k for every k from them ------------------------------
def _facts_task(task: tuple) -> dict:
    """V̄ and Σσ (genome units) of ``n`` random genomes of range 0-``hi`` (a worker task)."""
    hi, n, seed = task
    sp = make_space(f"0-{hi}")
    rows = []
    for x in sp.sample_array(np.random.default_rng(seed), n):
        g = sp.to_genome(x)
        rows.append({"genome": g, **_vol_sd(g)})
    return {"range": hi, "rows": rows}


def _vol_sd(genome: dict) -> dict:
    """V̄ and Σσ in genome units from two dividends (D(k) = 200000 − k³V̄ + kΣσ)."""
    try:
        d1 = dividend(None, genome, scale=1.0) - VOLUME_CONSTANT
        d2 = dividend(None, genome, scale=2.0) - VOLUME_CONSTANT
    except (NotApplicable, GielisError):
        return {"vol": None, "sd": None}
    # d1 = -V + S, d2 = -8V + 2S
    vol = (2.0 * d1 - d2) / 6.0
    return {"vol": vol, "sd": d1 + vol}


def f_from_facts(vol, sd, m_sum, dn, k: float, equation: str = "eq5") -> np.ndarray:
    """F_k from V̄ and Σσ (arrays; NaN where undefined), as :func:`scaled_fitness`.

    Parameters
    ----------
    vol, sd, m_sum, dn : array-like
        V̄ and Σσ in genome units, m1 + m2, |n22 − n23|.
    k : float
    equation : {"eq5", "eq2", "eq3"}
    """
    vol, sd = np.asarray(vol, float), np.asarray(sd, float)
    d = VOLUME_CONSTANT - k ** 3 * vol + k * sd
    den = np.asarray(m_sum, float) + 1.0
    dn = np.asarray(dn, float)
    if equation == "eq5":
        return d * dn / den
    if equation == "eq2":
        return d / den
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(d > 0, dn * np.log10(np.where(d > 0, d, 1.0)) - np.log10(den),
                        np.nan)


def random_facts(s: UnitScaleSettings, out: Path, workers: int) -> dict[int, list[dict]]:
    """V̄ and Σσ of ``s.n_random`` random genomes per range; cached in ``out``."""
    path = Path(out) / "random-facts.json"
    key = {"ranges": list(s.ranges), "n": s.n_random}
    if path.exists():
        cached = read_json(path)
        if cached.get("key") == key:
            return {int(h): v for h, v in cached["data"].items()}
    tasks = [(hi, s.n_random, 1000 + hi) for hi in s.ranges]
    data = {r["range"]: r["rows"] for r in parallel_map(_facts_task, tasks, workers)}
    write_json(path, {"key": key, "data": data}, indent=None)
    return data


def table_facts() -> dict[int, list[dict]]:
    """Paper 001's table sets with their V̄ and Σσ, by range."""
    return {hi: [{"genome": g, **_vol_sd(g)} for g in paper_table(hi)] for hi in RANGES}


def reproduces(ours_mean_ci: dict[int, tuple], tables_mean: dict[int, float],
               spheres: dict[int, int], flat: dict[int, int]) -> bool:
    """Tell whether our runs show the tables' pattern (the test the report applies).

    In every range the tables' mean m1 + m2 lies within our runs' t-interval of the mean,
    no run of ours ends at a sphere and none with n22 = n23 (the tables hold neither: their
    smallest |n22 − n23| is 0.8).

    Parameters
    ----------
    ours_mean_ci : dict
        Range -> (mean, low, high) of our runs' m1 + m2.
    tables_mean : dict
        Range -> the tables' mean m1 + m2.
    spheres : dict
        Range -> our runs ending with m1 = m2 = 0.
    flat : dict
        Range -> our runs ending with n22 = n23 (F_k = 0).
    """
    return all(lo <= tables_mean[h] <= hi and spheres[h] == 0 and flat[h] == 0
               for h, (_, lo, hi) in ours_mean_ci.items())


def run_unit_scale(out: Path, *, settings: UnitScaleSettings | None = None, workers: int = 1,
                   say=None, run: bool = True) -> Path:
    """Run (or resume) the unit-scale sweep in ``out``; write its report and results.

    ``report.md``, ``results.json`` (every run's settings, seed, final genome and values,
    the code version; the random genomes' V̄ and Σσ) and a picture per final shape.

    Parameters
    ----------
    out : path
        The experiment folder (each run's JSON in ``out/runs``).
    settings : UnitScaleSettings
        The papers' size by default.
    workers : int
        Runs at once.
    say : callable(str), optional
        Progress lines.
    run : bool
        False: report the runs already finished, start none (a sweep stopped early).

    Returns
    -------
    Path
        The report.
    """
    from .unit_scale_report import write_report  # (matplotlib, only when the report is drawn)

    s = settings or UnitScaleSettings()
    out = Path(out)
    results = run_all_eps(s, out, workers, say, run=run)
    if say:
        say("random genomes' V̄ and Σσ")
    rnd = random_facts(s, out, workers)
    compact = {"experiment": "unit-scale", "settings": asdict(s),
               "planned_runs": len(_tasks(s)),
               "code_version": code_version(), "runs": results,
               "random": {str(h): [[r["vol"], r["sd"], r["genome"]["m1"] + r["genome"]["m2"],
                                    abs(r["genome"]["n22"] - r["genome"]["n23"])]
                                   for r in rows] for h, rows in rnd.items()},
               "tables": {str(h): rows for h, rows in table_facts().items()}}
    write_json(out / "results.json", compact, indent=1)
    return write_report(out, compact, say=say)
