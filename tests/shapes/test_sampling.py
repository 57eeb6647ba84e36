import math

import numpy as np
import pytest

from gielis.shapes import (
    PRESETS,
    InvalidShape,
    ParameterError,
    Supershape,
    mesh_for,
    preset,
    resolution_for,
    supershape_space,
)
from gielis.shapes.sampling import (
    MAX_GRID,
    ProfileGrid,
    chord_error_mm,
    profile_grid,
)


def test_more_lobes_and_sharper_exponents_need_more_samples():
    base = dict(m1=6, n11=10, n12=10, n13=10, m2=6, n21=10, n22=10, n23=10)
    u0, v0 = resolution_for(Supershape(**base), "measure")
    u1, v1 = resolution_for(Supershape(**dict(base, m1=60, m2=60)), "measure")
    u2, _ = resolution_for(Supershape(**dict(base, m1=60, n11=1)), "measure")
    assert u1 > u0 and v1 > v0 and u2 > u1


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
    assert chord_error_mm(sphere, 64) == pytest.approx(30 * (1 - math.cos(math.pi / 64)),
                                                     rel=1e-3)


def test_a_sphere_gets_about_the_fewest_longitudes_its_sagitta_allows():
    g = profile_grid(preset("sphere"), tolerance_mm=0.2)
    # the sagitta 30 (1 - cos(π/U)) <= 0.2 mm needs U >= 28; splitting halves overshoot
    need = math.ceil(math.pi / math.acos(1 - 0.2 / 30))
    assert need <= g.size[0] <= 2 * need
    assert chord_error_mm(preset("sphere"), g) <= 0.2


def _genomes(n, rng="0-60"):
    sp = supershape_space(rng)
    out, i = [], 0
    while len(out) < n:
        s = sp.shape(sp.sample(i))
        i += 1
        try:
            s.check(64)
        except InvalidShape:
            continue
        out.append(s)
    return out


@pytest.mark.parametrize("shape", [preset(n) for n in ("star", "cube", "heart", "range20-run1",
                                                       "range60-run4")] + _genomes(8),
                         ids=lambda s: s.describe()[:30])
def test_the_one_mesh_follows_the_formula_within_tolerance(shape):
    g = profile_grid(shape)
    if g.size[0] < MAX_GRID[0] and g.size[1] < MAX_GRID[1]:
        # measured between the grid's own points, independently of the fine samples
        assert chord_error_mm(shape, g) <= 0.2 * 1.02
    mesh = shape.mesh(g)
    u, v = g.size
    assert mesh.is_watertight and mesh.euler_number == 2 and mesh.volume > 0
    assert len(mesh.faces) == 2 * u * (v - 1)
    assert np.all(np.diff(g.theta) > 0) and np.all(np.diff(g.phi) > 0)
    assert g.theta[0] == -np.pi and g.phi[0] == -np.pi / 2 and g.phi[-1] == np.pi / 2


def test_rings_follow_the_formula_between_the_mesh_longitudes():
    # independent of chord_error_mm: fine formula points on each ring of the mesh lie
    # within the tolerance of that ring's polygon, at print scale
    shape = preset("star")
    g = profile_grid(shape, tolerance_mm=0.1)
    k = 8
    t = np.concatenate([g.theta, [np.pi]])
    fine_theta = (t[:-1, None] + np.diff(t)[:, None] * np.arange(k)[None, :] / k).ravel()
    fine = shape.vertices(ProfileGrid(fine_theta, g.phi))
    coarse = shape.vertices(g)
    u, v = g.size
    scale = 60.0 / np.ptp(shape.vertices(512), axis=0).max()
    worst = 0.0
    for j in range(v - 1):
        ring_f = fine[j * u * k:(j + 1) * u * k, :2] * scale
        a = coarse[j * u:(j + 1) * u, :2] * scale
        b = np.roll(a, -1, axis=0)
        seg = np.repeat(np.arange(u), k)
        d = b[seg] - a[seg]
        s = np.clip(((ring_f - a[seg]) * d).sum(1) / (d * d).sum(1), 0, 1)
        worst = max(worst, np.linalg.norm(ring_f - (a[seg] + s[:, None] * d), axis=1).max())
    assert worst <= 0.1 * 1.02


def test_tighter_tolerance_more_points_and_equal_genomes_equal_meshes():
    shape = preset("range60-run4")
    loose, tight = profile_grid(shape, tolerance_mm=0.4), profile_grid(shape, tolerance_mm=0.1)
    assert tight.size[0] > loose.size[0] and tight.size[1] >= loose.size[1]
    a = mesh_for(Supershape(**shape.to_dict()))
    b = mesh_for(Supershape(**shape.to_dict()))
    assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
    # "render" and "export" name what the mesh is used for: it is the same mesh
    assert np.array_equal(mesh_for(shape, "render").vertices,
                          mesh_for(shape, "export").vertices)


def test_mesh_for_uses_the_grid_or_a_fixed_one():
    shape = preset("range120-run1")
    assert len(mesh_for(shape).vertices) == len(shape.mesh(shape.resolution_for()).vertices)
    assert len(mesh_for(shape, resolution=32).vertices) == 32 * 31 + 2
    with pytest.raises(ParameterError):
        resolution_for(shape, "paint")
