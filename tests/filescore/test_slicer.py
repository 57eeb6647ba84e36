"""PrusaSlicer as the judge: the wrapper's verdicts, its cache, its timeout and its absence."""

import json
import math
import os
import shutil
import stat
import subprocess
import sys
import time

import numpy as np
import pytest
import trimesh
from trimesh.creation import box

from gielis.filescore.slicer import (
    PROFILE,
    SlicerMissing,
    card_fields,
    card_text,
    find_slicer,
    slice_for_print,
    slice_mesh,
    slice_meshes,
)

needs_slicer = pytest.mark.skipif(
    shutil.which("prusa-slicer") is None,
    reason="prusa-slicer is missing: install Debian's prusa-slicer (make test does as root)")


def _profile_value(key):
    for line in PROFILE.read_text().splitlines():
        if line.split("=")[0].strip() == key:
            return line.split("=", 1)[1].strip()
    raise KeyError(key)


def _octahedron():
    """Stands on a vertex: its first layer is a speck no extrusion fills."""
    return trimesh.convex.convex_hull(np.array([[0, 0, -10], [0, 0, 10], [10, 0, 0],
                                                [-10, 0, 0], [0, 10, 0], [0, -10, 0]], float))


def _fake_slicer(tmp_path, body: str):
    exe = tmp_path / "bin" / "prusa-slicer"
    exe.parent.mkdir(exist_ok=True)
    exe.write_text("#!/bin/sh\n" + body)
    exe.chmod(exe.stat().st_mode | stat.S_IXUSR)
    return str(exe)


#: A stand-in that writes PrusaSlicer's G-code comments to the --output file and counts runs.
_WRITES_GCODE = r"""
echo run >> "$COUNT"
while [ $# -gt 1 ]; do [ "$1" = --output ] && out="$2"; shift; done
cat > "$out" <<'G'
;TYPE:External perimeter
G1 X1 Y1 E2.0
G1 X2 Y1 E5.0
;TYPE:Support material
G1 X3 Y1 E9.0
G92 E0
G1 X4 Y1 E-0.8
G1 X4 Y2 E3.2
G1 E2.4 F2400
G1 X9 Y9 F7800
G1 E3.2 F2400
;TYPE:Perimeter
G1 X5 Y1 E4.0
; filament used [mm] = 1039.38
; filament used [cm3] = 2.50
; filament used [g] = 3.10
; filament_density = 1.24
; estimated printing time (normal mode) = 1h 2m 30s
G
"""


@needs_slicer
def test_a_millimetre_cube_is_measured_to_its_own_volume():
    # The G-code header rounds cm³ to 0.01: a 1 mm cube (0.001 cm³) would read 0.
    r = slice_mesh(box(extents=(1, 1, 1)), infill=1.0, cache=False)
    assert r["ok"] and r["filament_cm3"] == pytest.approx(0.001, rel=0.25)


@needs_slicer
def test_a_20_mm_cube_slices_solid_to_its_own_volume():
    r = slice_mesh(box(extents=(20, 20, 20)), infill=1.0, cache=False)
    assert r["ok"] and not r["cached"]
    assert r["filament_cm3"] == pytest.approx(20 ** 3 / 1000, rel=0.02)
    density = float(_profile_value("filament_density"))
    assert r["filament_g"] == pytest.approx(r["filament_cm3"] * density, rel=0.01)
    assert r["extruded_ratio"] == pytest.approx(1.0, abs=0.02) and r["minutes"] > 1
    assert r["support_cm3"] == 0


@needs_slicer
def test_a_users_ini_wins_over_the_shipped_profile(tmp_path):
    ini = tmp_path / "solid.ini"
    ini.write_text("fill_density = 100%\nfill_pattern = rectilinear\n")
    cube = box(extents=(20, 20, 20))
    solid = slice_mesh(cube, profile=ini, cache=False)
    sparse = slice_mesh(cube, cache=False)
    assert solid["filament_cm3"] == pytest.approx(8.0, rel=0.02)
    assert sparse["filament_cm3"] < 0.7 * solid["filament_cm3"]  # 15 % gyroid


@needs_slicer
def test_a_shape_standing_on_a_point_is_refused_with_the_slicers_own_message():
    r = slice_mesh(_octahedron(), cache=False)
    assert not r["ok"] and math.isnan(r["filament_cm3"])
    assert "no extrusions in the first layer" in r["message"]
    assert card_text(card_fields(r)) == ""
    # As the print checks would print it, it still stands on its tip (no face is a base).
    assert not slice_for_print(_octahedron(), cache=False)["ok"]


