import math

import numpy as np
import pytest
import trimesh
from aesthetics_testshapes import rotated

from gielis.aesthetics import intricacy
from gielis.aesthetics.detail import angle_deficits
from gielis.aesthetics.registry import NotApplicable
from gielis.shapes import PRESETS, InvalidShape, Supershape, space


def _noisy(mesh, amount, seed=0):
    rng = np.random.default_rng(seed)
    m = mesh.copy()
    m.vertices *= 1 + amount * rng.standard_normal((len(m.vertices), 1))
    return m


def _corpus():
    out = {"icosphere": trimesh.creation.icosphere(4), "box": trimesh.creation.box(),
           "cylinder": trimesh.creation.cylinder(1, 0.1, sections=64),
           "torus": trimesh.creation.torus(2, 0.5)}
    for name in ("star", "heart", "range20-run1", "range60-run4", "range120-run2"):
        g = PRESETS[name][0]
        out[name] = Supershape(**g).mesh(96)
    rng = np.random.default_rng(3)
    for r in ("0-20", "0-60"):
        got = 0
        while got < 4:
            try:
                out[f"{r}-{got}"] = space(r).shape(space(r).sample(rng)).mesh(64)
                got += 1
            except InvalidShape:
                pass
    return out


def test_deficits_sum_to_gauss_bonnet():
    # Σ K_v = 2π χ for every closed mesh, χ from trimesh (an independent count)
    for name, mesh in _corpus().items():
        d, inside = angle_deficits(mesh)
        assert inside.all(), name
        assert d.sum() == pytest.approx(2 * math.pi * mesh.euler_number, abs=1e-6), name


def test_convex_shapes_score_one_and_nothing_closed_scores_less():
    corpus = _corpus()
    for name in ("icosphere", "box", "cylinder"):
        assert intricacy(corpus[name]) == pytest.approx(1.0, abs=1e-9), name
    assert intricacy(corpus["torus"]) == pytest.approx(2.0, abs=0.02)  # tight: 8π
    for name, mesh in corpus.items():
        assert intricacy(mesh) >= 1.0 - 1e-9, name


def test_smooth_below_noisy_and_detailed():
    ball = trimesh.creation.icosphere(4)
    noisy = _noisy(ball, 0.01)
    noisier = _noisy(ball, 0.05)
    assert intricacy(ball) < intricacy(noisy) < intricacy(noisier)
    star = Supershape(**PRESETS["star"][0]).mesh(96)
    assert intricacy(ball) < intricacy(star)


def test_ranks_detail_not_outline():
    # view_complexity ranks a flat disc and a cube above detailed models; this must not
    disc = trimesh.creation.cylinder(1, 0.05, sections=96)
    cube = trimesh.creation.box()
    bumpy = trimesh.creation.icosphere(4)
    v = bumpy.vertices
    bumpy.vertices = v * (1 + 0.08 * np.sin(9 * v[:, [0]]) * np.sin(9 * v[:, [1]]))
    assert intricacy(bumpy) > max(intricacy(disc), intricacy(cube))


def test_invariant_to_scale_rotation_translation():
    mesh = Supershape(**PRESETS["range20-run1"][0]).mesh(64)
    base = intricacy(mesh)
    for seed in range(3):
        m = rotated(mesh, seed)
        m.apply_scale(10.0 ** (seed - 1))
        m.apply_translation([3.0, -2.0, 5.0])
        assert intricacy(m) == pytest.approx(base, rel=1e-9)


def test_open_boundary_is_left_out():
    box = trimesh.creation.box()
    top = box.triangles_center[:, 2] > 0.49
    tray = trimesh.Trimesh(box.vertices, box.faces[~top], process=False)  # open at the top
    d, inside = angle_deficits(tray)
    assert inside.sum() == 4 and not inside[box.vertices[:, 2] > 0].any()
    assert intricacy(tray) == pytest.approx(4 * (math.pi / 2) / (4 * math.pi))
    flat = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    with pytest.raises(NotApplicable):
        intricacy(flat)
