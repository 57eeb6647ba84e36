import math

import numpy as np
import pytest
import trimesh
from aesthetics_testshapes import RANGE20_RUN1, SPHERE, STAR, supershape

import gielis.aesthetics as aesthetics
import gielis.aesthetics.formula as formula
from gielis.aesthetics import (
    faces,
    fitness_eq2_p000,
    fitness_eq3_p000_log10,
    fitness_eq5_p001,
    paper_fitness,
    paper_fitness_power,
    radius_differential,
)
from gielis.aesthetics.registry import NotApplicable
from gielis.shapes import PRESETS, Supershape


def _by_hand(mesh):
    sd = mesh.vertices.std(axis=0)
    return (200000 - float(mesh.volume)) + sd.sum()


def test_the_three_equations_from_a_mesh_by_hand():
    # paper 001 Table I run 1: m1=5, m2=11, n11=7.1, n12=8.3, n13=6.1, n21=12.8, n22=4.9, n23=17.5
    mesh = supershape(RANGE20_RUN1)
    d, k, den = _by_hand(mesh), abs(4.9 - 17.5), 5 + 11 + 1
    assert fitness_eq2_p000(mesh, RANGE20_RUN1, grid="mesh") == pytest.approx(d / den, rel=1e-12)
    assert fitness_eq5_p001(mesh, RANGE20_RUN1, grid="mesh") == pytest.approx(d / den * k)
    assert fitness_eq3_p000_log10(mesh, RANGE20_RUN1, grid="mesh") == pytest.approx(
        k * math.log10(d) - math.log10(den))
    assert d / den == pytest.approx(200000 / 17, rel=1e-3)  # a unit-size shape: V̄ ≪ 2e5


def test_aliases_name_the_same_equations():
    mesh = supershape(RANGE20_RUN1)
    old = paper_fitness_power(mesh, RANGE20_RUN1)
    assert paper_fitness(mesh, RANGE20_RUN1) == fitness_eq2_p000(mesh, RANGE20_RUN1)
    assert old["paper_fitness_factor"] == fitness_eq5_p001(mesh, RANGE20_RUN1)
    assert old["paper_fitness_power_log10"] == fitness_eq3_p000_log10(mesh, RANGE20_RUN1)


def test_eq5_is_zero_and_eq3_minus_inf_without_a_layer_difference():
    g = dict(RANGE20_RUN1, n22=5.0, n23=5.0)
    assert fitness_eq5_p001(None, g) == 0.0
    assert fitness_eq3_p000_log10(None, g) == -math.inf
    assert fitness_eq2_p000(None, g) > 0


def test_formula_grid_gives_the_vertex_sigma_of_the_same_grid(monkeypatch):
    # σ from the factors' 1-D samples is exactly the σ of the mesh's vertices on that grid
    monkeypatch.setattr(formula, "_resolution_for", lambda shape, use: (96, 80))
    formula._formula_facts.cache_clear()
    try:
        mesh = Supershape(**RANGE20_RUN1).mesh((96, 80))
        vol, sd, extent = formula._formula_facts(tuple(RANGE20_RUN1[g] for g in
                                                       formula.GENES) + (1.0,) * 4)
    finally:
        formula._formula_facts.cache_clear()
    assert sd == pytest.approx(mesh.vertices.std(axis=0), rel=1e-9)
    assert extent == pytest.approx(mesh.extents.max(), rel=1e-9)
    assert vol == pytest.approx(mesh.volume, rel=5e-3)  # the integral vs the polyhedron


def test_formula_volume_of_a_sphere_and_a_fine_mesh():
    vol, _, _ = formula._formula_facts(tuple(SPHERE[g] for g in formula.GENES) + (1.0,) * 4)
    assert vol == pytest.approx(4 * math.pi / 3, rel=1e-5)
    fine = Supershape(**STAR).mesh(512)
    vol, sd, _ = formula._formula_facts(tuple(STAR[g] for g in formula.GENES) + (1.0,) * 4)
    assert vol == pytest.approx(fine.volume, rel=5e-4)
    assert sd == pytest.approx(fine.vertices.std(axis=0), rel=1e-2)


