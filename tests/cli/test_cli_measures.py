import json

from gielis.cli import main


def test_measures_lists_the_registry(capsys):
    assert main(["measures"]) == 0
    out = capsys.readouterr().out
    for name in ("fitness_eq2_p000", "fitness_eq5_p001", "fitness_eq3_p000_log10",
                 "intricacy", "view_complexity", "paper_fitness"):
        assert f"\n{name}" in "\n" + out, name
    assert "Paper 001 eq. 5 as printed" in out


def test_report_flags_a_constant_and_finds_a_correlated_pair(tmp_path, capsys):
    # formula measures only (no rendering): formula_symmetry and radius_differential are
    # known to rank genomes nearly the same way (the paper-moea pair)
    js = tmp_path / "r.json"
    assert main(["measures", "--report", "--kinds", "supershape", "--ranges", "0-20",
                 "--n", "20", "--rho", "0.5", "--measures",
                 "formula_symmetry,radius_differential,print_checks", "--json", str(js)]) == 0
    out = capsys.readouterr().out
    assert "## supershape 0-20: 20 genomes" in out
    rep = json.loads(js.read_text())
    g = rep["groups"][0]
    assert g["outputs"]["watertight"]["flag"] == "constant"
    assert g["outputs"]["formula_symmetry"]["flag"] == ""
    pairs = {(a, b) for a, b, _ in g["pairs"]}
    assert ("formula_symmetry", "radius_differential") in pairs or \
        ("radius_differential", "formula_symmetry") in pairs


def test_report_bad_kind_is_one_line(capsys):
    assert main(["measures", "--report", "--kinds", "blob"]) == 2
    assert "--kinds" in capsys.readouterr().err
