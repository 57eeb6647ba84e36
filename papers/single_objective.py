"""Paper 000, Experiment 1: single-objective (1 + 100) EP on eq. 2 and on eq. 3.

Five runs per equation, 10 generations (paper 000 §3.1). The final shape of each run is
exported for printing (STL and 3MF, longest side
:data:`gielis.shapes.printsize.PRINT_SIZE_MM`) with its printability verdict, and the
report tests the paper's observation that "the large majority of the best evolved objects
had m1 and m2 values from the upper region of the search range".
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from gielis.aesthetics import printability
from gielis.aesthetics.printability import verdict
from gielis.evolve import RunConfig
from gielis.shapes import Supershape
from gielis.shapes.atomic import atomic_write
from gielis.shapes.errors import GielisError
from gielis.shapes.io import export_mesh
from gielis.shapes.jsonfile import loads
from gielis.shapes.printsize import PRINT_SIZE_MM

from . import readings
from . import report as rep
from .runs import RunSpec, parallel_map, run_all, write_results

__all__ = ["SingleSettings", "EQUATIONS", "run_single_objective", "report_text"]

#: The two equations of Experiment 1, each in genome units (the papers' own reading).
EQUATIONS = {"eq2": readings.EQ2["genome"], "eq3": readings.EQ3["genome"]}
#: Paper 000 names no range for Experiment 1; paper 001's favoured 0-60 it is.
RANGE = "0-60"
#: Mesh resolution of the exported prints.
PRINT_GRID = 96


@dataclass(frozen=True)
class SingleSettings:
    """The experiment's size: the paper's (default) or ``--quick``."""

    seeds: int = 5
    generations: int = 10
    lam: int = 100

    @classmethod
    def quick(cls, seeds: int | None = None) -> SingleSettings:
        """2 seeds × 2 generations × λ = 10 (for tests)."""
        return cls(seeds=seeds or 2, generations=2, lam=10)


def _specs(s: SingleSettings) -> list[RunSpec]:
    out = []
    for eq, cands in EQUATIONS.items():
        output = readings.resolve(cands)
        if output is None:
            raise GielisError(f"no measure for paper 000 {eq} on this install ({cands})")
        for seed in range(1, s.seeds + 1):
            cfg = RunConfig(algorithm="ep", objectives=(output,), range=RANGE, pop=s.lam,
                            generations=s.generations, seed=seed, workers=1)
            out.append(RunSpec(f"{output}-seed{seed}", cfg,
                               (("equation", eq), ("seed", seed), ("output", output))))
    return out


def _print_task(task: tuple[dict, str]) -> dict:
    """Export one genome as STL and 3MF at the print size and judge it (a worker task)."""
    genome, stem = task
    try:
        mesh = Supershape.from_dict(genome).mesh(PRINT_GRID)
    except GielisError as e:
        return {"ok": False, "verdict": f"not exported: {e}"}
    for ext in ("stl", "3mf"):
        export_mesh(mesh, Path(f"{stem}.{ext}"), size_mm=PRINT_SIZE_MM)
    report = printability(mesh)
    return {"ok": bool(report["ok"]), "verdict": verdict(report)}


def run_single_objective(out: Path, *, settings: SingleSettings | None = None,
                         workers: int = 1, say=None) -> Path:
    """Run (or resume) Experiment 1 in ``out``; write ``report.md``, prints and a gallery.

    Parameters
    ----------
    out : path
        The experiment folder (run folders in ``out/runs``, prints in ``out/prints``).
    settings : SingleSettings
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
    s = settings or SingleSettings()
    out = Path(out)
    outcomes = [o for o in run_all(_specs(s), out, workers=workers, say=say) if o.front]
    (out / "prints").mkdir(parents=True, exist_ok=True)
    tasks = [(o.front[0]["genome"], str(out / "prints" / o.spec.name)) for o in outcomes]
    prints = list(parallel_map(_print_task, tasks, workers))
    cards = []
    for o, p in zip(outcomes, prints, strict=True):
        g = o.front[0]["genome"]
        img = f"pictures/{o.spec.name}-{rep.genome_tag(g)}.png"
        p["picture"] = img if rep.picture(g, out / img) is not None else ""
        cards.append({"img": p["picture"], "caption": f"{o.spec.label('equation')}, run "
                      f"{o.spec.label('seed')}", "href": f"prints/{o.spec.name}.stl",
                      "lines": [rep.genome_text(g), p["verdict"]]})
    rep.write_gallery(out / "gallery.html", "Paper 000 Experiment 1: single-objective EP",
                      f"The final shape of each run; click a picture for its STL "
                      f"({PRINT_SIZE_MM:g} mm).", [("Final shapes", cards)])
    path = write_results(out, "single-objective", outcomes, settings=asdict(s),
                         extra={"prints": {o.spec.name: p for o, p in zip(outcomes, prints,
                                                                           strict=True)}})
    text = report_text(loads(path.read_text()))  # what a reader reads back
    return atomic_write(out / "report.md", text) or out / "report.md"


