"""Every JSON gielis writes parses with a strict parser (no NaN, no Infinity).

JavaScript's ``JSON.parse`` refuses Python's bare ``NaN``; a strict reader here is
``json.loads`` with ``parse_constant`` raising. The package's JSON goes through
``gielis.shapes.jsonfile``: non-finite numbers are written as null with the kind of
number noted beside them (``nonfinite``), and read back as they were.
"""

from __future__ import annotations

import ast
import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from gielis.shapes.jsonfile import dumps, loads, read_json, write_json

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("shapes", "render", "parallel", "aesthetics", "filescore", "evolve", "gallery",
            "interactive", "papers", "cli")
#: ``json.dumps`` calls that do not write a JSON document for a reader: SQLite columns the
#: package alone reads back, and dictionary keys.
NOT_DOCUMENTS = {("evolve/store.py", 8), ("interactive/ratings.py", 1),
                 ("papers/range_sweep.py", 3), ("papers/report.py", 1), ("cli/runs.py", 1),
                 ("cli/listing_cache.py", 1)}


def strict_loads(text: str):
    def refuse(name):
        raise ValueError(f"bare {name} in JSON")
    return json.loads(text, parse_constant=refuse)


def strict_files(folder: Path) -> list[Path]:
    """Parse every .json under ``folder`` strictly; return them."""
    found = sorted(folder.rglob("*.json"))
    for p in found:
        try:
            strict_loads(p.read_text(encoding="utf-8"))
        except ValueError as e:
            raise AssertionError(f"{p.relative_to(folder)} is not strict JSON: {e}") from None
    return found


def test_dumps_is_strict_and_loads_restores_what_it_wrote(tmp_path):
    doc = {"a": math.nan, "b": [1.0, -math.inf, {"c": math.inf}], "n": np.float32(2.5),
           "arr": np.array([1.0, np.nan]), "i": np.int64(3), "ok": np.bool_(True),
           "we/ird~key": math.nan}
    text = dumps(doc)
    got = strict_loads(text)
    assert got["a"] is None and got["b"][1] is None and got["arr"] == [1.0, None]
    assert got["nonfinite"] == {"/a": "nan", "/b/1": "-inf", "/b/2/c": "inf",
                                "/arr/1": "nan", "/we~1ird~0key": "nan"}
    back = loads(text)
    assert math.isnan(back["a"]) and back["b"][1] == -math.inf and back["b"][2]["c"] == math.inf
    assert back["n"] == 2.5 and back["i"] == 3 and back["ok"] is True
    assert "nonfinite" not in back and math.isnan(back["we/ird~key"])
    # a list at the top: each object in it carries its own notes
    write_json(tmp_path / "l.json", [{"x": math.nan}, {"x": 1.0}])
    assert strict_loads((tmp_path / "l.json").read_text()) == \
        [{"x": None, "nonfinite": {"/x": "nan"}}, {"x": 1.0}]
    assert math.isnan(read_json(tmp_path / "l.json")[0]["x"])
    assert loads('{"old": NaN}')["old"] != loads('{"old": NaN}')["old"]  # older files read


def test_package_writes_json_documents_only_through_jsonfile():
    """A ``json.dumps`` elsewhere would write bare NaN: only the listed non-documents may."""
    calls: dict[tuple[str, int], int] = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            rel = path.relative_to(ROOT).as_posix()
            if rel == "shapes/jsonfile.py":
                continue
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                        and node.func.attr in ("dump", "dumps") \
                        and isinstance(node.func.value, ast.Name) \
                        and node.func.value.id == "json":
                    calls[rel] = calls.get(rel, 0) + 1
    assert set(calls.items()) <= NOT_DOCUMENTS, \
        f"json.dump(s) outside gielis.shapes.jsonfile: {calls}"


@pytest.mark.slow
def test_every_json_a_run_a_session_and_a_batch_write_is_strict(tmp_path, capsys):
    """A run with its export, an interactive session, a score batch: all strict, NaN noted."""
    from gielis.cli.main import main
    from gielis.evolve import RunConfig, run_evolution
    from gielis.interactive import SessionConfig
    from gielis.interactive.session import Session
    from gielis.interactive.terminal import run_with_rater

    run_evolution(RunConfig(algorithm="nsga2", objectives=("formula_symmetry",
                                                           "radius_differential"),
                            extra_measures=("view_complexity",), pop=6, generations=1,
                            seed=2, workers=1, resolution=24),
                  tmp_path / "run", progress=lambda s: None, best_files=1)
    with Session(tmp_path / "session", SessionConfig(pop=4, generations=1, seed=3,
                                                     resolution=24, rater="faces"),
                 workers=1) as s:
        run_with_rater(s, out=open("/dev/null", "w"))
    # One triangle: its histograms do not apply (NaN with a reason).
    tri = trimesh.Trimesh([[0, 0, 0], [10, 0, 0], [0, 10, 0]], [[0, 1, 2]], process=False)
    tri.export(tmp_path / "tri.stl")
    trimesh.creation.box((10, 10, 10)).export(tmp_path / "box.stl")
    main(["score", str(tmp_path / "tri.stl"), str(tmp_path / "box.stl"), "--json",
          str(tmp_path / "scores.json"), "-q"])
    capsys.readouterr()
    found = {p.relative_to(tmp_path).as_posix() for p in strict_files(tmp_path)}
    assert {"run/config.json", "run/summary.json", "run/best/front.json",
            "session/config.json", "session/summary.json", "scores.json"} <= found
    scores = strict_loads((tmp_path / "scores.json").read_text())
    tri_rec = next(f for f in scores["files"] if f["file"].endswith("tri.stl"))
    nulls = [k for k, v in tri_rec["scores"].items() if v is None]
    assert nulls and all(tri_rec["reasons"].get(k) for k in nulls)  # the reason beside
