import numpy as np
import pytest

from gielis import RANGE_PRESETS, ParameterError, ParameterSpace, space


@pytest.mark.parametrize("name", RANGE_PRESETS)
def test_samples_lie_in_the_range_with_whole_m_and_one_decimal(name):
    sp = space(name)
    x = sp.sample_array(np.random.default_rng(1), 500)
    hi = float(name.split("-")[1])
    assert x.min() >= 0 and x.max() <= hi
    m = x[:, [0, 4]]
    assert np.all(m == np.round(m)) and m.max() == hi  # the top whole number is reachable
    n = np.delete(x, [0, 4], axis=1)
    assert np.allclose(n, np.round(n, 1))
    assert x[:, [1, 5]].min() > 0  # n1 is never 0


def test_same_seed_same_genome():
    sp = space("0-60")
    assert sp.sample(3) == sp.sample(3)
    assert sp.sample(3) != sp.sample(4)


@pytest.mark.parametrize("name", ["0-20", "0-240", "donut"])
def test_json_round_trip(name):
    sp = space(name)
    back = ParameterSpace.from_json(sp.to_json())
    assert back == sp
    g = sp.sample(5)
    assert back.shape(g) == sp.shape(g)


@pytest.mark.parametrize("bad", ["0-x", "10-20", "abc", "0--5"])
def test_malformed_range(bad):
    with pytest.raises(ParameterError, match="range"):
        space(bad)


def test_quantize_clips_and_rounds():
    sp = space("0-20")
    q = sp.quantize(np.array([[3.6, 0.04, 25, 7.77, -1, 5.55, 1, 2]]))[0]
    assert q[0] == 4 and q[1] == 0.1 and q[2] == 20 and q[4] == 0
    assert q[3] == pytest.approx(7.8)