def test_volume_term_moves_f_by_about_half_a_percent_at_most_in_genome_units():
    # the issue read "at most 0.25 %" from the 64-grid meshes; the converged volumes reach 0.52 %
    for name, (g, _) in PRESETS.items():
        if name in ("heart",):
            continue
        d = formula.dividend(None, g)
        assert abs(d - 200000) / 200000 <= 0.006, name  # 0.52 % at most (Table V run 3)


def test_print_reading_of_a_box_bounds_its_bulk():
    box = trimesh.creation.box(extents=(2, 2, 2))  # V = 8, σ = 1 each in genome units
    g = dict(SPHERE, m1=1, m2=2)
    assert fitness_eq2_p000(box, g, grid="mesh") == pytest.approx((200000 - 8 + 3) / 4)
    # at 60 mm: V̄ = 216000 mm³, σ = 30 mm each: the dividend goes negative
    at60 = fitness_eq2_p000(box, g, grid="mesh", units="print", print_size_mm=60)
    assert at60 == pytest.approx((200000 - 216000 + 90) / 4)
    with pytest.raises(NotApplicable, match="not positive"):
        fitness_eq3_p000_log10(box, dict(g, n23=3), grid="mesh", units="print")
    s = aesthetics.score(box, genome=g, measures=["fitness_eq2_p000_print"],
                         options={"fitness_eq2_p000_print": {"print_size_mm": 60, "grid": "mesh"}})
    assert s["fitness_eq2_p000_print"] == pytest.approx(at60)


def test_print_reading_prefers_slender_shapes_at_one_size():
    fat = dict(SPHERE, m1=1, m2=1)
    slender = dict(fat, m1=2, n11=0.5, n12=6.7, n13=6.8)  # paper 001 Table I run 5's r1
    assert (fitness_eq2_p000(None, slender, units="print")
            > fitness_eq2_p000(None, fat, units="print"))


def test_power_reading_does_not_overflow():
    g = dict(STAR, n22=0.0, n23=240.0)
    f = fitness_eq3_p000_log10(supershape(STAR), g)
    assert np.isfinite(f) and f > 300


def test_open_mesh_is_not_applicable():
    box = trimesh.creation.box()
    open_box = trimesh.Trimesh(box.vertices, box.faces[:-2])
    with pytest.raises(NotApplicable, match="watertight"):
        fitness_eq2_p000(open_box, STAR, grid="mesh")


def test_radius_differential_sphere_is_one():
    assert radius_differential(SPHERE) == 1.0
    assert radius_differential(dict(m1=4, n11=2, n12=2, n13=2, m2=4, n21=2, n22=2,
                                    n23=2)) == pytest.approx(1.0)


def test_radius_differential_matches_vertex_norms():
    mesh = supershape(STAR)  # gielis puts the formula's origin at the mesh origin
    r = np.linalg.norm(mesh.vertices, axis=1)
    assert radius_differential(STAR, resolution=64) == pytest.approx(r.max() / r.min(), rel=1e-9)
    mesh = Supershape(**RANGE20_RUN1).mesh((90, 70))
    r = np.linalg.norm(mesh.vertices, axis=1)
    assert radius_differential(RANGE20_RUN1, resolution=(90, 70)) == pytest.approx(
        r.max() / r.min(), rel=1e-9)


def test_radius_differential_is_the_formulas_not_an_aliased_grids():
    # paper 001 Table V run 3 (m2 = 189): 16.95 on a 64 grid, 23.1 converged
    g = PRESETS["range240-run3"][0]
    converged = radius_differential(g, resolution=(1 << 18, 1 << 18))
    assert radius_differential(g) == pytest.approx(converged, rel=1e-3)
    assert radius_differential(g, resolution=64) < 0.8 * converged
    for name, (g, _) in PRESETS.items():
        ref = radius_differential(g, resolution=(1 << 17, 1 << 17))
        assert radius_differential(g) == pytest.approx(ref, rel=2e-3), name


def test_faces_is_u_plus_v():
    assert faces({"U": 40, "V": 25, "m1": 3}) == 65
    s = aesthetics.score(None, genome=STAR, measures=["faces"], explain=True)
    assert math.isnan(s["faces"]) and "U" in s.reasons["faces"]


def test_radius_differential_not_for_donuts():
    with pytest.raises(NotApplicable, match="donut"):
        radius_differential(dict(SPHERE, t=2.0, c=0.0, U=64, V=32, R=1.0))
