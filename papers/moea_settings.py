"""Paper 000, Experiment 2: which crossover/mutation setting feeds the merged Pareto front.

Four settings (crossover 50 % / 90 % × mutation 1 % / 10 %), each run with paper 000's
multi-objective evolution (``paper-moea``: parents are the Pareto front, uniform
crossover, Gaussian mutation) for 200 generations of 100 children, objectives
``formula_symmetry`` and ``radius_differential`` (both maximized), once per seed. For each
seed the four final sets are merged and the merged Pareto front is counted by setting; the
counts over seeds give the answer an error bar. The hypervolume of everything a run found
up to each generation is plotted per setting.

Two countings: the settings' **final populations** (what the paper compares: "the final
population of each setting") and their **archives** (every genome a run evaluated; the
runner's final set). Both count **distinct objective vectors**: m1 changes neither
objective (formula symmetry is the same for m1 = 4 ... 60), so near-duplicate genomes
would otherwise inflate a setting's share. Seeds pair the settings (seed k of every
setting is one replicate), so the report gives paired t-tests of 50 % / 10 % against each
other setting beside the bootstrap intervals.

The paper's finding: 50 % / 10 % contributed most points to the merged front, 90 % / 1 %
none.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from pymoo.indicators.hv import HV
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

from gielis.evolve import RunConfig
from gielis.evolve.algorithms import DEFAULT_CROSSOVER_READING, DEFAULT_MUTATION_READING
from gielis.shapes.atomic import atomic_write
from gielis.shapes.jsonfile import read_json

from . import report as rep
from .runs import RunSpec, evaluations, run_all, write_results
from .stats import bootstrap_ci, paired_t, t_ci

__all__ = ["MoeaSettings", "SETTINGS", "OBJECTIVES", "run_moea_settings"]

#: (crossover rate, mutation rate) per setting, as paper 000 §3.2 lists them.
SETTINGS = ((0.5, 0.01), (0.5, 0.1), (0.9, 0.01), (0.9, 0.1))
#: Paper 000 §3.2's two objectives, both maximized.
OBJECTIVES = ("formula_symmetry", "radius_differential")
#: Paper 000 names no parameter range for Experiment 2; paper 001's favoured 0-60 it is.
RANGE = "0-60"
ALGORITHM = "paper-moea"


@dataclass(frozen=True)
class MoeaSettings:
    """How big the experiment is: the paper's (default) or ``--quick``."""

    seeds: int = 5
    generations: int = 200
    pop: int = 100
    crossover_reading: str = DEFAULT_CROSSOVER_READING
    mutation_reading: str = DEFAULT_MUTATION_READING

    @classmethod
    def quick(cls, seeds: int | None = None, **readings) -> MoeaSettings:
        """Return a run small enough for tests: 2 seeds × 3 generations × 12 children."""
        return cls(seeds=seeds or 2, generations=3, pop=12, **readings)


def setting_name(cx: float, mut: float) -> str:
    """``"cx50-mut10"`` for crossover 50 %, mutation 10 %."""
    return f"cx{round(cx * 100)}-mut{round(mut * 100)}"


def _specs(s: MoeaSettings) -> list[RunSpec]:
    out = []
    for seed in range(1, s.seeds + 1):
        for cx, mut in SETTINGS:
            cfg = RunConfig(algorithm=ALGORITHM, objectives=OBJECTIVES, range=RANGE, pop=s.pop,
                            generations=s.generations, seed=seed, workers=1,
                            crossover_rate=cx, mutation_rate=mut,
                            crossover_reading=s.crossover_reading,
                            mutation_reading=s.mutation_reading)
            # a reading other than the defaults is another run, so it is in the name
            tag = "".join(f"-{r}" for r, d in ((s.crossover_reading, DEFAULT_CROSSOVER_READING),
                                               (s.mutation_reading, DEFAULT_MUTATION_READING))
                          if r != d)
            out.append(RunSpec(f"{setting_name(cx, mut)}{tag}-seed{seed}", cfg,
                               (("setting", setting_name(cx, mut)), ("seed", seed))))
    return out


def _points(front: list[dict]) -> np.ndarray:
    """Final-set objective values as rows of (symmetry, log10 radius differential)."""
    rows = [(m["objectives"][OBJECTIVES[0]], np.log10(m["objectives"][OBJECTIVES[1]]))
            for m in front]
    return np.array(rows, dtype=np.float64).reshape(-1, 2)


