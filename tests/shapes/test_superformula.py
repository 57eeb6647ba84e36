import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from gielis import superformula

angles = st.floats(-10, 10, allow_nan=False)
m_whole = st.integers(1, 40)
expo = st.floats(0.2, 30)
# cos(mπ/2) is 6e-17, not 0: a small n2 magnifies that to a visible error, so the exact
# symmetry tests keep n2, n3 >= 1.
expo23 = st.floats(1, 30)


def _direct(theta, m, n1, n2, n3, a=1.0, b=1.0):
    """The textbook formula with plain powers (fine for moderate exponents)."""
    t = m * theta / 4
    return (np.abs(np.cos(t) / a) ** n2 + np.abs(np.sin(t) / b) ** n3) ** (-1.0 / n1)


def test_m_zero_and_n_two_give_the_unit_circle():
    theta = np.linspace(-np.pi, np.pi, 101)
    assert np.allclose(superformula(theta, 0, 3.7, 5.1, 9.2), 1.0)
    assert np.allclose(superformula(theta, 4, 2, 2, 2), 1.0)


@given(theta=angles, m=m_whole, n1=expo, n23=expo23)
def test_m_fold_rotational_symmetry_when_n2_equals_n3(theta, m, n1, n23):
    r0 = superformula(theta, m, n1, n23, n23)
    r1 = superformula(theta + 2 * np.pi / m, m, n1, n23, n23)
    assert np.isclose(r0, r1, rtol=1e-7)


@given(theta=angles, m=m_whole, n1=expo, n2=expo23, n3=expo23)
def test_period_4pi_over_m_for_any_exponents(theta, m, n1, n2, n3):
    r0 = superformula(theta, m, n1, n2, n3)
    assert np.isclose(r0, superformula(theta + 4 * np.pi / m, m, n1, n2, n3), rtol=1e-7)


@given(theta=angles, m=m_whole, n1=expo, n2=expo23, n3=expo23)
def test_mirror_symmetry_about_theta_zero(theta, m, n1, n2, n3):
    assert np.isclose(superformula(theta, m, n1, n2, n3), superformula(-theta, m, n1, n2, n3),
                      rtol=1e-9)


@given(m=st.floats(0, 30), n1=st.floats(0.3, 20), n2=st.floats(0, 20), n3=st.floats(0, 20),
       a=st.floats(0.5, 2), b=st.floats(0.5, 2))
def test_log_space_evaluation_matches_the_direct_formula(m, n1, n2, n3, a, b):
    theta = np.linspace(-np.pi, np.pi, 257)
    want = _direct(theta, m, n1, n2, n3, a, b)
    ok = np.isfinite(want) & (want > 1e-200) & (want < 1e200)
    got = superformula(theta, m, n1, n2, n3, a, b)
    assert np.allclose(got[ok], want[ok], rtol=1e-9)


def test_huge_exponents_do_not_overflow_inside():
    # The direct formula overflows 0.5**-(240*...) long before the final radius does.
    theta = np.linspace(-np.pi, np.pi, 64)
    r = superformula(theta, 177, 106.7, 2.7, 16.5)
    assert np.all(np.isfinite(r)) and np.all(r > 0)
