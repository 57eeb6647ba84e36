import math

import gielis.aesthetics as aesthetics
import numpy as np
import pytest
import trimesh
from aesthetics_testshapes import RANGE20_RUN1, SPHERE, STAR, supershape
from gielis.aesthetics import faces, paper_fitness, paper_fitness_power, radius_differential
from gielis.aesthetics.registry import NotApplicable


def test_paper_fitness_hand_computed_for_range20_run1():
    # paper 001 Table I run 1: m1=5, m2=11, n11=7.1, n12=8.3, n13=6.1, n21=12.8, n22=4.9, n23=17.5
    mesh = supershape(RANGE20_RUN1)
    vol = float(mesh.volume)
    sd = mesh.vertices.std(axis=0)
    by_hand = ((200000 - vol) + sd[0] + sd[1] + sd[2]) / (5 + 11 + 1)
    assert paper_fitness(mesh, RANGE20_RUN1) == pytest.approx(by_hand, rel=1e-12)
    assert by_hand == pytest.approx(200000 / 17, rel=1e-3)  # a unit-size shape: V̄ ≪ 2e5
    f = paper_fitness_power(mesh, RANGE20_RUN1)
    k = abs(4.9 - 17.5)
    assert f["paper_fitness_factor"] == pytest.approx(by_hand * k)
    assert f["paper_fitness_power_log10"] == pytest.approx(
        k * math.log10(by_hand * 17) - math.log10(17))


def test_paper_fitness_with_a_known_volume():
    box = trimesh.creation.box(extents=(2, 2, 2))  # V = 8; vertices at ±1: σ = 1 each
    g = dict(SPHERE, m1=1, m2=2)
    assert paper_fitness(box, g) == pytest.approx((200000 - 8 + 3) / 4)


def test_power_reading_does_not_overflow():
    g = dict(STAR, n22=0.0, n23=240.0)
    f = paper_fitness_power(supershape(STAR), g)
    assert np.isfinite(f["paper_fitness_power_log10"]) and f["paper_fitness_power_log10"] > 300


def test_open_mesh_is_not_applicable():
    box = trimesh.creation.box()
    open_box = trimesh.Trimesh(box.vertices, box.faces[:-2])
    with pytest.raises(NotApplicable, match="watertight"):
        paper_fitness(open_box, STAR)


def test_radius_differential_sphere_is_one():
    assert radius_differential(SPHERE) == 1.0
    assert radius_differential(dict(m1=4, n11=2, n12=2, n13=2, m2=4, n21=2, n22=2,
                                    n23=2)) == pytest.approx(1.0)


def test_radius_differential_matches_vertex_norms():
    mesh = supershape(STAR)  # gielis puts the formula's origin at the mesh origin
    r = np.linalg.norm(mesh.vertices, axis=1)
    assert radius_differential(STAR) == pytest.approx(r.max() / r.min(), rel=1e-9)


def test_faces_is_u_plus_v():
    assert faces({"U": 40, "V": 25, "m1": 3}) == 65
    s = aesthetics.score(None, genome=STAR, measures=["faces"], explain=True)
    assert math.isnan(s["faces"]) and "U" in s.reasons["faces"]


def test_radius_differential_not_for_donuts():
    with pytest.raises(NotApplicable, match="donut"):
        radius_differential(dict(SPHERE, t=2.0, c=0.0, U=64, V=32, R=1.0))
