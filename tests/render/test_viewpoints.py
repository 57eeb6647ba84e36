import itertools
import re

import numpy as np
import pytest

from gielis.render import view_captions, viewpoints


@pytest.mark.parametrize(
    "name, n", [("icosphere-42", 42), ("icosphere-162", 162), ("dodecahedron-20", 20),
                ("fibonacci-7", 7), ("fibonacci-300", 300)]
)
def test_sets_are_unit_vectors_of_the_named_size(name, n):
    d = viewpoints(name)
    assert d.shape == (n, 3)
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.array_equal(d, viewpoints(name))  # deterministic


def test_default_is_the_measures_view_set():
    from gielis.aesthetics.scoring import VIEW_SET

    assert np.array_equal(viewpoints(), viewpoints(VIEW_SET))


@pytest.mark.parametrize("name", ["icosphere-42", "icosphere-162", "dodecahedron-20"])
def test_symmetric_sets_are_spread_evenly(name):
    d = viewpoints(name)
    assert np.allclose(d.mean(axis=0), 0.0, atol=1e-12)
    # every direction has its antipode in the set (the mirror test relies on it)
    assert np.allclose(np.abs(d @ -d.T).max(axis=1), 1.0)


def test_fibonacci_is_spread_evenly():
    d = viewpoints("fibonacci-500")
    assert np.abs(d.mean(axis=0)).max() < 0.01


@pytest.mark.parametrize("bad", ["icosphere-43", "fibonacci-0", "fibonacci-x", "", 42])
def test_bad_names_raise_naming_value_and_choices(bad):
    with pytest.raises(ValueError) as err:
        viewpoints(bad)
    assert repr(bad) in str(err.value)
    assert "icosphere-42" in str(err.value) and "fibonacci-N" in str(err.value)


# -- the pictures' default: distinct-12 ----------------------------------------------------

#: The axis-aligned symmetries of supershapes and donuts: mirrors in x = 0, y = 0, z = 0,
#: half-turns about the axes and the point inversion (every sign pattern but the identity).
_AXIS_SYMMETRIES = [np.diag(s) for s in itertools.product((1, -1), repeat=3)][1:]


def _angle(u, v) -> float:
    return float(np.degrees(np.arccos(np.clip(np.dot(u, v), -1.0, 1.0))))


def test_distinct_set_has_no_antipodes_or_mirror_pairs():
    d = viewpoints("distinct-12")
    assert d.shape == (12, 3) and np.allclose(np.linalg.norm(d, axis=1), 1.0)
    for i, j in itertools.permutations(range(12), 2):
        assert _angle(d[i], -d[j]) >= 15, (i, j)  # not opposite: their outlines would mirror
        for g in _AXIS_SYMMETRIES:  # not a mirror image or a half-turn of another view
            assert _angle(g @ d[i], d[j]) >= 15, (i, j, np.diag(g))


def test_distinct_set_has_no_duplicates_for_a_star_or_cube():
    d = viewpoints("distinct-12")
    for n in (3, 4, 5, 6):  # n-fold about z with the supershape's mirrors in y = 0 and z = 0
        for k, my, mz in itertools.product(range(n), (1, -1), (1, -1)):
            a = 2 * np.pi * k / n
            rot = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
            g = rot @ np.diag([1, my, mz])
            for i, j in itertools.permutations(range(12), 2):
                assert _angle(g @ d[i], d[j]) >= 5, (n, k, i, j)


def test_distinct_set_sees_every_octant():
    # a shape with no symmetry is seen from every side
    d = viewpoints("distinct-12")
    octants = {tuple(np.sign(v).astype(int)) for v in d if (np.abs(v) > 0.1).all()}
    assert len(octants) == 8


def test_captions_name_the_direction():
    d = viewpoints("distinct-12")
    caps = view_captions(d)
    assert caps[:2] == ["front: az 0° el 0°", "top: el 90°"]
    for v, cap in zip(d, caps, strict=True):
        nums = [float(x) for x in re.findall(r"-?\d+", cap)]
        az, el = (0.0, nums[0]) if len(nums) == 1 else nums
        a, e = np.radians(az), np.radians(el)
        back = [np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)]
        assert _angle(v, back) < 1.0, cap