@needs_slicer
def test_a_standing_plate_is_sliced_as_the_checks_lay_it(tmp_path):
    plate = box(extents=(40, 0.2, 20))  # 0.2 mm: no wall for a 0.4 mm nozzle standing ...
    standing = slice_mesh(plate, infill=1.0, cache=False)
    laid = slice_for_print(plate, infill=1.0, cache=False)
    assert laid["orientation"].startswith(("+y", "-y"))
    assert laid["extruded_ratio"] == pytest.approx(1.0, abs=0.05)  # ... but one layer flat
    # Standing, PrusaSlicer 2.5 (Arachne) widens the wall to its narrowest line, 0.34 mm.
    assert standing["ok"] and standing["extruded_ratio"] > 1.3


def test_support_filament_and_time_are_read_from_the_gcode(tmp_path, monkeypatch):
    monkeypatch.setenv("COUNT", str(tmp_path / "count"))
    exe = _fake_slicer(tmp_path, _WRITES_GCODE)
    r = slice_mesh(box(extents=(10, 10, 10)), supports=True, cache=False, executable=exe)
    assert r["ok"] and r["minutes"] == pytest.approx(62.5)
    # cm³ from the filament's length (the header rounds cm³ to 0.01), g from the density
    area = math.pi * (float(_profile_value("filament_diameter")) / 2) ** 2
    assert r["filament_cm3"] == pytest.approx(1039.38 * area / 1000)
    assert r["filament_g"] == pytest.approx(r["filament_cm3"] * 1.24)
    # support: E 5 -> 9, then after G92 E0 a retraction (-0.8) and 4 mm more (to 3.2); a
    # retraction, a travel and the unretraction on the spot lay nothing
    assert r["support_cm3"] == pytest.approx((4.0 + 4.0) * area / 1000)
    assert r["extruded_ratio"] == pytest.approx((r["filament_cm3"] - r["support_cm3"]) / 1.0)
    f = card_fields(r)
    assert f["slicer_support_cm3"] == r["support_cm3"]
    assert card_text(f) == "≈ 1 h 2 min · 3 g"  # 62.5 min rounds to even: 62


def test_the_cache_returns_the_same_result_without_slicing_again(tmp_path, monkeypatch):
    count = tmp_path / "count"
    monkeypatch.setenv("COUNT", str(count))
    exe = _fake_slicer(tmp_path, _WRITES_GCODE)
    cache = tmp_path / "cache"
    cube = box(extents=(10, 10, 10))
    first = slice_mesh(cube, cache=cache, executable=exe)
    again = slice_mesh(cube.copy(), cache=cache, executable=exe)
    assert count.read_text().count("run") == 1
    assert not first["cached"] and again["cached"]
    assert {k: v for k, v in first.items() if k != "cached"} == \
        {k: v for k, v in again.items() if k != "cached"}
    slice_mesh(box(extents=(10, 10, 11)), cache=cache, executable=exe)  # another mesh
    slice_mesh(cube, cache=cache, executable=exe, supports=True)  # other options
    assert count.read_text().count("run") == 3
    for f in cache.iterdir():  # strict JSON
        json.loads(f.read_text(), parse_constant=pytest.fail)


