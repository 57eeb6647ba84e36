"""Print checks at the real size: shapes with known faults get the right verdict and number."""

import importlib
import math

import numpy as np
import pytest
import trimesh
from skimage.measure import marching_cubes
from trimesh.creation import box, cylinder, icosphere, revolve

from gielis.aesthetics import print_checks, printability, thinnest_wall
from gielis.aesthetics.printability import (
    LAYER_MM,
    ORIENTATIONS,
    ROUNDED_EDGE,
    report_scores,
    wall_thickness,
)
from gielis.shapes import PRINT_SIZE_MM, ParameterError, preset, presets
from gielis.shapes import space as shapes_space


def _solid(sdf, lo, hi, step=0.5):
    """A closed mesh of the zero level of a signed distance (negative inside), in mm."""
    axes = [np.arange(a, b + step, step) for a, b in zip(lo, hi, strict=True)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    verts, faces, _, _ = marching_cubes(sdf(grid), 0.0, spacing=(step,) * 3)
    m = trimesh.Trimesh(verts + np.asarray(lo), faces)
    m.update_faces(m.nondegenerate_faces())
    m.remove_unreferenced_vertices()
    if m.volume < 0:
        m.invert()
    return m


def _support_share(mesh, up, deg=45.0, layer=0.2):
    """Share of the area facing down steeper than ``deg`` and off the plate (recomputed)."""
    up = np.asarray(up, float)
    h = mesh.vertices @ up
    top = h[mesh.faces].max(axis=1)
    over = (-(mesh.face_normals @ up) > math.sin(math.radians(deg))) & (top > h.min() + layer)
    return mesh.area_faces[over].sum() / mesh.area


def mushroom():
    dome = [(25 * np.cos(a), 30 + 10 * np.sin(a)) for a in np.linspace(0, np.pi / 2, 12)]
    return revolve(np.array([(0, 0), (4, 0), (4, 30), *dome[:-1], (0, 40)]), sections=64)


def top_heavy():
    """A wide flat cap on a thin post 15 mm off its axis: one body, as modelled it tips."""
    def sdf(p):
        cap = (np.linalg.norm(p / [25, 25, 6] - [0, 0, 36 / 6], axis=-1) - 1) * 6
        q = p - [15, 0, 0]
        post = np.maximum(np.hypot(q[..., 0], q[..., 1]) - 3, np.maximum(-p[..., 2],
                                                                         p[..., 2] - 36))
        return np.minimum(cap, post)
    return _solid(sdf, (-27, -27, -1), (27, 27, 43))


def egg():
    """An ellipsoid tilted off every axis: it rolls in each of the six orientations."""
    m = icosphere(4, radius=1)
    m.apply_scale([20, 8, 8])
    m.apply_transform(trimesh.transformations.rotation_matrix(0.6, [0, 1, 0]))
    m.apply_transform(trimesh.transformations.rotation_matrix(0.5, [1, 0, 0]))
    return m


def two_cubes():
    b = box(extents=(10, 10, 10))
    b.apply_translation([30, 0, 0])
    return trimesh.util.concatenate([box(extents=(10, 10, 10)), b])


@pytest.mark.parametrize("mesh", [box(extents=(20, 20, 20)), icosphere(4, radius=30),
                                  cylinder(radius=10, height=40, sections=64)],
                         ids=["cube", "sphere", "cylinder"])
def test_a_cube_a_sphere_and_a_cylinder_pass_as_modelled(mesh):
    r = printability(mesh, size_mm=None)
    assert r["ok"] and r["badges"] == [] and r["reasons"] == []
    assert r["orientation"] == ORIENTATIONS[0][1] and r["verdict"].startswith("passes at ")
    assert r["parts"] == 1 and r["stable"] and r["wall_mm"] > 19


def test_the_columns_under_a_spheres_cap_are_its_support_volume():
    # Under the cap within 45° of straight down the columns hold
    # 2π ∫_0^{R/√2} r (R - √(R² - r²)) dr = 2π R³ (1/4 + 1/(6√2) - 1/3) of the sphere's 4/3 π R³.
    r = printability(icosphere(5, radius=30), size_mm=None)
    frac = 2 * (0.25 + 1 / (6 * math.sqrt(2)) - 1 / 3) / (4 / 3)
    assert r["support_columns_share"] == pytest.approx(frac, rel=0.03)
    assert r["ok"]


def test_the_supports_laid_under_a_30_mm_sphere_are_what_prusaslicer_lays():
    # PrusaSlicer 2.5 with gielis's profile lays supports of 6.4 % of a 30 mm sphere's
    # volume (benchmarks/RESULTS.md); the columns under its cap are solid, the slicer's are
    # a dense interface over a sparse base, widened around the contact.
    r = printability(icosphere(5, radius=15), size_mm=None)
    assert r["support_volume_share"] == pytest.approx(0.064, abs=0.015)


def test_the_sphere_needs_supports_under_its_45_degree_cap():
    # The cap within 45° of straight down is (1 - cos 45°) / 2 of a sphere's surface.
    r = printability(icosphere(5, radius=30), size_mm=None)
    assert r["support_share"] == pytest.approx((1 - math.cos(math.pi / 4)) / 2, abs=0.005)


def test_a_sheet_under_half_a_layer_is_thinner_than_the_first_layer_lays():
    # The slicer cuts its first layer 0.1 mm up: PrusaSlicer finds no layer in a 0.09 mm
    # plate ("No layers were detected").
    r = printability(box(extents=(60, 22, 0.09)), size_mm=None)
    assert not r["ok"] and r["badges"] == ["0.09 mm thick"]
    assert r["thickness_mm"] == pytest.approx(0.09, rel=1e-3)
    assert r["reasons"][0].startswith("0.09 mm thick along the build axis printed +z up")
    assert "below the 0.2 mm layer" in r["reasons"][0]
    assert r["checked_at"] == "60 × 22 × 0.09 mm"
    assert r["verdict"] == "0.09 mm thick at 60 × 22 × 0.09 mm"


@pytest.mark.parametrize("t", [0.1, 0.15])
def test_a_sheet_on_the_plate_half_a_layer_thick_is_laid_as_the_first_layer(t):
    # PrusaSlicer lays a 0.1 or 0.15 mm plate as one 0.2 mm layer (2.0 and 1.35 times its
    # volume, benchmarks/RESULTS.md), flat or stood up (the checks lay it flat).
    for extents in ((60, 22, t), (60, t, 22)):
        r = printability(box(extents=extents), size_mm=None)
        assert r["ok"] and r["thickness_mm"] == pytest.approx(0.2)


def test_a_thin_sheet_off_the_plate_is_still_thinner_than_a_layer():
    # A 0.1 mm sheet halfway up a post, printed either way up: it is laid as a whole
    # layer or not at all, as the mid-planes of the layers fall.
    post = box(extents=(4, 4, 10))
    post.apply_translation((0, 0, 5))
    sheet = box(extents=(30, 30, 0.1))
    sheet.apply_translation((0, 0, 5.0))
    m = trimesh.util.concatenate([post, sheet])
    pr = importlib.import_module("gielis.aesthetics.printability")
    from gielis.aesthetics.meshfacts import facts
    thick = pr._walls(m, facts(m), 1.0, pr.NOZZLE_MM, LAYER_MM, pr.TIP_MM)[1]
    assert thick[:2] == pytest.approx([0.1, 0.1])  # +z up, -z up
    flat = pr._walls(sheet, facts(sheet), 1.0, pr.NOZZLE_MM, LAYER_MM, pr.TIP_MM)[1]
    assert flat[:2] == pytest.approx([LAYER_MM, LAYER_MM])  # on the plate: one layer


def test_a_flat_fifth_of_a_millimetre_plate_is_one_layer_and_prints():
    r = printability(box(extents=(60, 22, 0.2)), size_mm=None)
    assert r["ok"] and r["orientation"] == ORIENTATIONS[0][1]
    assert r["thickness_mm"] == pytest.approx(0.2, rel=1e-3) and r["wall_mm"] > 0.4


def test_a_standing_plate_is_a_wall_below_the_nozzle_so_it_is_laid_flat():
    # 0.2 mm across in y: standing (as modelled) the nozzle would draw a 0.2 mm wall.
    r = printability(box(extents=(60, 0.2, 22)), size_mm=None)
    assert r["ok"] and r["orientation"].startswith(("+y", "-y"))
    only_up = printability(box(extents=(60, 0.2, 22)), size_mm=None, layer_mm=0.5)
    # With 0.5 mm layers no orientation holds it: lying it is under half a layer, which
    # the first layer does not reach; standing it is a wall below the nozzle on a 0.2 mm
    # edge whose first layer lays nothing, two failures, so it is laid flat.
    assert not only_up["ok"] and only_up["badges"] == ["0.2 mm thick"]


def test_a_needle_fails_on_its_diameter():
    needle = cylinder(radius=0.15, height=20, sections=32).subdivide_to_size(0.5)
    r = printability(needle, size_mm=None)
    # The ray from a side face's centroid crosses the 32-gon at 2 r cos(pi/32) standing;
    # lying (its 0.07 mm² end holds no nozzle-wide footing) a layer cuts it 2 r wide.
    assert 0.3 * math.cos(math.pi / 32) * (1 - 1e-3) <= r["wall_mm"] <= 0.3 * (1 + 1e-3)
    assert r["badges"][0] == "0.3 mm wall"  # (and lying, too narrow a first line to stand)


def test_a_thin_post_on_a_block_passes_for_the_slicer_drops_it_at_no_cost():
    # PrusaSlicer drops a 0.2 mm post standing on a 20 x 20 x 5 mm block and lays 100 % of
    # the volume (benchmarks/RESULTS.md): what the slicer loses is the post, a tenth of a
    # percent, not a failing wall.
    block, post = box(extents=(20, 20, 5)), cylinder(radius=0.1, height=15, sections=24)
    post.apply_translation((0, 0, 9.9))
    r = printability(trimesh.util.concatenate([block, post]), size_mm=None)
    assert r["ok"] and r["wall_mm"] < r["nozzle_mm"]
    # the slab behind the post's faces is its volume: half its area times its diameter
    assert r["dropped_share"] == pytest.approx(post.area * 0.2 / 2 / r["volume_mm3"], rel=0.05)


@pytest.mark.parametrize("d", [0.8, 1.0])
def test_a_needle_thicker_than_the_nozzle_loses_its_rounded_edges(d):
    # A round needle d mm across loses h (1/2 - pi/8) over its side, 4 h (1/2 - pi/8) / d
    # of its volume: PrusaSlicer lays 83 % of a 0.8 mm one and 93 % of a 2 mm one.
    needle = cylinder(radius=d / 2, height=20, sections=64)
    r = printability(needle, size_mm=None)
    expect = 4 * LAYER_MM * ROUNDED_EDGE / d
    assert r["rounded_share"] == pytest.approx(expect, rel=0.03)
    assert r["wall_mm"] >= r["nozzle_mm"] and not r["ok"]
    assert r["badges"] == [f"loses {r['lost_volume_share'] * 100:.0f} % of its volume"]


def test_a_sharp_tip_is_not_a_wall():
    # A 45° cone: the part thinner than the nozzle is a tip shorter than a millimetre.
    side = [(10 - t, t) for t in np.linspace(0, 10, 201)]
    cone = revolve(np.array([(0, 0), *side[:-1], (0, 10)]), sections=64)
    assert printability(cone, size_mm=None)["ok"]
    assert thinnest_wall(cone, size_mm=None) < printability(cone, size_mm=None)["wall_mm"]


def test_a_mushroom_needs_supports_in_every_orientation():
    m = mushroom()
    r = printability(m, size_mm=None)
    shares = {name: _support_share(m, up) for up, name in ORIENTATIONS}
    assert min(shares.values()) < 0.2  # on its side it barely overhangs ...
    stable = [n for n in shares if n.startswith(("+z", "-z"))]  # ... but rolls there
    assert not r["ok"] and r["orientation"] in stable
    assert r["support_share"] == pytest.approx(min(shares[n] for n in stable), abs=1e-9)
    assert r["support_share"] > 0.3
    assert r["badges"] == [f"needs supports on {r['support_share'] * 100:.0f} %"]  # not 20 %
    assert r["stable"] and not any(b == "falls over" for b in r["badges"])


def test_a_top_heavy_shape_falls_over_as_modelled():
    m = top_heavy()
    assert m.is_watertight and len(m.split()) == 1
    r = printability(m, size_mm=None)
    assert r["parts"] == 1
    com = m.center_mass
    # As modelled it stands on the post's 3 mm foot at x = 15, its mass near x = 0.
    assert not r["as_modelled"]["stable"]
    assert r["as_modelled"]["stability_mm"] == pytest.approx(-(15 - 3 - com[0]), abs=1.0)
    assert not r["ok"] and r["orientation"] != ORIENTATIONS[0][1]


def test_a_coarse_sphere_on_a_vertex_stands_on_the_disc_its_first_layer_cuts():
    # icosphere(3) rests on one vertex; half a 0.2 mm layer up (where a slicer cuts the
    # first layer) it is a disc of radius sqrt(2 R h - h^2) ~ 2 mm (a polygon inside it),
    # which holds its centre of mass.
    r = printability(icosphere(3, radius=20), size_mm=None)
    assert r["stable"] and r["ok"] and 1.0 < r["stability_mm"] < 2.0
    assert r["first_layer_mm2"] > 3  # the pentagon the coarse faces cut


def test_a_shape_on_a_point_does_not_stand():
    # An octahedron on a vertex: its first layer is a 0.28 mm square, no nozzle-wide footing.
    o = trimesh.convex.convex_hull(np.array([[0, 0, -10], [0, 0, 10], [10, 0, 0],
                                             [-10, 0, 0], [0, 10, 0], [0, -10, 0]], float))
    r = printability(o, size_mm=None)
    assert not r["stable"] and "falls over" in r["badges"]


def test_a_tilted_egg_falls_over_in_every_orientation():
    r = printability(egg(), size_mm=None)
    assert not r["ok"] and "falls over" in r["badges"] and r["stability_mm"] < -1
    assert r["reasons"][-1].startswith(f"printed {r['orientation']} its centre of mass")


def test_two_bodies_side_by_side_print_as_two_pieces():
    # PrusaSlicer prints them as two objects, each laying its whole volume.
    r = printability(two_cubes(), size_mm=None)
    assert r["parts"] == 2 and r["ok"] and r["parts_on_plate"] and not r["one_part"]
    assert r["verdict"] == "passes as 2 pieces at 40 × 10 × 10 mm"


def test_a_body_over_another_is_turned_so_both_stand():
    r = printability(trimesh.util.concatenate([box(extents=(10, 10, 10)), _shifted(
        box(extents=(10, 10, 10)), (0, 0, 15))]), size_mm=None)
    assert r["ok"] and r["orientation"] != ORIENTATIONS[0][1]


def test_bodies_that_cannot_all_rest_on_the_plate_are_loose_parts():
    # Apart along every axis: whichever way up, one body is laid in the air.
    r = printability(trimesh.util.concatenate([box(extents=(10, 10, 10)), _shifted(
        box(extents=(10, 10, 10)), (15, 15, 15))]), size_mm=None)
    assert r["parts"] == 2 and "2 loose parts" in r["badges"] and not r["parts_ok"]
    assert "in the air" in r["reasons"][r["badges"].index("2 loose parts")]


def _shifted(mesh, offset):
    mesh = mesh.copy()
    mesh.apply_translation(offset)
    return mesh


@pytest.mark.parametrize("shells", [
    [box(extents=(10, 10, 10)), _shifted(box(extents=(10, 10, 10)), (5, 5, 0))],
    [box(extents=(30, 4, 4)), box(extents=(4, 30, 4))],  # a cross: no vertex inside the other
    [box(extents=(20, 20, 20)), box(extents=(5, 5, 5))],  # one inside the other
    [box(extents=(10, 10, 10)), _shifted(box(extents=(10, 10, 10)), (8, 0, 0)),
     _shifted(box(extents=(10, 10, 10)), (16, 0, 0))],  # a chain of three
], ids=["overlapping", "crossing", "nested", "chain"])
def test_overlapping_closed_shells_are_one_part_as_a_slicer_unions_them(shells):
    mesh = trimesh.util.concatenate(shells)
    assert len(mesh.split(only_watertight=True)) == len(shells)
    r = printability(mesh, size_mm=None)
    assert r["parts"] == 1 and not any("loose" in b for b in r["badges"])
    union_extent = float(np.ptp(mesh.vertices, axis=0).max())
    assert r["smallest_part_mm"] == pytest.approx(union_extent)


def test_a_post_sunk_into_a_block_has_no_wall_where_the_shells_meet():
    # The post's end lies 0.1 mm under the block's top: a ray from it meets the block's
    # face, which is inside the union, not a 0.1 mm sheet (PrusaSlicer lays the full volume).
    post = _shifted(cylinder(radius=0.4, height=15, sections=24), (0, 0, 9.9))
    r = printability(trimesh.util.concatenate([box(extents=(20, 20, 5)), post]), size_mm=None)
    assert r["ok"] and r["parts"] == 1 and r["thickness_mm"] > 4
    assert r["wall_mm"] == pytest.approx(0.8 * math.cos(math.pi / 24), rel=1e-3)


def test_shells_apart_stay_apart_beside_an_overlapping_pair():
    pair = [box(extents=(10, 10, 10)), _shifted(box(extents=(10, 10, 10)), (5, 0, 0))]
    r = printability(trimesh.util.concatenate([*pair, _shifted(box(extents=(4, 4, 4)),
                                                               (40, 0, 0))]), size_mm=None)
    assert r["parts"] == 2 and r["smallest_part_mm"] == pytest.approx(4)


@pytest.mark.parametrize(("extent", "units", "likely"), [
    (0.05, "mm", "m"), (50.0, "mm", None), (2.4, "mm", "in"), (0.3, "cm", "m")])
def test_a_file_too_small_for_its_unit_gets_the_unit_it_is_likely_in(extent, units, likely):
    r = printability(box(extents=(extent,) * 3), size_mm=None, units=units)
    assert r["likely_units"] == likely
    if likely is not None:  # in that unit the part is a desktop print
        from gielis.shapes import PLAUSIBLE_MM, UNITS
        assert PLAUSIBLE_MM[0] <= extent * UNITS[likely] <= PLAUSIBLE_MM[1]
    assert "likely_units" not in printability(box(extents=(extent,) * 3))  # at 60 mm


def test_a_300_mm_part_does_not_fit_a_common_printer():
    r = printability(box(extents=(300, 50, 50)), size_mm=None)
    assert r["badges"] == ["too big"] and "220 × 220 × 250 mm" in r["reasons"][0]
    assert printability(box(extents=(300, 50, 50)), size_mm=None,
                        build_volume=(350, 350, 350))["ok"]


def test_a_20_mm_part_in_millimetres_and_in_metres():
    mm = printability(box(extents=(20, 20, 20)), size_mm=None, units="mm")
    m = printability(box(extents=(0.02, 0.02, 0.02)), size_mm=None, units="m")
    assert mm["ok"] and m["ok"] and mm["checked_at"] == m["checked_at"] == "20 × 20 × 20 mm"
    assert m["wall_mm"] == pytest.approx(mm["wall_mm"]) == pytest.approx(20)
    # The same file read as millimetres is a speck below the nozzle.
    speck = printability(box(extents=(0.02, 0.02, 0.02)), size_mm=None)
    assert not speck["ok"] and "part below nozzle" in speck["badges"]
    assert speck["checked_at"] == "0.02 × 0.02 × 0.02 mm"


def test_the_print_size_scales_every_length():
    m = preset("star").mesh(64)
    a, b = printability(m), printability(m, size_mm=2 * PRINT_SIZE_MM)
    assert max(a["size_mm"]) == pytest.approx(PRINT_SIZE_MM)
    assert b["wall_mm"] == pytest.approx(2 * a["wall_mm"])
    assert b["support_share"] == pytest.approx(a["support_share"])


def test_thresholds_are_options():
    sheet = box(extents=(60, 22, 0.09))
    assert printability(sheet, size_mm=None, nozzle_mm=0.05, layer_mm=0.05)["ok"]
    # Under half a 0.2 mm layer flat, so a 0.05 mm nozzle prints it standing, once the
    # rounded edges of 0.2 mm layers may take most of a 0.09 mm wall.
    standing = printability(sheet, size_mm=None, nozzle_mm=0.05, max_lost_volume=1.0)
    assert not standing["orientation"].startswith("+z") and standing["ok"]
    assert not printability(sheet, size_mm=None, nozzle_mm=0.05)["ok"]  # thick or lost
    m = mushroom()
    wide = printability(m, size_mm=None, max_support_share=0.5)
    # Its cap's surface share passes then, but the columns under it do not.
    assert wide["badges"][0].startswith("needs supports of")
    assert wide["support_volume_share"] > wide["max_support_volume"]
    assert printability(m, size_mm=None, max_support_share=0.5, max_support_volume=10)["ok"]
    # A looser overhang limit needs supports under less of a sphere's surface.
    sphere = icosphere(4, radius=15)
    assert printability(sphere, size_mm=None, overhang_deg=60)["support_share"] < \
        printability(sphere, size_mm=None)["support_share"]


def test_the_checks_discriminate_on_the_paper_presets():
    verdicts = {n: printability(preset(n).mesh(64)) for n in presets()}
    passed = [n for n, r in verdicts.items() if r["ok"]]
    assert 0 < len(passed) < len(verdicts)
    # The spiky range-240 shapes have walls far below the nozzle at the export size.
    assert any(b.endswith("mm wall") for b in verdicts["range240-run3"]["badges"])


def test_print_checks_numbers_match_the_report():
    m = box(extents=(60, 22, 0.09))
    r, s = printability(m), print_checks(m)
    assert s["print_ok"] == 0 and s["wall_mm"] == pytest.approx(r["wall_mm"])
    assert s["support_share"] == r["support_share"] and s["parts"] == 1
    assert print_checks(box())["print_ok"] == 1


@pytest.mark.parametrize("name, grid", [("sphere", 48), ("star", 48), ("heart", 48),
                                        ("range60-run1", 48), ("range240-run3", 48),
                                        ("range240-run3", 96), ("range20-run5", 64)])
def test_the_measure_decides_as_the_full_report_though_it_estimates_less(name, grid):
    # print_checks estimates the supports a slicer lays only when nothing else fails:
    # the same verdict and numbers as the full report, on shapes that pass (sphere, star,
    # heart), fail on their surface share (range60-run1) or their supports alone
    # (range240-run3 at 48; range20-run5), and fail on other checks besides (at 96).
    m = preset(name).mesh(grid)
    full, lazy = printability(m), printability(m, full=False)
    assert report_scores(full) == report_scores(lazy) == print_checks(m)
    assert lazy["ok"] == full["ok"] and set(lazy["badges"]) <= set(full["badges"])
    others = [b for b in full["badges"] if not b.startswith("needs supports of")]
    if not others:  # the supports decide: estimated, and the same
        assert lazy["badges"] == full["badges"]
        assert lazy["support_volume_share"] == full["support_volume_share"]


def test_open_and_badly_wound_meshes_fail_the_closed_checks():
    b = box()
    opened = printability(trimesh.Trimesh(b.vertices, b.faces[:-1]))
    assert "open mesh" in opened["badges"] and math.isnan(opened["wall_mm"])
    f = b.faces.copy()
    f[0] = f[0, ::-1]
    assert "bad winding" in printability(trimesh.Trimesh(b.vertices, f, process=False))["badges"]


def test_wall_thickness_of_a_slab():
    t = wall_thickness(box(extents=(10, 10, 0.5)))
    assert np.isfinite(t).all() and t.min() == pytest.approx(0.5, rel=1e-4)


@pytest.mark.parametrize("kw", [dict(size_mm=0), dict(size_mm=None, units="furlong")])
def test_bad_sizes_raise_parameter_errors(kw):
    with pytest.raises(ParameterError):
        printability(box(), **kw)


@pytest.mark.parametrize("kw", [dict(build_volume=(1, 2)), dict(nozzle_mm=-1),
                                dict(overhang_deg=90), dict(max_support_share=2)])
def test_bad_options_raise(kw):
    with pytest.raises(ValueError):
        printability(box(), **kw)


def test_a_run_with_print_ok_as_its_objective_ends_with_a_set_that_passes(tmp_path):
    from gielis.evolve import RunConfig, run_evolution

    cfg = RunConfig(algorithm="nsga2", objectives=("print_ok",), pop=8, generations=2,
                    seed=3, workers=1, resolution=24, range="0-60")
    res = run_evolution(cfg, tmp_path / "run", export=False, progress=lambda s: None)
    assert res.front and all(m["measures"]["print_ok"] == 1 for m in res.front)
    space = shapes_space("0-60")
    for m in res.front:
        assert printability(space.shape(m["genome"]).mesh(24))["ok"]


def test_a_run_that_requires_print_ok_keeps_only_printable_shapes(tmp_path):
    from gielis.evolve import RunConfig, RunStore, run_evolution

    cfg = RunConfig(algorithm="nsga2", objectives=("formula_symmetry", "radius_differential"),
                    require=("print_ok",), pop=8, generations=2, seed=3, workers=1,
                    resolution=24, range="0-60")
    res = run_evolution(cfg, tmp_path / "run", export=False, progress=lambda s: None)
    assert res.front and all(m["measures"]["print_ok"] == 1 for m in res.front)
    space = shapes_space("0-60")
    for m in res.front:  # recomputed from scratch, not read from the store
        assert printability(space.shape(m["genome"]).mesh(24))["ok"]
    with RunStore(tmp_path / "run" / "run.sqlite") as st:
        rows = st.evaluations()
    failing = [r for r in rows if r["valid"] and r["measures"].get("print_ok") == 0]
    assert failing, "the seed should meet some unprintable shapes"
    assert all(r["objectives"] is None and "required print_ok" in r["reason"]
               for r in failing)


def test_an_unknown_requirement_is_named(tmp_path):
    from gielis.evolve import ConfigError, RunConfig, run_evolution

    with pytest.raises(ConfigError, match="printable_please"):
        run_evolution(RunConfig(algorithm="nsga2", require=("printable_please",), pop=8,
                                generations=1, workers=1), tmp_path / "run", export=False)


def test_gielis_score_checks_a_file_at_its_own_size_in_its_units(tmp_path, capsys):
    import csv
    import json

    from gielis.cli import main
    from gielis.shapes import export_mesh

    f = export_mesh(box(extents=(0.02, 0.02, 0.02)), tmp_path / "cube-in-metres.stl")
    out = {}
    for flags in ([], ["--units", "m"], ["--size-mm", "100"]):
        js, cs = tmp_path / "s.json", tmp_path / "s.csv"
        assert main(["score", str(f), "--measures", "print_checks", "--json", str(js),
                     "--csv", str(cs), *flags]) == 0
        said = capsys.readouterr()
        table = said.out
        pr = json.loads(js.read_text())["files"][0]["printability"]
        row = next(csv.DictReader(cs.open()))
        assert pr["verdict"] in table and row["print_verdict"] == pr["verdict"]
        assert row["print_checked_at"] == pr["checked_at"]
        out[" ".join(flags)] = pr
        hints = [ln for ln in said.err.splitlines() if ln.startswith("hint:")]
        # Read in mm the 0.02 mm cube hints at metres, and the command to check it so.
        assert hints == ([f"hint: {f} is 0.02 × 0.02 × 0.02 mm read in mm; if it is drawn in "
                          "m it is 20 × 20 × 20 mm: try --units m"] if not flags else [])
    assert out[""]["checked_at"] == "0.02 × 0.02 × 0.02 mm" and not out[""]["ok"]
    assert out["--units m"]["verdict"] == "passes at 20 × 20 × 20 mm"
    assert out["--size-mm 100"]["verdict"] == "passes at 100 × 100 × 100 mm"


def test_gielis_shape_prints_the_verdict_at_the_export_size(tmp_path, capsys):
    from gielis.cli import main
    from gielis.shapes import load_mesh

    assert main(["shape", "--preset", "range240-run3", "-o", str(tmp_path / "s.stl")]) == 0
    text = capsys.readouterr().out
    line = next(x for x in text.splitlines() if x.strip().startswith("printing"))
    assert "mm wall" in line and line.endswith(" mm") and " at " in line
    assert max(load_mesh(tmp_path / "s.stl").extents) == pytest.approx(PRINT_SIZE_MM)


def test_a_share_just_over_the_limit_does_not_read_as_the_limit():
    m = mushroom()
    share = printability(m, size_mm=None)["support_share"]
    r = printability(m, size_mm=None, max_support_share=share - 0.001)
    assert r["badges"] == [f"needs supports on {share * 100:.1f} %"]


def _on_two_feet(foot_top: float):
    """A 40 mm bar on two feet 30 mm apart, each a prism 10 mm deep whose cross-section is
    a V (``foot_top`` = 0: a knife edge on the plate) or a trapezoid ``foot_top`` mm wide at
    the bottom; the feet overlap the bar, so the shells are one part."""
    bar = box(extents=(40, 10, 4))
    bar.apply_translation((0, 0, 5))
    feet = []
    for x in (-15, 15):
        half = max(foot_top / 2, 1e-3)
        pts = [(x + sx, y, z) for y in (-5, 5)
               for sx, z in ((-1.0, 3.5), (1.0, 3.5), (-half, 0.0), (half, 0.0))]
        feet.append(trimesh.convex.convex_hull(np.array(pts)))
    return trimesh.util.concatenate([bar, *feet])


def test_a_part_on_knife_edges_does_not_stand_though_their_hull_is_wide():
    # Two V feet 30 mm apart: the hull of what touches the plate is 30 x 10 mm around the
    # centre of mass, but half a layer up each foot is a 0.07 mm strip, which a slicer
    # does not lay (PrusaSlicer: "no extrusions in the first layer").
    r = printability(_on_two_feet(0.0), size_mm=None)
    assert r["as_modelled"]["stable"] is False
    flat = printability(_on_two_feet(1.0), size_mm=None)  # 1 mm wide feet: it stands
    assert flat["as_modelled"]["stable"] and flat["as_modelled"]["stability_mm"] > 4


def _on_an_edge(width: float):
    """A 20 mm long prism 8 mm tall on a flat edge ``width`` mm wide, 1 mm wider on top."""
    pts = [(x, y, z) for y in (-10, 10) for x, z in ((-width / 2, 0), (width / 2, 0),
                                                      (-width / 2 - 0.5, 8),
                                                      (width / 2 + 0.5, 8))]
    return trimesh.convex.convex_hull(np.array(pts, dtype=float))


def test_a_part_on_an_edge_too_narrow_for_the_first_perimeter_does_not_stand():
    # PrusaSlicer refuses what lays nothing in its first layer; a 0.26 mm edge 20 mm long
    # is wide enough by its area over its length (4 A / P = 0.54 mm half a layer up) but a
    # perimeter half an extrusion inside its outline does not fit in it; in 0.6 mm it does.
    narrow, wide = (printability(_on_an_edge(w), size_mm=None) for w in (0.26, 0.6))
    assert narrow["first_layer_mm2"] > 0 and narrow["first_layer_laid_mm2"] == 0
    assert not narrow["stable"] and "falls over" in narrow["badges"]
    assert wide["stable"] and wide["ok"]
    # what lays is the section (0.6125 mm wide half a layer up) less a rim each side
    inset = 0.375 * wide["nozzle_mm"]
    assert wide["first_layer_laid_mm2"] == pytest.approx((0.6125 - 2 * inset) * 20, rel=0.2)


def test_the_first_layer_is_cut_where_a_slicer_cuts_it_and_its_loops_are_measured():
    # A 20 mm cube's first layer is its 400 mm² square; a 10 mm tube's is its ring (the
    # hole's loop counts negative), not the disc around it.
    r = printability(box(extents=(20, 20, 20)), size_mm=None)
    assert r["first_layer_mm2"] == pytest.approx(400, rel=1e-9)
    ring = trimesh.creation.annulus(r_min=3, r_max=5, height=10, sections=256)
    r = printability(ring, size_mm=None)
    assert r["orientation"].startswith(("+z", "-z"))
    assert r["first_layer_mm2"] == pytest.approx(np.pi * (25 - 9), rel=2e-3)


def test_support_columns_reach_down_to_the_part_below_in_millimetres():
    # A 40 mm roof on a 6 mm post over a 40 mm base (one solid of revolution): the air
    # under the roof's overhang is 16 mm tall (down to the base), not 20 (to the plate).
    m = revolve(np.array([(0, 0), (20, 0), (20, 4), (3, 4), (3, 20), (20, 20), (20, 24),
                          (0, 24)], float), sections=64)
    assert m.is_watertight and m.volume > 0
    under_roof = (np.abs(m.triangles_center[:, 2] - 20) < 1e-9) & (m.face_normals[:, 2] < -0.99)
    pr = importlib.import_module("gielis.aesthetics.printability")
    from gielis.aesthetics.meshfacts import facts

    def columns(mesh, s):  # per orientation, mm³ (as modelled first)
        v = np.asarray(mesh.vertices) * s
        return pr._orientations(mesh, v, np.asarray(mesh.faces), facts(mesh), s,
                                pr.OVERHANG_DEG, pr.LAYER_MM)[1]

    assert columns(m, 1.0)[0] == pytest.approx(m.area_faces[under_roof].sum() * 16, rel=1e-9)
    # The same shape drawn 100 times smaller, checked at its print size (as candidates
    # are): the same columns, their area counted in mm² there too.
    small = m.copy()
    small.apply_scale(0.01)
    assert columns(small, 100.0) == pytest.approx(columns(m, 1.0), rel=1e-6)
    r = printability(small, size_mm=40.0)
    assert r["support_volume_share"] == pytest.approx(
        printability(m, size_mm=None)["support_volume_share"], rel=1e-6)


@pytest.mark.parametrize("name", ["range60-run1", "range40-run1", "star"])
def test_a_candidate_and_its_stl_and_3mf_get_one_support_estimate(name, tmp_path):
    # The supports' raster and contacts move by a cell with a micrometre, so the files a
    # maker downloads must be read as the candidate was (range60-run1's 3MF once read
    # 0.744690 where the candidate read 0.744689: its normals came from the 3MF's decimals).
    from gielis.aesthetics import shape_mesh
    from gielis.shapes.io import export_mesh

    m = shape_mesh(preset(name))
    want = printability(m)["support_volume_share"]
    for ext in ("stl", "3mf"):
        back = trimesh.load_mesh(export_mesh(m, tmp_path / f"x.{ext}"), force="mesh")
        assert printability(back)["support_volume_share"] == pytest.approx(want, rel=1e-7)
