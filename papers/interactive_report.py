"""Experiment 3's report: the simulated person's ratings, the faces, the taste, the assist.

Every figure is read back from the run folders (``sim-generations.json`` and the
session's ``summary.json``), so the report can be rebuilt at any time from what is on
disk. Intervals are 95 % percentile bootstrap over seeds; a difference between two
settings (or between a run's first and last generation) is taken per seed first (the
same seed starts from the same random generation), then bootstrapped.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.stats import spearmanr

from gielis.interactive.work import thumb_path
from gielis.shapes.atomic import atomic_write
from gielis.shapes.jsonfile import read_json, write_json

from . import report as rep
from .runs import code_version
from .stats import bootstrap_ci
from .sweep_report import verdict

__all__ = ["write_report", "run_facts", "setting_name", "spearman"]

PICTURES = "pictures"
#: Shapes per gallery section at most.
_CARDS = 12


def setting_name(rater: str, assist: bool) -> str:
    """``"faces"`` or ``"faces --assist"``: a rater and assist setting as the report names it."""
    return f"{rater} --assist" if assist else rater


def spearman(a, b) -> float:
    """Spearman's rho of two sequences; NaN when either is constant or too short.

    Examples
    --------
    >>> spearman([1, 2, 3], [10, 20, 35]), spearman([1, 1, 1], [1, 2, 3])
    (1.0, nan)
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    if len(a) < 3 or np.ptp(a) == 0 or np.ptp(b) == 0:
        return math.nan
    return float(spearmanr(a, b).statistic)


def _finite(xs) -> list[float]:
    return [float(x) for x in xs if x is not None and math.isfinite(x)]


def _mean(xs) -> float:
    v = _finite(xs)
    return float(np.mean(v)) if v else math.nan


def _ahead(row: dict | None) -> float:
    """Rank correlation of the taste's predictions for a generation with its true ratings."""
    if row is None or not row.get("predicted"):
        return math.nan
    # predictions a hundredth of a point apart are the same prediction (a GP fallen back to
    # its mean differs only by rounding): ranked as ties, not as noise
    return spearman(np.round(row["predicted"], 2), row["rating"])


def _taste_at(run, milestones, by_gen) -> dict[int, dict]:
    """Return the taste's figures once it had learned from at least each milestone's ratings."""
    out = {}
    history = run.summary.get("taste", [])
    for m in milestones:
        t = next((t for t in history if t["n"] >= m), None)
        if t is None and m == milestones[-1] and history:
            t = history[-1]  # the run's end: fewer when shapes could not be made or --assist
        if t is None:
            out[m] = {"n": math.nan, "cv": math.nan, "ahead": math.nan}
            continue
        cv = math.nan if t["spearman"] is None else float(t["spearman"])
        out[m] = {"n": t["n"], "cv": cv, "ahead": _ahead(by_gen.get(t["generation"] + 1))}
    return out


def _model_errors(rows) -> list[float]:
    errs = []
    for r in rows:
        for i, given in r["model"].items():
            if int(i) in r["idx"]:
                errs.append(abs(given - r["rating"][r["idx"].index(int(i))]))
    return errs


def run_facts(run, milestones) -> dict:
    """Return the figures of one simulated session that the report compares.

    Parameters
    ----------
    run : SimRun
        A finished session (its ``rows`` and ``summary``).
    milestones : tuple of int
        Ratings after which the taste is judged.
    """
    rows = run.rows
    by_gen = {r["generation"]: r for r in rows}
    ratings = [x for r in rows for x in r["rating"]]
    faces = [math.nan if x is None else x for r in rows for x in r["faces"]]
    errs = _model_errors(rows)
    front = run.summary.get("front", [])
    front_r = [m["objectives"].get("rating", math.nan) for m in front]
    front_f = [m["objectives"].get("faces", math.nan) for m in front]
    return {
        "mean_rating": [_mean(r["rating"]) for r in rows],
        "mean_faces": [_mean(r["faces"]) for r in rows],
        "first": _mean(rows[0]["rating"]), "last": _mean(rows[-1]["rating"]),
        "faces_first": _mean(rows[0]["faces"]), "faces_last": _mean(rows[-1]["faces"]),
        "rho_faces": spearman(ratings, faces),
        "best": max(_finite(x for r in rows for x in r["value"]), default=math.nan),
        "last_value": _mean(rows[-1]["value"]),
        "asked": int(run.summary.get("ratings_asked", 0)),
        "model_rated": sum(len(r["model"]) for r in rows),
        "model_err": float(np.mean(errs)) if errs else math.nan,
        "taste": _taste_at(run, milestones, by_gen),
        "ahead_all": _mean([_ahead(by_gen.get(g)) for g in sorted(by_gen)[1:]]),
        "front": len(front),
        "front_rating": (min(front_r, default=math.nan), max(front_r, default=math.nan)),
        "front_faces": (min(front_f, default=math.nan), max(front_f, default=math.nan)),
        "seconds": run.seconds,
    }


