import numpy as np
import pytest

from gielis import Donut, ParameterError, donut_space

BASE = dict(m1=5, n11=3, n12=4, n13=7, m2=3, n21=2, n22=5, n23=1)


@pytest.mark.parametrize("c", [0, 1, 2])
def test_whole_twist_with_both_wraps_is_a_closed_torus(c):
    d = Donut(**BASE, t=2.5, c=c, U=40, V=24)
    m = d.mesh()
    assert m.is_watertight and m.is_winding_consistent
    assert m.euler_number == 0
    assert m.volume > 0
    assert len(m.faces) == 2 * 40 * 24


def test_whole_twist_closes_the_seam_geometrically():
    d = Donut(**BASE, t=2.5, c=2, U=40, V=24, u_wrap=False)
    v = d.vertices().reshape(41, 24, 3)
    assert np.allclose(v[0], v[-1], atol=1e-9)  # u = 0 and u = 1 coincide


def test_circle_radii_give_a_round_torus():
    d = Donut(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1, t=3, c=0, U=64, V=32, R=1)
    v = d.vertices()
    ring = np.hypot(v[:, 0], v[:, 1])
    # distance from the tube's centre circle (radius t) is r2 = 1
    assert np.allclose(np.hypot(ring - 3, v[:, 2]), 1.0)


def test_open_wraps_leave_boundaries():
    m = Donut(**BASE, u_wrap=False, v_wrap=True, U=20, V=20).mesh()
    assert not m.is_watertight


def test_the_grid_is_the_genome_not_the_resolution():
    d = Donut(**BASE, U=30, V=17)
    assert len(d.mesh(resolution=96).faces) == len(d.mesh().faces) == 2 * 30 * 17


def test_bad_grid_is_rejected():
    with pytest.raises(ParameterError, match="U=2.5"):
        Donut(**BASE, U=2.5)


def test_random_donuts_from_the_space_are_closed():
    sp = donut_space()
    rng = np.random.default_rng(7)
    for _ in range(20):
        m = sp.shape(sp.sample(rng)).mesh()
        assert m.is_watertight and m.euler_number == 0