def report_text(results: dict) -> str:
    """Return ``report.md`` from the experiment's ``results.json`` alone.

    Parameters
    ----------
    results : dict
        What :func:`run_single_objective` writes: every run's labels, seed, final genome
        and fitness, and each final shape's print verdict and picture.
    """
    s = SingleSettings(**results["settings"])
    hi = float(RANGE.split("-")[1])
    rows, upper, prints = [], {}, []
    for r in results["runs"]:
        if not r["final"]:
            continue
        g, lab, name = r["final"][0]["genome"], r["labels"], r["name"]
        p = results["prints"][name]
        prints.append(p)
        eq = lab["equation"]
        upper.setdefault(eq, []).append(g["m1"] > hi / 2 and g["m2"] > hi / 2)
        fit = next(iter(r["final"][0]["objectives"].values()))
        img = f'<img src="{p["picture"]}" width="96">' if p.get("picture") else ""
        files = f"[STL](prints/{name}.stl), [3MF](prints/{name}.3mf)"
        rows.append([eq, lab["seed"], rep.genome_text(g), img, rep.fmt(fit),
                     "yes" if p["ok"] else "no", p["verdict"], files])
    wall = sum(r.get("seconds") or 0.0 for r in results["runs"])
    return _text(s, rows, upper, prints, hi, wall, results["code_version"])


def _text(s, rows, upper, prints, hi, wall, version) -> str:
    n_ok = sum(p["ok"] for p in prints)
    lines = [
        "# Paper 000, Experiment 1: single-objective evolution",
        "",
        f"(1 + {s.lam}) EP, {s.generations} generations, {s.seeds} runs per equation, range "
        f"{RANGE} (the paper names none), maximizing eq. 2 "
        f"(`{readings.resolve(EQUATIONS['eq2'])}`) and eq. 3 in the power reading, log10 "
        f"(`{readings.resolve(EQUATIONS['eq3'])}`), both in genome units. Summed run time "
        f"{wall:.0f} s on a shared 2-core machine, code {version}. Each final shape is in "
        f"`prints/` as STL and 3MF, {PRINT_SIZE_MM:g} mm on its longest side. Every figure is "
        "in `results.json`, from which a test rebuilds this report.",
        "",
        rep.md_table(["equation", "run", "parameters", "shape", "fitness", "printable",
                      "print verdict", "files"], rows),
        "",
        f"{n_ok} of {len(prints)} final shapes pass every print check at {PRINT_SIZE_MM:g} mm.",
        "",
        "## Against the paper",
        "",
    ]
    why = {"eq2": "eq. 2 divides by m1 + m2 + 1, so a sound EP keeps m small.",
           "eq3": "eq. 3 divides by m1 + m2 + 1 too (−log10(m1 + m2 + 1) in log space): "
                  "once |n22 − n23| reaches the range's width, lowering m is all that is "
                  "left to gain."}
    for eq, flags in upper.items():
        k = int(np.sum(flags))
        lines.append(f"- {eq}: {k} of {len(flags)} final shapes have both m1 and m2 in the "
                     f"upper half of the range (> {hi / 2:g}). The paper: \"the large majority "
                     "... had m1 and m2 values from the upper region\" — "
                     + ("agrees." if k > len(flags) / 2 else f"disagrees: {why[eq]}"))
    return "\n".join(lines) + "\n"