def distinct_vectors(points: np.ndarray, digits: int = 12) -> np.ndarray:
    """Return the distinct rows of ``points``: vectors equal to ``digits`` digits count once.

    Parameters
    ----------
    points : numpy.ndarray
        (n, k) objective values.
    digits : int
        Significant digits two vectors must share to be one.

    Examples
    --------
    >>> distinct_vectors(np.array([[1.0, 2.0], [1.0, 2.0 + 1e-15], [0.5, 2.0]])).shape
    (2, 2)
    """
    points = np.asarray(points, dtype=np.float64).reshape(len(points), -1)
    if not len(points):
        return points
    keys = np.array([[float(f"{v:.{digits}g}") for v in row] for row in points])
    _, idx = np.unique(keys, axis=0, return_index=True)
    return points[np.sort(idx)]


def merged_front_counts(fronts: dict[str, np.ndarray], *, distinct: bool = False
                        ) -> dict[str, int]:
    """How many points of each setting's final set lie on the merged Pareto front.

    Points are maximized; a point shared by two settings counts for both.

    Parameters
    ----------
    fronts : dict
        Setting name -> (n, 2) array of maximized objective values.
    distinct : bool
        Count each setting's distinct objective vectors once (:func:`distinct_vectors`).
    """
    if distinct:
        fronts = {k: distinct_vectors(v) for k, v in fronts.items()}
    names = [k for k, v in fronts.items() if len(v)]
    if not names:
        return dict.fromkeys(fronts, 0)
    allp = np.vstack([fronts[k] for k in names])
    owner = np.concatenate([[k] * len(fronts[k]) for k in names])
    nd = NonDominatedSorting().do(-allp, only_non_dominated_front=True)
    counts = dict.fromkeys(fronts, 0)
    for i in nd:
        counts[str(owner[i])] += 1
    return counts


def final_population(run_dir: Path) -> np.ndarray:
    """Return the final population's feasible (symmetry, log10 radius differential) rows.

    Read from the run's last checkpoint (the algorithm's population when the run ended).

    Parameters
    ----------
    run_dir : path
        A finished run folder.
    """
    from gielis.evolve.store import (  # (the store, read only when a report is built)
        STORE_NAME,
        RunStore,
    )

    with RunStore(Path(run_dir) / STORE_NAME) as store:
        ck = store.last_checkpoint()
    if ck is None:
        return np.empty((0, 2))
    pop = ck[1].pop
    F, G = pop.get("F"), pop.get("G")
    ok = np.all(G <= 0, axis=1) if G is not None and len(G) else np.ones(len(F), bool)
    F = F[ok]
    ok = F[:, 1] < 0  # radius differential >= 1 maximized: stored as its negative
    return np.column_stack([-F[ok, 0], np.log10(-F[ok, 1])])


def _hv_curve(run_dir: Path, scale: float, generations: int) -> np.ndarray:
    """Hypervolume of everything found up to each generation (normalized objectives)."""
    rows = evaluations(run_dir)
    hv = HV(ref_point=np.array([0.0, 0.0]))
    nd = np.empty((0, 2))
    out = np.zeros(generations + 1)
    by_gen: dict[int, list] = {}
    for r in rows:
        if r["objectives"] is None:
            continue
        sym, rd = r["measures"].get(OBJECTIVES[0]), r["measures"].get(OBJECTIVES[1])
        if sym is None or rd is None or not np.isfinite(rd) or rd <= 0:
            continue
        by_gen.setdefault(r["generation"], []).append((-sym, -np.log10(rd) / scale))
    for g in range(generations + 1):
        if by_gen.get(g):
            cand = np.vstack([nd, np.array(by_gen[g])])
            nd = cand[NonDominatedSorting().do(cand, only_non_dominated_front=True)]
        out[g] = float(hv(nd)) if len(nd) else 0.0
    return out


def _scale(outcomes) -> float:
    lrd = [p[1] for o in outcomes for p in _points(o.front) if np.isfinite(p[1])]
    return float(max(lrd)) if lrd and max(lrd) > 0 else 1.0


