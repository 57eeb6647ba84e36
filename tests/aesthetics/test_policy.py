"""The one scoring function under its policy: a candidate and its exported file agree.

The done-when of the policy: genomes of several ranges and the donut, scored as evolution
scores its candidates, then exported to STL and scored with ``gielis score``, get the same
values within each measure's stated tolerance (the invariance table in
test_invariance.py: exporting scales the shape to its print size and rounds its
coordinates to float32, and the file is welded on loading, which orders its vertices anew).
"""

import dataclasses
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

import gielis.aesthetics as aesthetics
from gielis.aesthetics import POLICY_CANDIDATE, POLICY_FILE, ScoringPolicy, score_shape
from gielis.aesthetics import registry as reg
from gielis.aesthetics.policy import BLANK_VIEWS
from gielis.cli.main import main
from gielis.evolve import evaluate_genome
from gielis.filescore import file_measures
from gielis.shapes import ParameterError, export_mesh
from gielis.shapes.printsize import PRINT_SIZE_MM
from gielis.shapes.spaces import space


def _tolerances() -> dict:
    path = Path(__file__).with_name("test_invariance.py")
    spec = importlib.util.spec_from_file_location("_invariance_table", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.TOLERANCES


#: STL holds float32 coordinates: a relative change of this much in any value is rounding.
FLOAT32 = 1e-5


def _tol(table: dict, measure: str, output: str, value: float) -> float:
    """The largest change an export may make: the candidate is scored at its print size
    already (``shape_mesh``), so the file changes no scale; it rounds its coordinates to
    float32, and loading welds it (which orders the vertices anew): the translation and
    permutation tolerances, and float32 rounding."""
    worst = 0.0
    for kind in ("translation", "permutation"):
        t = table[measure].get(kind)
        t = t.get(output, 0.0) if isinstance(t, dict) else t
        assert t is not None, f"{measure} states no {kind} tolerance"
        worst = max(worst, t)
    return worst + FLOAT32 * max(1.0, abs(value))


def _genomes(n: int, seed: int = 23) -> list[tuple[str, dict]]:
    rng = np.random.default_rng(seed)
    ranges = ("0-20", "0-60", "0-120", "0-240")
    out = []
    while len(out) < n:
        name = ranges[len(out) % len(ranges)]
        sp = space(name)
        g = sp.to_genome(sp.sample_array(rng, 1)[0])
        out.append((name, g))
    return out


@pytest.mark.slow
def test_candidates_and_their_exported_files_score_alike(tmp_path):
    names = file_measures()  # the default set less the genome measures
    table = _tolerances()
    rng = np.random.default_rng(0)
    cases = _genomes(20) + [("donut", space("donut").sample(rng)) for _ in range(2)]
    expected = {}
    folder = tmp_path / "stl"
    folder.mkdir()
    for i, (name, g) in enumerate(cases):
        sp = space(name)
        ev = evaluate_genome(sp, g, names)
        if not ev.valid:
            continue
        mesh = aesthetics.shape_mesh(sp.shape(g), POLICY_CANDIDATE)
        export_mesh(mesh, folder / f"{i:02d}.stl")  # at its print size already
        expected[f"{i:02d}.stl"] = (name, ev.measures)
    assert len(expected) >= 15, "most random genomes must be valid shapes"
    assert any(n == "donut" for n, _ in expected.values())
    out = tmp_path / "scores.json"
    assert main(["score", str(folder), "--json", str(out), "-q"]) in (0, 1)
    records = {Path(r["file"]).name: r for r in json.loads(out.read_text())["files"]}
    bad = []
    for fname, (name, want) in expected.items():
        got = records[fname]
        assert got.get("error") is None, got
        for m in names:
            for o in reg.get(m).outputs:
                a, b = want[o], got["scores"][o]
                b = math.nan if b is None else b
                if math.isnan(a) or math.isnan(b):
                    if math.isnan(a) != math.isnan(b):
                        bad.append(f"{fname} ({name}) {o}: {a} as a candidate, {b} as a file")
                    continue
                if abs(a - b) > _tol(table, m, o, a):
                    bad.append(f"{fname} ({name}) {o}: {a:.6g} vs {b:.6g}")
    assert not bad, "\n".join(bad)


def test_the_policies_differ_only_in_the_fields_their_docstring_explains():
    differ = [f.name for f in dataclasses.fields(ScoringPolicy)
              if getattr(POLICY_FILE, f.name) != getattr(POLICY_CANDIDATE, f.name)]
    assert differ == ["name", "size_mm", "mesh"]
    doc = ScoringPolicy.__doc__
    for field in differ[1:]:
        assert f"``{field}``" in doc
    with pytest.raises(dataclasses.FrozenInstanceError):
        POLICY_FILE.size_mm = 60.0  # type: ignore[misc]


@pytest.mark.parametrize("change", [dict(units="furlong"), dict(size_mm=-1.0),
                                    dict(cull="sometimes"), dict(mesh="scan"),
                                    dict(min_coverage=1.5), dict(view_size=2)])
def test_a_bad_policy_field_is_refused_by_name(change):
    (field,) = change
    with pytest.raises(ParameterError, match=field):
        POLICY_FILE.replace(**change)


def test_a_failing_measure_loses_only_its_own_outputs(monkeypatch):
    def boom(mesh):
        raise RuntimeError("cannot cope\nsecond line")

    m = reg.get("axis_symmetry")
    monkeypatch.setitem(reg._REGISTRY, "axis_symmetry", dataclasses.replace(m, func=boom))
    box = trimesh.creation.box()
    for policy in (POLICY_CANDIDATE, POLICY_FILE):
        s = score_shape(box, measures=["axis_symmetry", "normal_hist"], policy=policy)
        assert math.isnan(s["axis_symmetry"])
        assert s.reasons["axis_symmetry"] == ("axis_symmetry failed: RuntimeError: cannot "
                                              "cope")
        # the other measure is what it is when scored alone
        alone = aesthetics.score(box, measures=["normal_hist"])
        assert all(s[o] == alone[o] for o in alone)


def test_print_checks_follow_the_policys_print_size():
    box = trimesh.creation.box(extents=(300.0, 20.0, 20.0))  # 300 mm: over a build plate
    as_file = score_shape(box, measures=["print_checks"], policy=POLICY_FILE)
    as_candidate = score_shape(box, measures=["print_checks"], policy=POLICY_CANDIDATE)
    report = aesthetics.printability
    assert as_file["print_ok"] == float(report(box, size_mm=None)["ok"]) == 0.0
    assert as_candidate["print_ok"] == float(report(box, size_mm=PRINT_SIZE_MM)["ok"]) == 1.0


def test_nearly_blank_views_are_nan_for_candidates_and_files_alike():
    needle = trimesh.creation.cylinder(radius=0.0005, height=1.0, sections=8)
    for policy in (POLICY_CANDIDATE, POLICY_FILE):
        s = score_shape(needle, measures=["mirror_symmetry", "axis_symmetry"], policy=policy)
        assert math.isnan(s["mirror_symmetry"])
        assert s.reasons["mirror_symmetry"].startswith(BLANK_VIEWS)
        assert math.isfinite(s["axis_symmetry"])  # a mesh measure reads the mesh itself
