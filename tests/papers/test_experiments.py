"""The papers' experiments in their --quick form: reports, tables, files, resumption."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import trimesh

from gielis.cli.main import main
from gielis.papers.moea_settings import merged_front_counts
from gielis.papers.report import genome_tag
from gielis.papers.stats import (
    bootstrap_ci,
    d2_descriptor,
    diversity_ci,
    shape_distance,
    solidity,
)
from gielis.shapes import Supershape, load_mesh
from gielis.shapes.presets import PRESETS

_GENE = re.compile(r"(m1|m2|n11|n12|n13|n21|n22|n23)=([-0-9.e+]+)")


def _run(name, out, *extra):
    assert main(["experiment", name, "--quick", "--workers", "1", "--out", str(out),
                 *extra]) == 0
    return (out / "report.md").read_text()


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("range-sweep")
    return out, _run("range-sweep", out)


@pytest.mark.slow
def test_range_sweep_report_holds_every_range_and_the_papers_tables(sweep):
    out, text = sweep
    for hi, table in ((20, "I"), (240, "V")):  # the --quick ranges
        assert f"### Range 0-{hi} (paper 001 Table {table})" in text
        section = text.split(f"### Range 0-{hi}")[1].split("### Range")[0]
        rows = [r for r in section.splitlines() if r.startswith("| ") and r[2].isdigit()]
        assert len(rows) == 5
        for k, row in enumerate(rows, start=1):
            paper_cell = row.split("|")[2]
            genes = {g: float(v) for g, v in _GENE.findall(paper_cell)}
            assert genes == {g: float(v) for g, v in PRESETS[f"range{hi}-run{k}"][0].items()}
            # the picture the row shows is this set's (named by the genome's tag)
            src = re.search(r'<img src="([^"]+)"', row.split("|")[3]).group(1)
            assert src == (f"pictures/paper-range{hi}-run{k}-"
                           f"{genome_tag(PRESETS[f'range{hi}-run{k}'][0])}.png")
            assert (out / src).stat().st_size > 0


@pytest.mark.slow
def test_range_sweep_numbers_are_finite_and_claims_are_judged(sweep):
    _, text = sweep
    claims = text.split("## The paper's claims, measured")[1].split("###")[0]
    paper_row = next(r for r in claims.splitlines() if r.startswith("| paper's tables"))
    numbers = [float(x) for x in re.findall(r"-?\d+\.?\d*(?:e[-+]?\d+)?", paper_row)]
    assert numbers and all(math.isfinite(x) for x in numbers)
    # each claim's verdict is the one its interval gives (bug guarded: a verdict that does
    # not follow from the numbers beside it, e.g. the sign of the radius claim flipped, or
    # an interval straddling 0 called "agrees"; the old check accepted any of the three)
    cells = [c.strip() for c in paper_row.strip().strip("|").split("|")][1:]
    assert len(cells) == 6, cells
    for (interval, said), positive in zip(zip(cells[::2], cells[1::2], strict=True),
                                          (True, True, False), strict=True):
        est, lo, hi = (float(x) for x in re.findall(r"-?\d+\.?\d*(?:e[-+]?\d+)?",
                                                    interval))
        assert lo <= est <= hi, interval
        if not positive:
            lo, hi = -hi, -lo
        want = "agrees" if lo > 0 else "disagrees" if hi < 0 else "no clear difference"
        assert said == want, (interval, said, want)
    ranks = text.split("## The paper's table values against random genomes")[1]
    pct_rows = [r for r in ranks.splitlines() if r.startswith("| 0-")]
    assert len(pct_rows) >= 2 * 2  # each range under at least two fitness readings
    for r in pct_rows:
        pcts = [float(x) for x in r.split("|")[3].split(",")]
        assert len(pcts) == 5 and all(0 <= p <= 100 for p in pcts)


@pytest.mark.slow
def test_range_sweep_gallery_shows_the_25_paper_sets_beside_ours(sweep):
    out, _ = sweep
    page = (out / "gallery.html").read_text()
    assert page.count("paper 001, Table") == 2  # the quick ranges' sections
    assert page.count("pictures/paper-range") == 10
    assert "ours, genome units" in page


@pytest.mark.slow
def test_range_sweep_resumes_without_redoing_finished_runs(sweep, capsys):
    out, _ = sweep
    summaries = sorted((out / "runs").glob("*/summary.json"))
    before = {p: p.stat().st_mtime_ns for p in summaries}
    _run("range-sweep", out)
    assert "already finished" in capsys.readouterr().err
    assert {p: p.stat().st_mtime_ns for p in summaries} == before


def test_single_objective_exports_prints_at_60_mm(tmp_path):
    text = _run("single-objective", tmp_path)
    assert "| eq2 |" in text and "| eq3 |" in text
    stls = sorted((tmp_path / "prints").glob("*.stl"))
    assert len(stls) == 4 and len(list((tmp_path / "prints").glob("*.3mf"))) == 4
    for p in stls:
        mesh = load_mesh(p)
        assert abs(float(np.ptp(mesh.vertices, axis=0).max()) - 60.0) < 0.01
    assert re.search(r"\d+ of 4 final shapes pass every print check", text)
    assert (tmp_path / "gallery.html").exists()


@pytest.mark.slow
def test_moea_settings_report_counts_every_setting(tmp_path):
    text = _run("moea-settings", tmp_path)
    for counting in ("final populations", "archives"):  # both countings, each its table
        section = text.split(f"### Counting the {counting}")[1].split("###")[0]
        rows = [r for r in section.splitlines() if re.match(r"\| cx(50|90)-mut(1|10) \|", r)]
        assert len(rows) == 4
        for r in rows:
            per_seed = r.split("|")[2].split()
            assert len(per_seed) == 2 and all(c.isdigit() for c in per_seed)
        assert "paired t-test" in section and re.search(r"\*\*(Agrees|Disagrees|Not decided)",
                                                         section)
    assert (tmp_path / "hypervolume.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    results = json.loads((tmp_path / "results.json").read_text())
    assert len(results["runs"]) == 8 and all(r["final"] for r in results["runs"])


def test_merged_front_counts_against_a_hand_made_front():
    fronts = {"a": np.array([[1.0, 0.0], [0.5, 0.5]]),  # both non-dominated
              "b": np.array([[0.4, 0.4]]),               # dominated by a's (0.5, 0.5)
              "c": np.array([[0.0, 1.0], [0.1, 0.1]])}   # first non-dominated, second not
    assert merged_front_counts(fronts) == {"a": 2, "b": 0, "c": 1}


def test_solidity_tells_a_spiky_shape_from_a_blob():
    blob = Supershape(m1=4, n11=10, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10).mesh(96)
    spiky = Supershape(m1=40, n11=0.3, n12=1, n13=1, m2=40, n21=0.3, n22=1, n23=1).mesh(96)
    assert solidity(trimesh.creation.box()) == pytest.approx(1.0)
    assert solidity(blob) > 0.8 > 0.4 > solidity(spiky)


def test_d2_distance_ignores_size_and_separates_shapes():
    ball = trimesh.creation.icosphere(3)
    big = ball.copy()
    big.apply_scale(7.0)
    rod = trimesh.creation.box(extents=(8, 1, 1))
    assert shape_distance(d2_descriptor(ball), d2_descriptor(big)) < 1e-9
    assert shape_distance(d2_descriptor(ball), d2_descriptor(rod)) > 0.2
    same = [d2_descriptor(ball)] * 4
    assert diversity_ci(same)[0] == 0.0


def test_bootstrap_interval_brackets_the_mean():
    rng = np.random.default_rng(0)
    x = rng.normal(5.0, 1.0, 50)
    est, lo, hi = bootstrap_ci(x)
    assert est == pytest.approx(x.mean()) and lo < 5.0 < hi and hi - lo < 1.0


def test_moea_verdict_says_not_decided_when_the_top_intervals_overlap():
    from gielis.papers.moea_settings import _verdicts  # the report's sentence maker

    zero = ["cx90-mut1"]
    apart = {"cx50-mut10": (0.5, 0.45, 0.55), "cx90-mut10": (0.3, 0.2, 0.4),
             "cx50-mut1": (0.2, 0.1, 0.3), "cx90-mut1": (0.0, 0.0, 0.0)}
    assert "**Agrees**: 50 % / 10 %" in _verdicts("cx50-mut10", zero, apart)
    close = {**apart, "cx90-mut10": (0.4, 0.28, 0.506), "cx50-mut10": (0.43, 0.33, 0.48)}
    text = _verdicts("cx50-mut10", zero, close)
    assert "**Not decided**" in text and "cx90-mut10 (0.4 [0.28, 0.506])" in text
    assert "Agrees**: 50" not in text
    # a rival whose mean lies below the best interval but whose interval reaches into it
    # still overlaps (bug guarded: the overlap read from the rival's mean, not its bounds)
    reach = {**close, "cx90-mut10": (0.25, 0.2, 0.35)}
    text = _verdicts("cx50-mut10", zero, reach)
    assert "**Not decided**" in text and "cx90-mut10 (0.25 [0.2, 0.35])" in text
    apart_by_a_hair = {**close, "cx90-mut10": (0.25, 0.2, 0.32)}
    assert "**Agrees**: 50 % / 10 %" in _verdicts("cx50-mut10", zero, apart_by_a_hair)
    assert "**Disagrees**: the largest share is cx90-mut10" in _verdicts(
        "cx90-mut10", zero, {**apart, "cx90-mut10": (0.7, 0.6, 0.8)})


def test_distinct_vectors_count_a_point_once_per_setting():
    from gielis.papers.moea_settings import distinct_vectors

    a = np.array([[1.0, 0.0], [1.0, 0.0], [0.5, 0.5], [0.5, 0.5 + 1e-15]])
    assert distinct_vectors(a).tolist() == [[1.0, 0.0], [0.5, 0.5]]
    fronts = {"a": a, "b": np.array([[0.4, 0.4]])}
    assert merged_front_counts(fronts) == {"a": 3, "b": 0}  # genomes: the repeat counts twice
    assert merged_front_counts(fronts, distinct=True) == {"a": 2, "b": 0}


@pytest.mark.parametrize("data_agrees", [True, False])
def test_each_claim_is_judged_by_the_sign_the_paper_states(data_agrees):
    """The range sweep's three claims, on hand-made runs whose differences are plain: the
    diverse ranges' shapes far apart (D2), solid, and of even radius against spiky ranges'
    alike, hollow and uneven ones, or the other way round. The radius claim is stated as a
    negative difference (diverse minus spiky log radius ratio < 0), the other two positive.

    Bug guarded: the radius claim judged as if positive (its verdict reversed), or a sign
    flip lost in ``verdict``; the quick sweep's report test sees its own intervals only, which
    may straddle 0 whatever the sign.
    """
    from gielis.papers.paper001 import DIVERSE, SPIKY
    from gielis.papers.sweep_report import _claims

    rng = np.random.default_rng(4)
    apart, alike = (0.9, 0.3) if data_agrees else (0.3, 0.9)

    def runs(hi):
        diverse = hi in DIVERSE
        spread = 1.0 if diverse == data_agrees else 0.01  # how far apart its D2s are
        solid = apart if diverse else alike
        radius = (0.1, 2.0)[diverse != data_agrees]
        return [{"d2": list(np.abs(1.0 + spread * rng.normal(size=32))),
                 "solidity": solid + 0.01 * k, "log_radius_ratio": radius + 0.01 * k}
                for k in range(3)]

    src = {"paper": {hi: runs(hi) for hi in DIVERSE + SPIKY}}
    _, _, verdicts = _claims(src)
    for claim, stated_positive in (("diversity", True), ("solidity", True),
                                   ("radius", False)):
        said, (est, lo, hi) = verdicts["paper"][claim]
        assert lo <= est <= hi and (lo > 0 or hi < 0), (claim, est, lo, hi)  # clear data
        favours = (lo > 0) == stated_positive  # the difference has the stated sign
        assert favours == data_agrees, (claim, est, lo, hi)
        assert said == ("agrees" if favours else "disagrees"), (claim, said, est)