def run_moea_settings(out: Path, *, settings: MoeaSettings | None = None, workers: int = 1,
                      say=None) -> Path:
    """Run (or resume) the experiment in ``out`` and write ``out/report.md``.

    Parameters
    ----------
    out : path
        The experiment folder (run folders in ``out/runs``).
    settings : MoeaSettings
        The paper's size by default.
    workers : int
        Runs at once.
    say : callable(str), optional
        Progress lines.

    Returns
    -------
    Path
        The report.
    """
    s = settings or MoeaSettings()
    out = Path(out)
    outcomes = run_all(_specs(s), out, workers=workers, say=say)
    names = [setting_name(cx, m) for cx, m in SETTINGS]
    countings = {}
    for counting, points in (("final populations", lambda o: final_population(o.run_dir)),
                             ("archives", lambda o: _points(o.front))):
        per_seed: dict[int, dict[str, int]] = {}
        sizes: dict[int, int] = {}
        for seed in range(1, s.seeds + 1):
            fronts = {o.spec.label("setting"): points(o) for o in outcomes
                      if o.spec.label("seed") == seed}
            per_seed[seed] = merged_front_counts(fronts, distinct=True)
            sizes[seed] = sum(per_seed[seed].values())
        countings[counting] = (per_seed, sizes)
    scale = _scale(outcomes)
    curves: dict[str, list[np.ndarray]] = {n: [] for n in names}
    for o in outcomes:
        curves[o.spec.label("setting")].append(_hv_curve(o.run_dir, scale, s.generations))
    _plot_hv(curves, out / "hypervolume.png")
    _gallery(out, [o for o in outcomes if o.spec.label("seed") == 1])
    path = write_results(out, "moea-settings", outcomes, settings=asdict(s), extra={
        "countings": {c: {str(k): v for k, v in ps.items()} for c, (ps, _) in countings.items()},
        "hypervolume": {n: [c.tolist() for c in cs] for n, cs in curves.items()},
        "hv_scale": scale})
    text = report_text(read_json(path))
    return atomic_write(out / "report.md", text) or out / "report.md"


def report_text(results: dict) -> str:
    """Return ``report.md`` from the experiment's ``results.json`` alone.

    Parameters
    ----------
    results : dict
        ``results.json`` as read back: every run's settings, seed and final set, the
        merged-front counts per counting and seed, the hypervolume curves.
    """
    s = MoeaSettings(**results["settings"])
    names = [setting_name(cx, m) for cx, m in SETTINGS]
    countings = {}
    for counting, ps in results["countings"].items():
        per_seed = {int(k): v for k, v in ps.items()}
        countings[counting] = (per_seed, {k: sum(v.values()) for k, v in per_seed.items()})
    curves = {n: [np.asarray(c, dtype=np.float64) for c in cs]
              for n, cs in results["hypervolume"].items()}
    return _report_text(s, results["runs"], names, countings, curves, results["hv_scale"])


def _gallery(out: Path, outcomes, per_setting: int = 8) -> None:
    """Write cards of up to ``per_setting`` final-set members per setting (seed 1)."""
    sections = []
    for o in outcomes:
        front = sorted(o.front, key=lambda m: m["objectives"][OBJECTIVES[0]])
        pick = sorted(set(np.linspace(0, len(front) - 1, min(per_setting, len(front)))
                          .round().astype(int).tolist())) if front else []
        cards = []
        for k in pick:
            m = front[k]
            img = f"pictures/{o.spec.name}-{k:03d}-{rep.genome_tag(m['genome'])}.png"
            if rep.picture(m["genome"], out / img) is None:
                continue
            cards.append({"img": img, "caption": f"{o.spec.label('setting')} #{k}",
                          "lines": [rep.genome_text(m["genome"]),
                                    f"symmetry {rep.fmt(m['objectives'][OBJECTIVES[0]])}, "
                                    f"radius differential "
                                    f"{rep.fmt(m['objectives'][OBJECTIVES[1]])}"]})
        sections.append((f"{o.spec.label('setting')}: final set of seed 1 "
                         f"({len(front)} shapes, {len(cards)} shown)", cards))
    rep.write_gallery(out / "gallery.html", "Paper 000 Experiment 2: final sets per setting",
                      "Shapes spread along each setting's final Pareto set (seed 1), by "
                      "formula symmetry.", sections)


