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

from pathlib import Path

from gielis.shapes import Supershape
from gielis.shapes.atomic import atomic_write
from gielis.shapes.jsonfile import write_json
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
    import gielis.aesthetics as aesthetics  # (the measures: heavy, loaded when the experiment runs)
    from gielis.aesthetics.printability import verdict  # (as above)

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
    from .runs import code_version  # (git and package versions, at write time)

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
    write_json(out / "results.json", results, indent=1)
    path = out / "report.md"
    atomic_write(path, report_text(results))
    return path


def why(row: dict) -> str:
    """One sentence on why the check and the paper agree or not, from the row's facts.

    Parameters
    ----------
    row : dict
        A row of ``results.json``.
    """
    v, m = row["verdict"], row["genome"]["m1"] + row["genome"]["m2"]
    if row["ok"] == row["paper_printed"]:
        return "both say it prints" if row["ok"] else "both say it does not print"
    if not row["paper_printed"]:
        return ("the check rescales the longest side to 60 mm (" + v.split(" at ")[-1] + ", "
                f"{rep.fmt(row['extent_ratio'])}:1); the paper's program exported it at its own, "
                "larger size (\"too big ... incomplete\"), a build-volume limit the check "
                "does not model")
    parts = []
    if "wall" in v:
        parts.append(f"its thinnest wall at 60 mm ({v.split(' wall')[0].split(': ')[-1]}) is "
                     f"under the check's nozzle minimum (m1 + m2 = {m}); a slicer drops or "
                     "fuses features that thin, and the paper gives neither its print size "
                     "nor whether they survived")
    if "supports" in v:
        parts.append("it needs supports, which the UP! software adds by default")
    return "; ".join(parts) or v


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
              "agree" if r["ok"] == r["paper_printed"] else "**disagree**", why(r)]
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
                      "longest / shortest side", "", "why"], table),
        "",
        f"The check agrees with the paper on {agree} of {len(rows)}. The paper printed on an "
        "UP! printer through its own software at a size it does not give; gielis checks "
        "every shape at 60 mm on its longest side with a 0.4 mm nozzle, so a disagreement "
        "is the check's limits (no build volume, one fixed size) or the paper's printer and "
        "slicer (larger prints, supports, features lost unremarked), as each row says.",
        "",
        "Each row's sentence from the paper:",
        "",
    ] + [f"- 0-{r['range']} run {r['run']}: {r['paper_says']}" for r in rows] + [""]
    return "\n".join(lines)
