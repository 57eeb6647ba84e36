"""--dask gives the same results as the local pool, for evolve and for score."""

import json

import pytest
import trimesh

pytest.importorskip("distributed")

from gielis.cli.main import main  # noqa: E402
from gielis.evolve.store import RunStore  # noqa: E402


def _rows(run_dir):
    with RunStore(run_dir / "run.sqlite") as st:
        return [(r["generation"], r["idx"], r["key"], r["valid"], r["objectives"],
                 tuple(sorted(r["measures"].items()))) for r in st.evaluations()]


@pytest.mark.slow
def test_evolve_on_a_local_cluster_equals_the_local_pool(tmp_path):
    args = ["evolve", "--pop", "8", "--generations", "2", "--seed", "4", "--resolution", "24",
            "--objectives", "view_complexity,formula_symmetry"]
    assert main([*args, "--workers", "2", "--run", str(tmp_path / "pool")]) == 0
    assert main([*args, "--dask", "local:2", "--run", str(tmp_path / "dask")]) == 0
    pool, dask = _rows(tmp_path / "pool"), _rows(tmp_path / "dask")
    assert len(dask) == 24 and dask == pool  # every evaluation stored once, the same


@pytest.mark.slow
def test_score_on_a_local_cluster_equals_the_local_pool(tmp_path):
    d = tmp_path / "files"
    d.mkdir()
    for i, m in enumerate([trimesh.creation.box(), trimesh.creation.icosphere(2),
                           trimesh.creation.cylinder(1, 3), trimesh.creation.capsule()]):
        m.export(d / f"{i}.stl")
    (d / "bad.stl").write_bytes(b"not a mesh")
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["score", str(d), "--workers", "2", "--json", str(a)]) == 1  # one bad file
    assert main(["score", str(d), "--dask", "local:2", "--json", str(b)]) == 1
    ra = {r["file"].split("/")[-1]: r for r in json.loads(a.read_text())["files"]}
    rb = {r["file"].split("/")[-1]: r for r in json.loads(b.read_text())["files"]}
    assert ra.keys() == rb.keys() and len(ra) == 5
    for k in ra:
        assert ra[k]["scores"] == rb[k]["scores"], k
        assert bool(ra[k]["error"]) == bool(rb[k]["error"])


def test_a_bad_dask_spec_is_one_line(capsys):
    assert main(["score", "x.stl", "--dask", "local:zero"]) == 2
    assert "--dask" in capsys.readouterr().err