def _plot_hv(curves: dict[str, list[np.ndarray]], path: Path) -> None:
    fig, ax = rep.plt.subplots(figsize=(7, 4))
    for name, cs in curves.items():
        if not cs:
            continue
        a = np.vstack(cs)
        g = np.arange(a.shape[1])
        ax.plot(g, a.mean(axis=0), label=f"{name} (mean of {len(cs)})")
        ax.fill_between(g, a.min(axis=0), a.max(axis=0), alpha=0.15)
    ax.set_xlabel("generation")
    ax.set_ylabel("hypervolume of all points found so far")
    ax.set_title("Paper 000 Experiment 2: hypervolume per setting (band: min-max over seeds)")
    ax.legend(fontsize=8)
    rep.save_figure(fig, path)


def _count_section(counting: str, names, per_seed, sizes, curves) -> tuple[list[str], dict]:
    seeds = sorted(per_seed)
    count_rows, shares, share_vals = [], {}, {}
    for n in names:
        counts = [per_seed[k][n] for k in seeds]
        share = [per_seed[k][n] / sizes[k] if sizes[k] else np.nan for k in seeds]
        share_vals[n] = share
        shares[n] = bootstrap_ci(share)
        final_hv = [c[-1] for c in curves[n]]
        count_rows.append([n, " ".join(str(c) for c in counts), rep.ci_text(bootstrap_ci(counts)),
                           rep.ci_text(shares[n]), rep.ci_text(t_ci(share)),
                           rep.ci_text(bootstrap_ci(final_hv))])
    most = [max(names, key=lambda n, k=k: per_seed[k][n]) for k in seeds]
    tally = {n: most.count(n) for n in names}
    best = max(names, key=lambda n: shares[n][0])
    zero = [n for n in names if all(per_seed[k][n] == 0 for k in seeds)]
    paired = []
    for n in names:
        if n == "cx50-mut10":
            continue
        d, lo, hi, p = paired_t(share_vals["cx50-mut10"], share_vals[n])
        paired.append(f"cx50-mut10 − {n}: {rep.ci_text((d, lo, hi))}, p = {rep.fmt(p, 2)}")
    lines = [
        f"### Counting the {counting}",
        "",
        rep.md_table(["setting", "distinct vectors on the merged front, per seed",
                      "mean count [bootstrap]", "share [bootstrap]", "share [95 % t]",
                      "final hypervolume"], count_rows),
        "",
        f"Most points per seed: {', '.join(f'{n} in {c}' for n, c in tally.items() if c)} of "
        f"{len(seeds)} seeds. Largest mean share: **{best}**. Paired over seeds (share "
        f"differences, 95 % t-interval, paired t-test): {'; '.join(paired)}.",
        "",
        _verdicts(best, zero, shares),
        _single_run_line(per_seed, tally, seeds),
        "",
    ]
    return lines, {"best": best, "shares": shares, "tally": tally}


def _report_text(s, runs, names, countings, curves, scale) -> str:
    wall = sum(r["seconds"] or 0.0 for r in runs)
    versions = sorted({r["code_version"] for r in runs})
    lines = [
        "# Paper 000, Experiment 2: crossover and mutation settings",
        "",
        f"{len(runs)} runs: {len(SETTINGS)} settings × {s.seeds} seeds, algorithm "
        f"`{ALGORITHM}` (population {s.pop}; survival: the Pareto front of parents and "
        f"children, cut to the population size by crowding distance; parents = that "
        f"front; uniform crossover, Gaussian mutation), {s.generations} generations of "
        f"{s.pop} children, range {RANGE}, objectives "
        f"{', '.join(f'`{o}`' for o in OBJECTIVES)} (both maximized). "
        f"Summed run time {wall:.0f} s (CPU seconds of the runs, on a shared 2-core machine); "
        f"code {', '.join(versions)}. Every run's seed, settings and final set, the merged "
        "fronts' counts and the hypervolume curves are in `results.json`, from which a test "
        "rebuilds this report (tests/papers/test_results_recompute.py).",
        "",
        "## Who feeds the merged Pareto front",
        "",
        "For each seed the four settings' sets are merged and its Pareto front "
        "(non-dominated points of the merge) is counted by setting, by **distinct objective "
        "vectors** (12 significant digits; a vector two settings share counts for both). Two "
        "countings: the **final populations** (the paper compares the settings' final "
        "populations) and the **archives** (every genome a run evaluated). Intervals: 95 % "
        "over seeds, percentile bootstrap and Student t (with 5 seeds the bootstrap interval "
        "is about 0.63x as wide as the t-interval: read the t one); seeds pair the settings, "
        "so 50 % / 10 % is compared with each other setting by a paired t-test.",
        "",
    ]
    for counting, (per_seed, sizes) in countings.items():
        sec, _ = _count_section(counting, names, per_seed, sizes, curves)
        lines += sec
    lines += [
        "## Hypervolume over generations",
        "",
        "![hypervolume per setting](hypervolume.png)",
        "",
        "Hypervolume of the non-dominated set of everything a run evaluated up to each "
        "generation, in (formula_symmetry, log10 radius_differential / "
        f"{rep.fmt(scale)}) with reference point (0, 0): the largest log10 radius "
        "differential of any final set scales the second axis to [0, 1], so every run and "
        "setting is measured on the same axes.",
        "",
        "## Readings",
        "",
        f"- Crossover: {_reading(runs, 'crossover_reading', _GENE_CX)}; mutation: "
        f"{_reading(runs, 'mutation_reading', _GENE_MUT)}. The paper's text allows more "
        "than one reading of both (`--crossover-reading`, `--mutation-reading` of `gielis "
        "evolve`; see gielis.evolve.crossover and gielis.evolve.mutation for each reading's "
        "sentence).",
        "- Radius differential is compared in log10: it spans orders of magnitude.",
        "- Paper 000 names no parameter range for this experiment; 0-60 is used.",
        "",
        "The gallery (`gallery.html`) shows shapes from each setting's final set (seed 1).",
    ]
    return "\n".join(lines) + "\n"