def _paired(a: dict[int, float], b: dict[int, float]) -> tuple[float, float, float]:
    """``b - a`` per seed (seeds present in both), with its bootstrap interval."""
    return bootstrap_ci([b[k] - a[k] for k in sorted(set(a) & set(b))])


def _groups(sims, s) -> dict[tuple[str, bool], dict[int, dict]]:
    """(rater, assist) -> seed -> the run's facts."""
    out: dict[tuple[str, bool], dict[int, dict]] = {}
    for run in sims:
        out.setdefault((run.spec.rater, run.spec.assist), {})[run.spec.seed] = \
            run_facts(run, s.milestones)
    return out


def _col(by_seed: dict[int, dict], key: str) -> dict[int, float]:
    return {k: f[key] for k, f in by_seed.items()}


# --- tables -------------------------------------------------------------------------------
def _rise_rows(groups) -> tuple[list[list], dict]:
    rows, found = [], {}
    for (rater, assist), by_seed in groups.items():
        d = _paired(_col(by_seed, "first"), _col(by_seed, "last"))
        rose = sum(f["last"] > f["first"] for f in by_seed.values())
        found[(rater, assist)] = d
        rows.append([setting_name(rater, assist), len(by_seed),
                     rep.ci_text(bootstrap_ci(_col(by_seed, "first").values())),
                     rep.ci_text(bootstrap_ci(_col(by_seed, "last").values())), rep.ci_text(d),
                     f"{rose}/{len(by_seed)}", _rises(d)])
    return rows, found


def _rises(ci) -> str:
    v = verdict(ci)
    return {"agrees": "rises", "disagrees": "falls", "no clear difference": "no clear change",
            "not measurable": "one seed: no interval"}[v]


def _rise_sentence(ci) -> str:
    v = verdict(ci)
    if v == "not measurable":
        return "one seed only, so no interval and no verdict"
    return {"agrees": "the rating rises", "disagrees": "the rating falls",
            "no clear difference": "no clear change"}[v]


def _faces_rows(groups) -> tuple[list[list], dict]:
    rows, rho = [], {}
    for (rater, assist), by_seed in groups.items():
        d = _paired(_col(by_seed, "faces_first"), _col(by_seed, "faces_last"))
        rho[(rater, assist)] = (bootstrap_ci(_col(by_seed, "rho_faces").values()), d)
        fr = [f["front_rating"] for f in by_seed.values()]
        ff = [f["front_faces"] for f in by_seed.values()]
        rows.append([setting_name(rater, assist), rep.ci_text(rho[(rater, assist)][0]),
                     rep.ci_text(bootstrap_ci(_col(by_seed, "faces_first").values())),
                     rep.ci_text(bootstrap_ci(_col(by_seed, "faces_last").values())),
                     rep.ci_text(d), rep.ci_text(bootstrap_ci(_col(by_seed, "front").values())),
                     f"{rep.fmt(np.nanmean([a for a, _ in fr]))}–"
                     f"{rep.fmt(np.nanmean([b for _, b in fr]))}",
                     f"{rep.fmt(np.nanmean([a for a, _ in ff]))}–"
                     f"{rep.fmt(np.nanmean([b for _, b in ff]))}"])
    return rows, rho


def _taste_rows(groups, milestones) -> tuple[list[list], dict]:
    rows, found = [], {}
    for (rater, assist), by_seed in groups.items():
        for m in milestones:
            t = [f["taste"][m] for f in by_seed.values()]
            reached = [x for x in t if math.isfinite(x["n"])]
            cv = bootstrap_ci([x["cv"] for x in reached])
            ahead = bootstrap_ci([x["ahead"] for x in reached])
            found[(rater, assist, m)] = (cv, ahead)
            when = f"{m} (or the run's end)" if m == milestones[-1] else m
            rows.append([setting_name(rater, assist), when, f"{len(reached)}/{len(t)}",
                         rep.fmt(_mean([x["n"] for x in reached])), rep.ci_text(cv),
                         rep.ci_text(ahead) if m != milestones[-1] or
                         math.isfinite(ahead[0]) else "— (no generation follows)"])
        allg = bootstrap_ci(_col(by_seed, "ahead_all").values())
        found[(rater, assist, "all")] = allg
        rows.append([setting_name(rater, assist), "every generation", "", "", "",
                     rep.ci_text(allg)])
    return rows, found


