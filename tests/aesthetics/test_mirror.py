import numpy as np
import pytest

from gielis.aesthetics import mirror_symmetry
from gielis.aesthetics.mirror import view_mirror_symmetry
from gielis.render import ViewSet


def _disks(*disks, size=128):
    """Two views of filled disks (angle in degrees, distance from the centre, radius in px):
    the picture and the same picture turned a quarter (roll changes nothing)."""
    yy, xx = np.mgrid[:size, :size] + 0.5 - size / 2
    img = np.zeros((size, size), bool)
    for ang, dist, rad in disks:
        cx, cy = dist * np.cos(np.radians(ang)), dist * np.sin(np.radians(ang))
        img |= (xx - cx) ** 2 + (yy - cy) ** 2 <= rad ** 2
    return ViewSet(directions=np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]),
                   silhouette=np.stack([img, np.rot90(img)]))


def test_symmetric_shapes_near_one(views):
    """A mirror plane holding the view direction makes that view's outline symmetric.

    Bug guarded: a reading that does not find the best axis (one fixed axis, the mean over
    axes, the reflection mapping a to a + α instead of 2α - a). The old assertion (> 0.98
    averaged over every view) held for 96 % of random supershapes whatever the bug; here the
    outlines are exact by construction: 1 for the sphere and for an off-centre disk (its axis
    runs through its centre), while two unequal disks at right angles score what the overlap
    of the best reflection gives, worked out by hand.
    """
    assert view_mirror_symmetry(views["sphere"]) == pytest.approx(1, abs=0.01)
    for ang in (0, 37, 90, 200):
        assert mirror_symmetry(_disks((ang, 30, 12))) == pytest.approx(1, abs=0.01)
    # disks of radius r1 at 0° and r2 < r1 at 90°, d px out: the axis through one maps the
    # other away (overlap A1 or A2); the bisector at 45° maps each onto the other (overlap
    # 2 A2, the smaller inside the larger's image): the best is max(A1, 2 A2) / (A1 + A2)
    for d, r1, r2 in ((38, 22, 15), (40, 20, 10)):
        a1, a2 = r1 ** 2, r2 ** 2
        want = max(a1, 2 * a2) / (a1 + a2)
        got = mirror_symmetry(_disks((0, d, r1), (90, d, r2)))
        assert got == pytest.approx(want, abs=0.03), (d, r1, r2, got, want)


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