_GENE_CX = ("each gene swapped with probability = the rate (the only reading of the gielis "
            "that ran it)")
_GENE_MUT = ("each gene mutated with probability = the rate, additive Gaussian step (the only "
             "reading of the gielis that ran it)")


def _single_run_line(per_seed, tally, seeds) -> str:
    """Say what one run per setting (the paper's design) would have concluded."""
    if len(seeds) < 2:
        return ("- One seed only (time ran out for more): one run per setting, as in the "
                "paper, so no interval; the verdicts above are as fragile as the paper's.")
    empty = sum(per_seed[k]["cx90-mut1"] == 0 for k in seeds)
    return (f"- One run per setting, as in the paper, would have named 50 % / 10 % the best in "
            f"{tally['cx50-mut10']} of {len(seeds)} seeds here, and would have seen 90 % / 1 % "
            f"put no point on the merged front in {empty} of {len(seeds)} seeds: a single run "
            "cannot rank these settings.")


def _reading(runs, key: str, default: str) -> str:
    """Return how the runs read an operator rate, from their own settings."""
    seen = {str(r["settings"].get(key, default)) for r in runs}
    return " / ".join(sorted(seen)) or default


def _verdicts(best: str, zero: list[str], shares: dict) -> str:
    out = []
    # settings whose share interval overlaps the best one's: not told apart by these seeds
    tied = sorted(n for n, ci in shares.items() if n != best and ci[2] >= shares[best][1])
    if best == "cx50-mut10" and not tied:
        out.append("- **Agrees**: 50 % / 10 % contributes the largest share of the merged "
                   "front, as the paper found.")
    elif best == "cx50-mut10" or "cx50-mut10" in tied:
        rivals = [n for n in [best, *tied] if n != "cx50-mut10"]
        said = ", ".join(f"{n} ({rep.ci_text(shares[n])})" for n in rivals)
        out.append(f"- **Not decided**: 50 % / 10 % ({rep.ci_text(shares['cx50-mut10'])}) "
                   f"has {'the largest' if best == 'cx50-mut10' else 'a'} mean share, but "
                   f"its interval overlaps {said}: these seeds do not tell them apart "
                   "(the paper named 50 % / 10 %).")
    else:
        out.append(f"- **Disagrees**: the largest share is {best}'s "
                   f"({rep.ci_text(shares[best])}), not 50 % / 10 %'s "
                   f"({rep.ci_text(shares['cx50-mut10'])}).")
    if "cx90-mut1" in zero:
        out.append("- **Agrees**: 90 % / 1 % puts no point on the merged front in any seed.")
    else:
        out.append(f"- **Disagrees**: 90 % / 1 % does put points on the merged front "
                   f"(share {rep.ci_text(shares['cx90-mut1'])}); the paper found none "
                   "(from one run per setting).")
    return "\n".join(out)
