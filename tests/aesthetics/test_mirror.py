import numpy as np
import pytest

from gielis.aesthetics import mirror_symmetry
from gielis.aesthetics.mirror import view_mirror_symmetry


@pytest.mark.parametrize("name", ["sphere", "ellipsoid", "box", "star", "cube"])
def test_symmetric_shapes_near_one(views, name):
    assert mirror_symmetry(views[name]) > 0.98


def test_lopsided_clearly_less(views):
    assert mirror_symmetry(views["lopsided"]) < 0.9


def test_roll_invariant(shapes, renderer):
    rng = np.random.default_rng(2)
    d = renderer.directions
    up = np.cross(d, rng.normal(size=d.shape))
    up /= np.linalg.norm(up, axis=1)[:, None]
    a = mirror_symmetry(renderer.render(shapes["lopsided"]))
    b = mirror_symmetry(renderer.render(shapes["lopsided"], directions=d, up=up))
    assert b == pytest.approx(a, abs=0.02)


def test_per_view_range(views):
    s = view_mirror_symmetry(views["heart"])
    assert s.shape == (views["heart"].n_views,) and np.all((s >= 0) & (s <= 1))
