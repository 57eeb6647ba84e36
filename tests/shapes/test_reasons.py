"""A refused file's reason names its real fault, in printable one-line text."""

from __future__ import annotations

import json

import pytest
import trimesh

from gielis.cli import main
from gielis.shapes import MeshError, load_mesh


def _fault(path) -> str:
    with pytest.raises(MeshError) as e:
        load_mesh(path)
    return e.value.fault


def test_coordinates_near_1e300_are_an_overflowing_size_not_coincident_vertices(tmp_path):
    box = trimesh.creation.box((1.0, 2.0, 3.0))
    box.vertices *= 1e300  # finite, all apart: but an area is 1e600
    box.export(tmp_path / "huge.obj")  # OBJ keeps float64
    fault = _fault(tmp_path / "huge.obj")
    assert "overflows" in fault and "coincide" not in fault
    assert "as large as 1.5e+300" in fault  # the box is 3e300 tall, centred
    box.vertices /= 1e270  # 1e30 units: fine
    box.export(tmp_path / "big.obj")
    assert load_mesh(tmp_path / "big.obj").is_watertight


def test_a_garbage_dxf_reason_escapes_the_bytes_it_choked_on(tmp_path):
    path = tmp_path / "bad.dxf"
    path.write_bytes(b"0\nSECTION\n2\nENTITIES\n\x1b[31m\x00\xff\nzz\n0\nENDSEC\n0\nEOF\n")
    fault = _fault(path)
    assert all(" " <= c <= "~" for c in fault), fault  # no ESC, NUL, or raw byte
    assert "\\x1b[31m\\x00\\xff" in fault and "group code" in fault
    assert "line 5" in fault


def test_a_text_file_named_stl_is_not_an_stl_and_a_cut_binary_is_truncated(tmp_path):
    text = tmp_path / "readme.stl"
    text.write_text("Notes about my print.\nUse PLA at 210 C.\n" * 20)
    assert _fault(text).startswith("is not an STL")
    short = tmp_path / "short.stl"
    short.write_text("x" * 90)  # under the size a count in the header would need
    assert _fault(short).startswith("is not an STL")
    real = tmp_path / "box.stl"
    trimesh.creation.box().export(real)
    cut = tmp_path / "cut.stl"
    cut.write_bytes(real.read_bytes()[:-70])
    assert "truncated" in _fault(cut)


def test_gielis_score_reports_those_reasons(tmp_path, capsys):
    (tmp_path / "readme.stl").write_text("just some words\n" * 10)
    assert main(["score", str(tmp_path / "readme.stl"), "--json", str(tmp_path / "s.json"),
                 "--measures", "axis_symmetry"]) == 1
    out = capsys.readouterr().out
    assert "not an STL" in out
    rec = json.loads((tmp_path / "s.json").read_text())["files"][0]
    assert rec["error"].startswith("is not an STL")
