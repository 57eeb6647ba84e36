"""The print outcomes paper 001 reports, beside gielis's print checks, each with why.

Paper 001 states the print outcome of seven of its 25 shapes: Table I run 5 "could not be
printed out" (§IV), and six were printed (Figs. 2-6: Table I runs 3 and 1, Table II run 2,
Table IV run 3, Table III runs 2 and 4). Each is meshed for export
(:func:`gielis.shapes.mesh_for` ``"export"``), checked at 60 mm
(:func:`gielis.aesthetics.printability`), and its facts (extent ratio, thinnest wall,
support share, parts) kept in ``results.json``; the report sets the paper's outcome beside
the verdict. The paper printed on an UP! printer from its own slicer ("UP! Print
preview"), at a size it does not give, so where the two disagree the reasons can be the
check's limits or the paper's printer and scale.
"""

from __future__ import annotations

import json
from pathlib import Path

from gielis.shapes import Supershape
from gielis.shapes.atomic import atomic_write
from gielis.shapes.sampling import mesh_for

from . import report as rep
from .paper001 import TABLES, paper_table

__all__ = ["PAPER_OUTCOMES", "run_print_outcomes", "report_text"]

#: (range, run) -> (printed?, where the paper says so).
PAPER_OUTCOMES = {
    (20, 5): (False, "§IV: \"when it is brought into the 3D printing software the object could "
                     "not be printed out ... the object itself were rather too big and becomes "
                     "incomplete\""),
    (20, 3): (True, "Fig. 2: \"3D object printed out from {0 – 20} run no.3\""),
    (20, 1): (True, "Fig. 3: \"printed out from {0 – 20} run no.1\""),
    (40, 2): (True, "Fig. 3 (second): \"printed out from {0 – 40} run no.2\""),
    (120, 3): (True, "Fig. 4: \"printed out from {0 – 120} run no.3\""),
    (60, 2): (True, "Fig. 5: \"printed out from {0 – 60} run no.2\""),
    (60, 4): (True, "Fig. 6: \"printed out from {0 – 60} run no.4\""),
}


def _facts(genome: dict) -> dict:
    import gielis.aesthetics as aesthetics
    from gielis.aesthetics.printability import verdict

    mesh = mesh_for(Supershape.from_dict(genome), "export")
    report = aesthetics.printability(mesh)
    ext = sorted(float(e) for e in mesh.extents)
    keep = {k: v for k, v in report.items()
            if isinstance(v, bool | int | float | str) and k != "ok"}
    return {"ok": bool(report["ok"]), "verdict": verdict(report),
            "extent_ratio": ext[-1] / ext[0] if ext[0] > 0 else None, "checks": keep}


def run_print_outcomes(out: Path, *, say=None) -> Path:
    """Check the seven shapes and write ``results.json`` and ``report.md`` into ``out``.

    Parameters
    ----------
    out : path
        The experiment folder.
    say : callable(str), optional
        Progress lines.
    """
    from .unit_scale import code_version

    out = Path(out)
    rows = []
    for (hi, run), (printed, where) in PAPER_OUTCOMES.items():
        g = paper_table(hi)[run - 1]
        if say:
            say(f"0-{hi} run {run}")
        rows.append({"range": hi, "run": run, "genome": g, "paper_printed": printed,
                     "paper_says": where, **_facts(g)})
        rep.picture(g, out / f"pictures/paper-range{hi}-run{run}.png", size=128)
    results = {"experiment": "print-outcomes", "code_version": code_version(), "rows": rows}
    atomic_write(out / "results.json", json.dumps(results, indent=1, allow_nan=False))
    path = out / "report.md"
    atomic_write(path, report_text(results))
    return path


def report_text(results: dict) -> str:
    """Return the report's Markdown from the parsed ``results.json`` alone.

    Parameters
    ----------
    results : dict
        What :func:`run_print_outcomes` writes.
    """
    rows = results["rows"]
    agree = sum(r["ok"] == r["paper_printed"] for r in rows)
    table = [[f"0-{r['range']} run {r['run']} (Table {TABLES[r['range']]})",
              f'<img src="pictures/paper-range{r["range"]}-run{r["run"]}.png" width="96">',
              rep.genome_text(r["genome"]),
              "printed" if r["paper_printed"] else "could not be printed",
              ("passes" if r["ok"] else "fails") + f": {r['verdict']}",
              rep.fmt(r["extent_ratio"]),
              "agree" if r["ok"] == r["paper_printed"] else "**disagree**"]
             for r in rows]
    lines = [
        "# Paper 001's print outcomes beside gielis's print checks",
        "",
        "The seven shapes whose print outcome paper 001 states, meshed for export and checked "
        "at 60 mm on the longest side (`gielis.aesthetics.printability`: closed, walls against "
        "the nozzle, supports, stable, one part). Code " + results["code_version"] + "; every "
        "figure is in `results.json`, from which a test rebuilds this report.",
        "",
        rep.md_table(["shape", "picture", "parameters", "paper", "gielis at 60 mm",
                      "longest / shortest side", ""], table),
        "",
        f"The check agrees with the paper on {agree} of {len(rows)}.",
        "",
        "Where they disagree: the paper printed on an UP! printer through its own slicer at a "
        "size it does not give, and says of Table I run 5 that it was \"too big and becomes "
        "incomplete due to constrain of the 3D environments\" and \"long instead of big\": "
        "a scale problem of its printer's volume, not a defect of the shape, which gielis "
        "rescales to 60 mm before checking. A shape the paper printed that the check fails "
        "is one whose walls or supports gielis judges at 60 mm with a 0.4 mm nozzle; the "
        "paper's prints may have been larger, supported by the slicer, or printed with "
        "defects it does not show.",
        "",
        "Each row's sentence from the paper:",
        "",
    ] + [f"- 0-{r['range']} run {r['run']}: {r['paper_says']}" for r in rows] + [""]
    return "\n".join(lines)
