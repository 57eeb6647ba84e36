import json
import subprocess
import sys

import pytest

from gielis import load_mesh, preset
from gielis.cli import main


def test_shape_preset_exports_and_reports(tmp_path, capsys):
    out = tmp_path / "a.stl"
    assert main(["shape", "--preset", "range20-run3", "-o", str(out), "--size-mm", "60"]) == 0
    text = capsys.readouterr().out
    assert "watertight    yes" in text
    u, v = preset("range20-run3").resolution_for("export", print_size_mm=60).size
    assert f"triangles     {2 * u * (v - 1)}" in text  # the shape's one mesh
    assert load_mesh(out).extents.max() == pytest.approx(60, rel=1e-5)


def test_shape_params_json(capsys):
    params = "m1=5,n11=7.1,n12=8.3,n13=6.1,m2=11,n21=12.8,n22=4.9,n23=17.5"
    assert main(["shape", "--params", params, "--resolution", "32", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["triangles"] == 2 * 32 * 31 and info["watertight"] is True
    assert info["params"]["n23"] == 17.5


def test_random_is_seeded(capsys):
    main(["shape", "--random", "--range", "0-60", "--seed", "3", "--json"])
    a = json.loads(capsys.readouterr().out)
    main(["shape", "--random", "--range", "0-60", "--seed", "3", "--json"])
    assert json.loads(capsys.readouterr().out) == a


@pytest.mark.parametrize("params,needle", [
    ("m1=abc", "m1='abc' is not a number"),
    ("m1=5,n11=0,n12=8.3,n13=6.1,m2=11,n21=12.8,n22=4.9,n23=17.5", "n11=0 is out of range"),
    ("q=1", "unknown gene 'q'"),
    ("m1=5", "missing gene"),
])
def test_bad_values_give_one_line_and_exit_2(params, needle):
    p = subprocess.run([sys.executable, "-m", "gielis.cli", "shape", "--params", params],
                       capture_output=True, text=True)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert "Traceback" not in p.stderr


def test_bad_range_and_preset_exit_2(capsys):
    assert main(["shape", "--random", "--range", "0-x"]) == 2
    assert main(["shape", "--preset", "nope"]) == 2
    err = capsys.readouterr().err
    assert "range '0-x'" in err and "unknown preset 'nope'" in err


def test_presets_lists_all_29(capsys):
    assert main(["presets"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 29
    assert any(line.startswith("range240-run5") for line in lines)
