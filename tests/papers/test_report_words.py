"""No committed report calls a shape a sphere that is not one: the word against the genome.

Reads the committed Markdown under experiments/ (and unit-scale's results.json); fast.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from gielis.aesthetics import radius_differential
from gielis.papers.stats import is_sphere

ROOT = Path(__file__).resolve().parents[2] / "experiments"
_GENE = re.compile(r"\b(m1|m2|n11|n12|n13|n21|n22|n23)=([-0-9.e+]+)")
#: Phrasings that claim a whole set is spheres without a count that can be checked.
_UNCHECKABLE = re.compile(r"every (?:one of )?(?:our |the )?(?:\d+ )?(?:results?|runs?|final "
                          r"shapes?) (?:is|are|ends?(?: with| at)?) (?:a )?spheres?|all spheres",
                          re.IGNORECASE)
_MARKDOWN = sorted(ROOT.glob("*/report.md")) + [ROOT / "README.md"]


def _genomes(text: str) -> list[dict]:
    """Each run of 8 genes in ``text`` as a genome, in order."""
    out, cur = [], {}
    for name, value in _GENE.findall(text):
        if name in cur:
            out.append(cur)
            cur = {}
        cur[name] = float(value)
        if len(cur) == 8:
            out.append(cur)
            cur = {}
    return [g for g in out if len(g) == 8]


def test_is_sphere_agrees_with_the_radii_of_the_formula():
    base = dict(m1=0, n11=5.3, n12=19.2, n13=0.1, m2=0, n21=3.1, n22=0.1, n23=40.0)
    cases = [base, {**base, "n13": 0.0}, {**base, "n22": 0.0}, {**base, "n23": 0.0},
             {**base, "n13": 0.0, "n23": 0.0}, {**base, "m1": 1}, {**base, "m2": 4},
             {**base, "n11": 0.1, "n13": 0.0}, {**base, "n12": 0.0}]
    for g in cases:
        ratio = radius_differential(g)
        assert is_sphere(g) == (ratio == pytest.approx(1.0, abs=1e-12)), (g, ratio)


@pytest.mark.parametrize("path", _MARKDOWN, ids=lambda p: p.parent.name + "/" + p.name)
def test_no_report_calls_a_shape_a_sphere_that_is_not_one(path):
    text = path.read_text()
    bad = _UNCHECKABLE.findall(text)
    assert not bad, f"{path}: a set called spheres without a checkable count: {bad}"
    for line in text.splitlines():
        if not line.startswith("|"):
            continue
        for cell in line.split("|"):
            if re.search(r"\bspheres?\b", cell, re.IGNORECASE) and not re.search(
                    r"not a sphere|spheres\b.*\d", cell):
                for g in _genomes(cell):
                    assert is_sphere(g), f"{path}: {cell.strip()[:120]} is not a sphere"


def test_range_sweep_sphere_counts_match_its_tables():
    text = (ROOT / "range-sweep" / "report.md").read_text()
    cols = {"genome": [], "print": []}
    for section in text.split("### Range 0-")[1:]:
        for row in section.splitlines():
            cells = row.split("|")
            if row.startswith("| ") and cells[1].strip().isdigit():
                cols["genome"] += _genomes(cells[5])
                cols["print"] += _genomes(cells[8])
    claims = re.findall(r"- \*\*(genome|print)\*\*.*?of which (\d+) of (\d+) results are spheres",
                        text)
    assert {c[0] for c in claims} == {"genome", "print"}
    for units, n, m in claims:
        assert int(m) == len(cols[units]) == 25
        assert int(n) == sum(is_sphere(g) for g in cols[units]), units


def test_readme_sphere_counts_match_the_unit_scale_results():
    text = (ROOT / "README.md").read_text()
    runs = json.loads((ROOT / "unit-scale" / "results.json").read_text())["runs"]
    claims = re.findall(r"(\d+) of (\d+) (eq5|eq2|eq3) runs end at a sphere at k = ([\d.]+)",
                        text)
    assert claims, "the README states its sphere counts from unit-scale/results.json"
    for n, m, eq, k in claims:
        rs = [r for r in runs if r["equation"] == eq and math.isclose(r["k"], float(k))]
        assert int(m) == len(rs)
        assert int(n) == sum(is_sphere(r["genome"]) for r in rs)


def test_readme_range_sweep_sphere_counts_match_its_results():
    text = " ".join((ROOT / "README.md").read_text().split())  # (claims wrap lines)
    src = json.loads((ROOT / "range-sweep" / "results.json").read_text())["report"]["src"]
    claims = re.findall(r"(genome units|print scale) (\d+) of (\d+) results are spheres", text)
    assert {c[0] for c in claims} == {"genome units", "print scale"}
    for where, n, m in claims:
        items = [i for rows in src["genome" if where == "genome units" else "print"].values()
                 for i in rows]
        assert int(m) == len(items)
        assert int(n) == sum(is_sphere(i["genome"]) for i in items), where