def _running(pid: int) -> bool:
    """Alive and not a zombie (a killed orphan waits for init to reap it)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_a_hanging_slicer_is_stopped_by_the_timeout(tmp_path):
    pidfile = tmp_path / "child.pid"
    exe = _fake_slicer(tmp_path, f"sleep 120 &\necho $! > {pidfile}\nwait\n")
    t0 = time.monotonic()
    r = slice_mesh(box(), timeout=1.0, cache=tmp_path / "cache", executable=exe)
    assert time.monotonic() - t0 < 30
    assert not r["ok"] and r["timed_out"] and "timeout" in r["message"]
    child = int(pidfile.read_text())
    time.sleep(0.2)
    assert not _running(child)  # the slicer's own children are stopped too
    assert not any((tmp_path / "cache").glob("*.json"))  # a timeout is not cached


def test_a_missing_slicer_is_one_line_naming_the_debian_package(tmp_path):
    with pytest.raises(SlicerMissing, match="Debian package prusa-slicer"):
        find_slicer(str(tmp_path / "no-such-slicer"))
    cube = tmp_path / "cube.stl"
    box(extents=(20, 20, 20)).export(cube)
    env = {**os.environ, "GIELIS_SLICER": str(tmp_path / "no-such-slicer")}
    p = subprocess.run([sys.executable, "-m", "gielis", "score", str(cube), "--slicer"],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 1 and p.stdout == ""
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "prusa-slicer" in lines[0] and "Traceback" not in p.stderr


@needs_slicer
def test_gielis_score_slicer_writes_the_fields_cards_show(tmp_path):
    cube = tmp_path / "cube.stl"
    box(extents=(20, 20, 20)).export(cube)
    out = tmp_path / "s.json"
    env = {**os.environ, "GIELIS_SLICER_CACHE": str(tmp_path / "cache")}
    p = subprocess.run([sys.executable, "-m", "gielis", "score", str(cube), "--slicer",
                        "--measures", "print_checks", "--json", str(out)],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    rec = json.loads(out.read_text(), parse_constant=lambda c: pytest.fail(c))
    s = rec["files"][0]["slicer"]
    assert s["slicer_ok"] is True and s["slicer_minutes"] > 1 and s["slicer_filament_g"] > 1
    assert card_text(s) in p.stdout  # the table's note


def test_many_shapes_slice_in_the_worker_pool_in_order(tmp_path, monkeypatch):
    monkeypatch.setenv("COUNT", str(tmp_path / "count"))
    exe = _fake_slicer(tmp_path, _WRITES_GCODE)
    cubes = [box(extents=(10, 10, e)) for e in (10, 12, 14)]
    got = list(slice_meshes([(m, None) for m in cubes], workers=2, cache=tmp_path / "c",
                            executable=exe))
    assert [r["ok"] for r in got] == [True] * 3
    assert [r["mesh_cm3"] for r in got] == pytest.approx([m.volume / 1000 for m in cubes])
    assert (tmp_path / "count").read_text().count("run") == 3


def test_gielis_evolve_slicer_adds_the_fields_to_the_final_sets_files(tmp_path, monkeypatch):
    from gielis.cli import main

    monkeypatch.setenv("COUNT", str(tmp_path / "count"))
    monkeypatch.setenv("GIELIS_SLICER", _fake_slicer(tmp_path, _WRITES_GCODE))
    monkeypatch.setenv("GIELIS_SLICER_CACHE", str(tmp_path / "cache"))
    run = tmp_path / "run"
    assert main(["evolve", "--run", str(run), "--pop", "4", "--generations", "1",
                 "--objectives", "formula_symmetry,radius_differential", "--resolution",
                 "24", "--workers", "1", "--best-files", "2", "--slicer"]) == 0
    doc = json.loads((run / "best" / "front.json").read_text(), parse_constant=pytest.fail)
    with_files = [m for m in doc if m["files"].get("stl")]
    assert with_files and all(m["slicer"]["slicer_minutes"] == pytest.approx(62.5)
                              for m in with_files)
    assert all("slicer" not in m for m in doc if not m["files"].get("stl"))
    assert (tmp_path / "count").read_text().count("run") == len(with_files)


@needs_slicer
def test_supports_are_measured_apart_from_the_part_in_a_real_slice():
    # A 6 mm post under a 40 mm bar: its arms need supports on many layers, each layer's
    # supports reached by a travel with a retraction. The part's filament (all less the
    # supports) is the mesh's volume, and the supports are what is left: when unretractions
    # were counted as support, the part read 20 % short and a shape of many small support
    # islands had more support than the whole print.
    post = box(extents=(6, 6, 20))
    arms = box(extents=(40, 6, 4))
    arms.apply_translation((0, 0, 11.9))
    tee = trimesh.util.concatenate([post, arms])
    tee.apply_translation((0, 0, -tee.bounds[0][2]))
    r = slice_mesh(tee, supports=True, infill=1.0, cache=False)
    assert r["ok"] and 0 < r["support_cm3"] < r["filament_cm3"]
    part_cm3 = (6 * 6 * 20 + 40 * 6 * 4 - 6 * 6 * 0.1) / 1000  # the union
    assert r["filament_cm3"] - r["support_cm3"] == pytest.approx(part_cm3, rel=0.05)
