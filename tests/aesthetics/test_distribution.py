import numpy as np
import pytest

from gielis.aesthetics import dfn, normalized_entropy

EDGES = np.linspace(-5, 5, 41)


def test_dfn_near_zero_for_normal_sample():
    counts = np.histogram(np.random.default_rng(1).normal(0.3, 1.1, 200000), EDGES)[0]
    assert dfn(counts, EDGES) < 0.01


def test_dfn_large_for_bimodal():
    x = np.r_[np.full(500, -3.0), np.full(500, 3.0)]
    assert dfn(np.histogram(x, EDGES)[0], EDGES) > 0.5


def test_dfn_finite_for_single_bin():
    counts = np.zeros(40)
    counts[20] = 7
    assert np.isfinite(dfn(counts, EDGES))


def test_entropy_extremes():
    assert normalized_entropy(np.ones(40)) == pytest.approx(1.0)
    one = np.zeros(40)
    one[3] = 1
    assert normalized_entropy(one) == 0.0


@pytest.mark.parametrize("counts", [np.zeros(40), -np.ones(40), np.ones((2, 20))])
def test_bad_histograms_raise(counts):
    with pytest.raises(ValueError):
        normalized_entropy(counts)


def test_dfn_checks_edges():
    with pytest.raises(ValueError, match="edges"):
        dfn(np.ones(40), np.linspace(0, 1, 10))
