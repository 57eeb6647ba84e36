import math

import numpy as np
import pytest

from gielis.shapes import PRESETS, ParameterError, Supershape, mesh_for, preset, resolution_for
from gielis.shapes.sampling import EXPORT_LADDER, RENDER_FLOOR, chord_error_mm


def test_more_lobes_and_sharper_exponents_need_more_samples():
    base = dict(m1=6, n11=10, n12=10, n13=10, m2=6, n21=10, n22=10, n23=10)
    u0, v0 = resolution_for(Supershape(**base), "measure")
    u1, v1 = resolution_for(Supershape(**dict(base, m1=60, m2=60)), "measure")
    u2, _ = resolution_for(Supershape(**dict(base, m1=60, n11=1)), "measure")
    assert u1 > u0 and v1 > v0 and u2 > u1


def test_render_grid_floor_and_cap():
    assert resolution_for(preset("cube"), "render") == (RENDER_FLOOR, RENDER_FLOOR)
    # m2 = 189: capped at one sample per two pixels of a 128 px outline
    assert resolution_for(preset("range240-run3"), "render") == (
        math.ceil(math.pi * 64), math.ceil(math.pi * 32))
    big = resolution_for(preset("range240-run3"), "render", view_size=256)
    assert big[0] > 202


def test_mesh_on_a_u_by_v_grid_is_closed():
    u, v = 90, 40
    mesh = preset("star").mesh((u, v))
    assert len(mesh.vertices) == u * (v - 1) + 2 and len(mesh.faces) == 2 * u * (v - 1)
    assert mesh.is_watertight and mesh.euler_number == 2 and mesh.volume > 0
    with pytest.raises(ParameterError):
        preset("star").mesh((2, 40))


def test_chord_error_of_a_sphere_is_the_sagitta():
    sphere = Supershape(**PRESETS["sphere"][0])
    # radius 30 mm at a 60 mm print; 64 longitudes: sagitta 30 (1 - cos(π/64))
    assert chord_error_mm(sphere, 64, 64) == pytest.approx(30 * (1 - math.cos(math.pi / 64)),
                                                         rel=1e-3)


@pytest.mark.parametrize("name", ["star", "range20-run1", "range60-run4", "heart"])
def test_export_grid_is_the_coarsest_within_tolerance(name):
    shape = preset(name)
    u, v = resolution_for(shape, "export", tolerance_mm=0.2)
    assert chord_error_mm(shape, u, v) <= 0.2
    # one step coarser on either side breaks the tolerance (unless already the coarsest)
    if u > EXPORT_LADDER[0]:
        coarser = EXPORT_LADDER[EXPORT_LADDER.index(u) - 1]
        assert chord_error_mm(shape, coarser, v) > 0.2
    tighter = resolution_for(shape, "export", tolerance_mm=0.05)
    assert tighter[0] >= u and tighter[1] >= v


def test_export_mesh_follows_the_formula_within_tolerance():
    # independent check: the fine formula points lie within the tolerance of the coarse
    # mesh's rings (distance to the polygon of each ring, at print scale)
    shape = preset("star")
    u, v = resolution_for(shape, "export", tolerance_mm=0.1)
    fine = shape.vertices((u * 8, v))
    coarse = shape.vertices((u, v))
    scale = 60.0 / np.ptp(shape.vertices(512), axis=0).max()
    worst = 0.0
    for j in range(v - 1):
        ring_f = fine[j * u * 8:(j + 1) * u * 8, :2] * scale
        ring_c = coarse[j * u:(j + 1) * u, :2] * scale
        a, b = ring_c, np.roll(ring_c, -1, axis=0)
        seg = np.repeat(np.arange(u), 8)
        p = ring_f
        d = b[seg] - a[seg]
        t = np.clip(((p - a[seg]) * d).sum(1) / (d * d).sum(1), 0, 1)
        dist = np.linalg.norm(p - (a[seg] + t[:, None] * d), axis=1)
        worst = max(worst, dist.max())
    assert worst <= 0.1 + 1e-9


def test_mesh_for_uses_the_grid_or_a_fixed_one():
    shape = preset("range120-run1")
    assert len(mesh_for(shape, "render").vertices) == len(
        shape.mesh(shape.resolution_for("render")).vertices)
    assert len(mesh_for(shape, "render", resolution=32).vertices) == 32 * 31 + 2
    with pytest.raises(ParameterError):
        resolution_for(shape, "paint")
