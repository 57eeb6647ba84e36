"""Every committed report is rebuilt from its committed results (fast: reads files only).

An experiment folder with ``results.json`` (every run's seed, settings, final genome and
values, the code version) must hold the ``report.md`` that its report function makes from
that file, table for table. A report without one must say so at its top.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gielis.papers.interactive_report import report_text as interactive_report
from gielis.papers.moea_settings import report_text as moea_report
from gielis.papers.print_outcomes import report_text as print_outcomes_report
from gielis.papers.single_objective import report_text as single_report
from gielis.papers.sweep_report import report_text as range_sweep_report
from gielis.papers.unit_scale_report import report_text as unit_scale_report
from gielis.shapes.jsonfile import loads

ROOT = Path(__file__).resolve().parents[2] / "experiments"
#: Experiment name (``results.json``'s "experiment") -> its report, from the results alone.
REPORTS = {"unit-scale": unit_scale_report, "print-outcomes": print_outcomes_report,
           "range-sweep": range_sweep_report, "interactive-sim": interactive_report,
           "moea-settings": moea_report, "single-objective": single_report}
_RESULTS = sorted(ROOT.glob("*/results.json"))
#: Reports whose rebuild takes over ~20 s (range-sweep: 15 000 bootstrap resamples, 34 s
#: under load 8): still run, marked slow.
_SLOW = {"range-sweep"}


@pytest.mark.parametrize("path", [pytest.param(p, marks=pytest.mark.slow)
                                  if p.parent.name in _SLOW else p for p in _RESULTS],
                         ids=lambda p: p.parent.name)
def test_report_is_rebuilt_from_the_committed_results(path):
    text = path.read_text()
    json.loads(text, parse_constant=lambda c: pytest.fail(f"{path}: {c} is not JSON"))
    results = loads(text)  # (the non-finite numbers the strict writer noted, put back)
    assert results["code_version"]
    for r in results.get("runs", ()):  # seeded runs: what a reader needs to redo each
        assert {"seed", "settings", "code_version"} <= set(r), path
        assert {"genome", "final"} & set(r), path  # the final genome(s)
    for r in results.get("rows", ()):  # the paper's own shapes
        assert {"genome"} <= set(r), path
    report = REPORTS[results["experiment"]](results)
    assert report == (path.parent / "report.md").read_text()


@pytest.mark.parametrize("folder", sorted(p.parent for p in ROOT.glob("*/report.md")),
                         ids=lambda p: p.name)
def test_a_report_without_committed_results_says_so(folder):
    if (folder / "results.json").exists():
        return
    head = (folder / "report.md").read_text()[:1500]
    assert "No committed results" in head, f"{folder}/report.md"


def test_unit_scale_results_are_committed():
    assert (ROOT / "unit-scale" / "results.json") in _RESULTS


def test_range_sweep_genome_units_end_where_unit_scale_k1_does():
    # two drivers of one EP: `gielis evolve --algorithm ep` through the run store (range
    # sweep) and the formula-only pymoo loop of unit-scale at k = 1; same seed, same genome
    sweep = json.loads((ROOT / "range-sweep" / "results.json").read_text())
    k1 = {(r["range"], r["seed"]): r["genome"]
          for r in json.loads((ROOT / "unit-scale" / "results.json").read_text())["runs"]
          if r["k"] == 1 and r["equation"] == "eq5"}
    genome_runs = [r for r in sweep["runs"] if r["labels"]["units"] == "genome"]
    assert len(genome_runs) == 25
    for r in genome_runs:
        assert r["final"][0]["genome"] == k1[(r["labels"]["range"], r["seed"])], r["name"]