def _assist_rows(groups, raters) -> tuple[list[list], dict]:
    rows, found = [], {}
    for rater in raters:
        plain, helped = groups.get((rater, False), {}), groups.get((rater, True), {})
        cells, diffs = [rater], {}
        for key in ("asked", "best", "last_value"):
            a, b = _col(plain, key), _col(helped, key)
            diffs[key] = _paired(a, b)
            cells += [rep.ci_text(bootstrap_ci(a.values())),
                      rep.ci_text(bootstrap_ci(b.values())), rep.ci_text(diffs[key])]
        cells += [rep.ci_text(bootstrap_ci(_col(helped, "model_rated").values())),
                  rep.ci_text(bootstrap_ci(_col(helped, "model_err").values()))]
        found[rater] = diffs
        rows.append(cells)
    return rows, found


# --- plots and pictures -------------------------------------------------------------------
def _band(curves: list[list[float]]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = min(len(c) for c in curves)
    a = np.array([c[:n] for c in curves], float)
    cis = [bootstrap_ci(a[:, g]) for g in range(n)]
    return (np.array([c[0] for c in cis]), np.array([c[1] for c in cis]),
            np.array([c[2] for c in cis]))


def _plot(groups, rater: str, key: str, ylabel: str, path: Path) -> None:
    fig, ax = rep.plt.subplots(figsize=(6.5, 3.8))
    for (r, assist), by_seed in groups.items():
        if r != rater and rater != "*":
            continue
        mean, lo, hi = _band([f[key] for f in by_seed.values()])
        g = np.arange(1, len(mean) + 1)
        n = len(by_seed)
        ax.plot(g, mean, marker="o", linestyle="--" if assist else "-",
                label=f"{setting_name(r, assist)} ({n} seed{'s' if n != 1 else ''})")
        if np.isfinite(lo).any():
            ax.fill_between(g, lo, hi, alpha=0.15)
    ax.set_xlabel("generation")
    ax.set_ylabel(ylabel)
    ax.xaxis.get_major_locator().set_params(integer=True)
    if key == "mean_rating":
        ax.set_ylim(1, 10)
    who = "every rater" if rater == "*" else f"rater {rater}"
    ax.set_title(f"Paper 000 Experiment 3, {who} (band: 95 % bootstrap over seeds)",
                 fontsize=9)
    ax.legend(fontsize=8)
    rep.save_figure(fig, path)


def _copy_picture(run, generation: int, idx: int, out: Path) -> str:
    src = thumb_path(run.run_dir, generation, idx)
    rel = f"{PICTURES}/{run.spec.name}-g{generation:03d}-{idx:02d}.png"
    dst = out / rel
    # copied again when it differs: a rerun's shape at the same place is another shape
    if src.is_file() and (not dst.exists() or dst.read_bytes() != src.read_bytes()):
        atomic_write(dst, src.read_bytes())
    return rel if dst.exists() else ""


def _where(run, genome: dict) -> tuple[int, int] | None:
    """Return (generation, idx) at which a session first showed ``genome``."""
    key = {k: round(float(v), 9) for k, v in genome.items()}
    for r in run.rows:
        for i, g in zip(r["idx"], r["genomes"], strict=True):
            if {k: round(float(v), 9) for k, v in g.items()} == key:
                return r["generation"], i
    return None


def _gallery(out: Path, sims) -> None:
    first = [r for r in sims if r.spec.seed == min(x.spec.seed for x in sims)]
    sections = []
    if first:
        run, row = first[0], first[0].rows[0]
        cards = [{"img": _copy_picture(run, row["generation"], i, out),
                  "caption": f"shape {i + 1}", "lines": [f"faces {rep.fmt(f)}"]}
                 for i, f in zip(row["idx"], row["faces"], strict=True)]
        sections.append((f"Generation 1 of seed {run.spec.seed} (the same random start for "
                         "every setting)", cards))
    for run in first:
        name = setting_name(run.spec.rater, run.spec.assist)
        cards = []
        for m in run.summary.get("front", [])[:_CARDS]:
            at = _where(run, m["genome"])
            if at is None:
                continue
            cards.append({"img": _copy_picture(run, *at, out),
                          "caption": f"generation {at[0]}, shape {at[1] + 1}",
                          "lines": [f"rating {rep.fmt(m['objectives'].get('rating'))}, faces "
                                    f"{rep.fmt(m['objectives'].get('faces'))}"]})
        sections.append((f"{name}: final Pareto front, seed {run.spec.seed} "
                         f"({len(run.summary.get('front', []))} shapes)", cards))
        last = run.rows[-1]
        cards = [{"img": _copy_picture(run, last["generation"], i, out),
                  "caption": f"shape {i + 1}",
                  "lines": [f"{run.spec.rater} {rep.fmt(v)} (rating {r}), faces {rep.fmt(f)}"]}
                 for i, v, r, f in zip(last["idx"], last["value"], last["rating"],
                                       last["faces"], strict=True)]
        sections.append((f"{name}: generation {last['generation']}, seed {run.spec.seed}",
                         cards))
    rep.write_gallery(out / "gallery.html", "Paper 000 Experiment 3: interactive evolution, a "
                      "measure as the person",
                      "The donuts each simulated person saw first and last, and each "
                      "session's final Pareto front (its rating against U + V faces).",
                      sections)


# --- the report ---------------------------------------------------------------------------
def compact_results(s, sims, *, missing: list[str] = ()) -> dict:
    """Return the experiment's ``results.json``: every session's seed, settings and rows.

    Each session's per-generation rows (genomes shown, the rater's values and ratings, the
    faces, the taste's predictions and the ratings it gave), its learned-taste history,
    final front and question count: all :func:`report_text` reads.

    Parameters
    ----------
    s : InteractiveSettings
        The settings run.
    sims : list of SimRun
        The finished sessions.
    missing : list of str
        Sessions of the experiment that did not finish.
    """
    import dataclasses  # (the settings as a plain dict)

    version = code_version()
    runs = [{"name": r.spec.name, "rater": r.spec.rater, "assist": r.spec.assist,
             "seed": r.spec.seed, "settings": r.spec.config.to_dict(),
             "genome": [m["genome"] for m in r.summary.get("front", [])],
             "rows": r.rows,
             "summary": {"taste": r.summary.get("taste", []),
                         "front": [{"genome": m["genome"], "objectives": m["objectives"]}
                                   for m in r.summary.get("front", [])],
                         "ratings_asked": r.summary.get("ratings_asked", 0)},
             "seconds": r.seconds, "code_version": version} for r in sims]
    return {"experiment": "interactive-sim", "code_version": version,
            "settings": dataclasses.asdict(s), "missing": list(missing), "runs": runs}


def _unpack(results: dict):
    from types import SimpleNamespace  # (the sessions as the report reads them)

    from .interactive_sim import InteractiveSettings  # (a cycle at module level)

    st = dict(results["settings"])
    st["raters"] = tuple(st["raters"])
    s = InteractiveSettings(**st)
    sims = [SimpleNamespace(spec=SimpleNamespace(name=r["name"], rater=r["rater"],
                                                 assist=r["assist"], seed=r["seed"]),
                            rows=r["rows"], summary=r["summary"], seconds=r["seconds"],
                            run_dir=None) for r in results["runs"]]
    return s, sims


def report_text(results: dict) -> str:
    """Return ``report.md`` from the experiment's ``results.json`` alone.

    Parameters
    ----------
    results : dict
        :func:`compact_results`, as read back.
    """
    s, sims = _unpack(results)
    missing = results.get("missing", [])
    groups = _groups(sims, s)
    wall = sum(r.seconds or 0.0 for r in sims)
    rise, rise_ci = _rise_rows(groups)
    faces, rho = _faces_rows(groups)
    taste, taste_ci = _taste_rows(groups, s.milestones)
    assist, assist_ci = _assist_rows(groups, s.raters)
    wall = sum(r.seconds or 0.0 for r in sims)
    lines = _setting_lines(s, len(sims), wall, results) + _missing_lines(missing) + [
        "## Does the simulated person's rating rise?", "",
        "The rating every shape of a generation gets from the rater (what the person would "
        "have said; with `--assist` the model gives some of the ratings pymoo sees, but the "
        "table counts the rater's own), averaged over the generation, first against last "
        "generation.", "",
        rep.md_table(["setting", "seeds", "generation 1 mean", f"generation {s.generations} "
                      "mean", "last − first", "runs where it rose", ""], rise), "",
        *[f"![mean rating per generation, rater {r}](rating-{r}.png)" for r in s.raters], "",
        "## The trade-off with faces", "",
        "Paper 000 (§4.3): \"the majority of the human designers tended to give higher "
        "scores to objects with higher number of faces\", so \"a high number of faces tend "
        "to produce 3D objects that were more appealing\". Measured here: Spearman's rho "
        "between the rating and U + V over every shape a session showed, and the faces of "
        f"the generations (the second objective {'maximizes' if s.faces == 'max' else 'minimizes'}"
        " them).", "",
        rep.md_table(["setting", "rho(rating, faces)", "faces, generation 1",
                      f"faces, generation {s.generations}", "last − first",
                      "final front size", "front's ratings", "front's faces"], faces), "",
        "![mean faces per generation](faces.png)", "",
        "## The learned taste", "",
        "Cross-validated rho: the figure the page shows after each generation (5 folds, "
        "kernel fitted on all ratings). Ahead rho: Spearman between the model's predictions "
        "for the next generation, made before its ratings, and the rater's ratings of it. "
        "With `--assist` the model learns only from the ratings the rater gave, so it "
        "reaches a milestone later or not at all (\"reached\": runs that got there); the "
        "last row of each setting is the run's end, whatever the ratings learned from.", "",
        rep.md_table(["setting", "after ratings", "reached", "ratings learned from",
                      "cross-validated rho", "ahead rho"], taste), "",
        "## What `--assist` saves", "",
        "Paired by seed (the same seed shows the same first generation). Questions: ratings "
        "the rater was asked for. Best: the best rater value of any shape shown; last: the "
        "mean rater value of the last generation.", "",
        rep.md_table(["rater", "questions", "with --assist", "difference", "best", "with "
                      "--assist", "difference", "last generation mean", "with --assist",
                      "difference", "shapes the model rated", "its mean abs. error (points)"],
                     assist), "",
    ]
    lines += _conclusions(s, rise_ci, rho, taste_ci, assist_ci)
    lines += ["The gallery (`gallery.html`) shows seed 1's first generation, and each "
              "setting's last generation and final Pareto front.", ""]
    return "\n".join(lines) + "\n"


def write_report(out: Path, s, sims, *, missing: list[str] = ()) -> Path:
    """Write ``results.json``, ``report.md``, its plots and ``gallery.html`` into ``out``.

    Parameters
    ----------
    out : path
        The experiment folder.
    s : InteractiveSettings
        The settings run.
    sims : list of SimRun
        The finished sessions.
    missing : list of str
        Sessions of the experiment that did not finish (named in the report).
    """
    out = Path(out)
    groups = _groups(sims, s)
    for rater in s.raters:
        _plot(groups, rater, "mean_rating", "mean rating of the generation (1-10)",
              out / f"rating-{rater}.png")
    _plot(groups, "*", "mean_faces", "mean faces U + V of the generation", out / "faces.png")
    _gallery(out, sims)
    path = write_json(out / "results.json", compact_results(s, sims, missing=missing),
                      indent=None)
    text = report_text(read_json(path))
    return atomic_write(out / "report.md", text) or out / "report.md"


def _missing_lines(missing) -> list[str]:
    if not missing:
        return []
    return [f"**{len(missing)} session(s) did not finish** (their worker died) and are left "
            f"out: {', '.join(missing)}. Run the same command again to resume them.", ""]


def _setting_lines(s, n_runs: int, wall: float, results: dict) -> list[str]:
    versions = sorted({r["code_version"] for r in results["runs"]})
    return [
        "# Paper 000, Experiment 3: interactive evolution, a measure as the person", "",
        "Paper 000's setting (§3.3): the **donut** genome (15 parameters, **13 evolved**, the "
        "two Boolean wrap flags fixed), genes initialized at random, **10 generations** at "
        "the paper's size (this run: "
        f"{s.generations}), two objectives: the person's **rating** (1-10, maximized) and "
        + ("the **number of faces U + V** (eq. 4; **maximized**: the reading in which the "
           "objective agrees with the paper's raters, who \"tended to give higher scores to "
           "objects with higher number of faces\"; the paper does not say which way it "
           "points). " if s.faces == "max" else
           "the **number of faces U + V** (eq. 4; minimized, `gielis interactive`'s reading: a "
           "rating must earn its faces; the paper does not say which way it points, and "
           "`--faces max` runs the other). ") + "The paper gives no population size: "
        f"`gielis interactive`'s default 9 (one 3 × 3 page) at the paper's size (this run: "
        f"{s.pop} shapes per generation). NSGA-II as ask and tell "
        "(`gielis.interactive.Session`).", "",
        "The person is simulated: a measure rates every shape through the same path as a "
        "person's ratings (`gielis interactive --rater MEASURE`), on a scale fixed from the "
        "first generation (its lowest value 1, its highest 10). Raters: "
        + ", ".join(f"`{r}`" for r in s.raters)
        + " — `faces` (U + V, what the paper's raters preferred) is not among the learned "
        "taste's features, `view_complexity` is. Each rater runs without and with "
        "`--assist` (the learned taste rates a shape itself once it has learned from "
        f"≥ {s.assist_min} ratings with cross-validated rho ≥ 0.5 and is sure of it: "
        "standard deviation below 0.75 points), "
        f"{s.seeds} seed{'s' if s.seeds != 1 else ''} each: {n_runs} sessions, summed run "
        f"time {wall:.0f} s; code {', '.join(versions)}. Every session's seed, settings, "
        "shapes, ratings and learned taste are in `results.json`, from which a test "
        "rebuilds this report (tests/papers/test_results_recompute.py). Intervals: 95 % "
        "bootstrap over seeds (with 5 seeds a percentile bootstrap is about 0.63x as wide "
        "as a t-interval).", "",
    ]


def _agree_faces(ci) -> str:
    v = verdict(ci)
    return {"agrees": "also gives more faces higher ratings: agrees with the paper",
            "disagrees": "gives more faces lower ratings: disagrees with the paper",
            "no clear difference": "shows no clear preference for faces either way: neither "
                                   "agrees nor disagrees with the paper",
            "not measurable": "cannot be judged from one seed (no interval)"}[v]


def _vs_zero(ci) -> str:
    return {"agrees": "higher with --assist", "disagrees": "lower with --assist",
            "no clear difference": "no clear difference",
            "not measurable": "one seed: no interval"}[verdict(ci)]


def _conclusions(s, rise_ci, rho, taste_ci, assist_ci) -> list[str]:
    lines = ["## Conclusions", ""]
    for (rater, assist), d in rise_ci.items():
        lines.append(f"- With `{setting_name(rater, assist)}` the simulated person's mean "
                     f"rating changes by {rep.ci_text(d)} points from the first to the last "
                     f"generation: {_rise_sentence(d)}.")
    for (rater, assist), (ci, d) in rho.items():
        moved = (f"The shapes shown changed by {rep.ci_text(d)} faces from the first to the "
                 "last generation")
        if rater == "faces":
            lines.append(f"- `{setting_name(rater, assist)}`: rho(rating, faces) "
                         f"{rep.ci_text(ci)} holds by construction (the rating is the faces), "
                         "so it says nothing about the paper's finding. " + moved
                         + (": the rating and the second objective (faces maximized) both "
                            "pull the faces up, so there is no trade-off to span."
                            if s.faces == "max" else
                            ": the rating pulls the faces up while the second objective pulls "
                            "them down, and the final front spans the whole trade-off."))
        else:
            lines.append(f"- `{setting_name(rater, assist)}`: rho(rating, faces) "
                         f"{rep.ci_text(ci)}: a person who rates by {rater} "
                         f"{_agree_faces(ci)}. " + moved + ".")
    m = s.milestones
    for rater in s.raters:
        cv, ahead = taste_ci.get((rater, False, m[1]), ((math.nan,) * 3,) * 2)
        allg = taste_ci.get((rater, False, "all"), (math.nan,) * 3)
        lines.append(f"- The learned taste of a `{rater}` person, after {m[1]} ratings: "
                     f"cross-validated rho {rep.ci_text(cv)}, ahead rho {rep.ci_text(ahead)} "
                     f"(over every generation {rep.ci_text(allg)}).")
    for rater, d in assist_ci.items():
        est, lo, hi = d["asked"]
        fewer = (f"{rep.ci_text((-est, -hi, -lo))} fewer questions" if est <= 0 else
                 f"{rep.ci_text(d['asked'])} more questions")
        lines.append(f"- `--assist` with the `{rater}` rater asked {fewer} than without it "
                     f"for the same seeds; the best value found "
                     f"changes by {rep.ci_text(d['best'])} ({_vs_zero(d['best'])}) and the "
                     f"last generation's mean by {rep.ci_text(d['last_value'])} "
                     f"({_vs_zero(d['last_value'])}).")
    return lines + [""]
