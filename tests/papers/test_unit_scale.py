"""The unit-scale sweep: F_k against the registry's readings, and its --quick experiment."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from gielis.aesthetics import score
from gielis.cli.main import main
from gielis.papers.stats import is_sphere
from gielis.papers.unit_scale import _vol_sd, f_from_facts, scaled_fitness
from gielis.papers.unit_scale_report import report_text
from gielis.shapes.spaces import space

_SPHERE = dict(m1=0, n11=2.0, n12=3.0, n13=5.0, m2=0, n21=1.5, n22=0.5, n23=4.5)


def _genomes(n=6):
    sp = space("0-20")
    return [sp.to_genome(x) for x in sp.sample_array(np.random.default_rng(4), n)]


@pytest.mark.parametrize(("equation", "output"), [("eq5", "fitness_eq5_p001"),
                                                  ("eq2", "fitness_eq2_p000"),
                                                  ("eq3", "fitness_eq3_p000_log10")])
def test_k_1_is_the_genome_unit_reading_of_each_equation(equation, output):
    for g in _genomes():
        want = score(None, genome=g, measures=[output])[output]
        got = scaled_fitness(g, 1.0, equation)
        assert (math.isnan(want) and math.isnan(got)) or got == pytest.approx(want, rel=1e-12)


def test_a_sphere_at_k_has_volume_k3_times_4pi_over_3_and_matches_the_print_reading():
    # m1 = m2 = 0 with n > 0: radius 1 everywhere, V̄ = 4π/3, each σ about 1/√3
    for k in (1.0, 10.0, 30.0, 50.0):
        d = 200000 - k ** 3 * 4 * math.pi / 3 + k * 3 / math.sqrt(3)
        want = d * 4.0 / 1.0
        assert scaled_fitness(_SPHERE, k) == pytest.approx(want, rel=1e-3)
    # the print reading scales the longest side (2) to 60 mm: k = 30
    pr = score(None, genome=_SPHERE, measures=["fitness_eq5_p001_print"])
    assert scaled_fitness(_SPHERE, 30.0) == pytest.approx(pr["fitness_eq5_p001_print"],
                                                          rel=1e-9)


def test_fitness_from_stored_volume_and_spread_equals_the_formula_at_every_k():
    for g in _genomes():
        f = _vol_sd(g)
        for k in (1.0, 36.0, 300.0):
            for eq in ("eq5", "eq2", "eq3"):
                want = scaled_fitness(g, k, eq)
                got = float(f_from_facts(f["vol"], f["sd"], g["m1"] + g["m2"],
                                         abs(g["n22"] - g["n23"]), k, eq))
                assert (math.isnan(want) and math.isnan(got)) or got == pytest.approx(
                    want, rel=1e-6, abs=1e-6)


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("unit-scale")
    assert main(["experiment", "unit-scale", "--quick", "--workers", "1", "--out",
                 str(out)]) == 0
    return out


@pytest.mark.slow
def test_quick_sweep_writes_strict_results_and_a_report_rebuilt_from_them(quick):
    results = json.loads((quick / "results.json").read_text(),
                         parse_constant=lambda c: pytest.fail(f"{c} in results.json"))
    runs = results["runs"]
    # 2 k x (2 ranges x 2 seeds + 2 equations x 2 seeds of experiment 1)
    assert len(runs) == 2 * (2 * 2 + 2 * 2)
    for r in runs:
        assert {"k", "equation", "range", "seed", "genome", "fitness", "code_version",
                "settings"} <= set(r)
        assert all(r["genome"][n] >= 0.1 for n in ("n11", "n12", "n13", "n21", "n22", "n23"))
        assert r["m_sum"] == r["genome"]["m1"] + r["genome"]["m2"]
    assert (quick / "report.md").read_text() == report_text(results)
    for r in runs:
        if r["equation"] == "eq5":
            name = ("sphere" if is_sphere(r["genome"])
                    else f"k{r['k']:g}-0-{r['range']}-seed{r['seed']}")
            assert (quick / f"pictures/{name}.png").is_file()


@pytest.mark.slow
def test_quick_sweep_resumes_without_redoing_a_run(quick, capsys):
    before = {p.name: p.stat().st_mtime_ns for p in (quick / "runs").glob("*.json")}
    assert main(["experiment", "unit-scale", "--quick", "--workers", "1", "--out",
                 str(quick)]) == 0
    after = {p.name: p.stat().st_mtime_ns for p in (quick / "runs").glob("*.json")}
    assert before == after


@pytest.mark.slow
def test_committed_runs_of_every_code_version_rerun_to_the_same_genome():
    # the committed sweep holds runs of three code versions (it was resumed): one quick run
    # of each older version, redone on this code, must end at the genome it committed
    from pathlib import Path

    from gielis.papers.unit_scale import run_ep

    path = Path(__file__).resolve().parents[2] / "experiments" / "unit-scale" / "results.json"
    runs = json.loads(path.read_text())["runs"]
    picked = {}
    for r in sorted(runs, key=lambda r: (r["range"], r["k"], r["equation"], r["seed"])):
        picked.setdefault(r["code_version"], r)  # each version's smallest range: seconds
    assert len(picked) >= 2
    for r in picked.values():
        new = run_ep(r["k"], r["equation"], r["range"], r["seed"], **r["settings"])
        assert new["genome"] == r["genome"], (r["code_version"], r["k"], r["seed"])
