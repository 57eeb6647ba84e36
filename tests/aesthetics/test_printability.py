import numpy as np
import pytest
import trimesh
from aesthetics_testshapes import RANGE20_RUN5, STAR, supershape
from gielis.aesthetics import print_checks, printability, thinnest_wall
from gielis.aesthetics.printability import wall_thickness


def test_closed_box_prints():
    r = printability(trimesh.creation.box())
    assert r["ok"] and r["reasons"] == []
    assert r["thinnest_wall_mm"] == pytest.approx(100, rel=0.02)


def test_open_mesh_flagged():
    box = trimesh.creation.box()
    r = printability(trimesh.Trimesh(box.vertices, box.faces[:-1]))
    assert not r["ok"] and not r["watertight"]
    assert any("watertight" in s for s in r["reasons"])


def test_inverted_mesh_flagged():
    box = trimesh.creation.box()
    box.invert()
    r = printability(box)
    assert not r["ok"] and not r["volume_positive"]


def test_inconsistent_winding_flagged():
    box = trimesh.creation.box()
    f = box.faces.copy()
    f[0] = f[0][::-1]
    c = print_checks(trimesh.Trimesh(box.vertices, f, process=False))
    assert c["winding_consistent"] == 0 and c["printable_basic"] == 0


def test_build_volume():
    r = printability(trimesh.creation.box(), size_mm=250)
    assert not r["fits_build_volume"] and any("build volume" in s for s in r["reasons"])
    assert printability(trimesh.creation.box(), size_mm=250,
                        build_volume=(300, 300, 300))["fits_build_volume"]


def test_paper001_table1_run5_is_flagged_too_thin():
    r = printability(supershape(RANGE20_RUN5))
    assert not r["ok"]
    assert r["thinnest_wall_mm"] < 1.0
    assert any("wall" in s for s in r["reasons"])


def test_star_preset_prints():
    assert printability(supershape(STAR))["ok"]


def test_wall_thickness_of_a_slab():
    slab = trimesh.creation.box(extents=(10, 10, 0.5))
    th = wall_thickness(slab, n_rays=200)
    assert np.nanmin(th) == pytest.approx(0.5, rel=1e-3)
    assert thinnest_wall(slab, size_mm=100, n_rays=200) == pytest.approx(5.0, rel=1e-3)


@pytest.mark.parametrize("kw", [dict(size_mm=0), dict(build_volume=(1, 2)),
                                dict(min_wall_mm=-1)])
def test_bad_options(kw):
    with pytest.raises(ValueError):
        printability(trimesh.creation.box(), **kw)
