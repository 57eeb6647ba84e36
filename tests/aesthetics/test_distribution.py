import numpy as np
import pytest
from scipy.stats import entropy as scipy_entropy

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


def test_entropy_against_scipy_over_every_bin():
    """Shannon entropy over all B bins, divided by log B, recomputed with SciPy on histograms
    with empty bins.

    Bug guarded: normalising by the non-empty bins (a histogram using 4 of 40 bins evenly
    would score 1, as if it were flat), or counts not turned into probabilities.
    """
    rng = np.random.default_rng(4)
    for _ in range(20):
        counts = rng.integers(0, 9, size=40) * (rng.random(40) < 0.5)
        if counts.sum() == 0:
            continue
        want = scipy_entropy(counts) / np.log(len(counts))
        assert normalized_entropy(counts) == pytest.approx(want, rel=1e-12)
    four = np.zeros(40)
    four[[1, 9, 20, 33]] = 5
    assert normalized_entropy(four) == pytest.approx(np.log(4) / np.log(40))


@pytest.mark.parametrize("counts", [np.zeros(40), -np.ones(40), np.ones((2, 20))])
def test_bad_histograms_raise(counts):
    with pytest.raises(ValueError):
        normalized_entropy(counts)


def test_dfn_checks_edges():
    with pytest.raises(ValueError, match="edges"):
        dfn(np.ones(40), np.linspace(0, 1, 10))
