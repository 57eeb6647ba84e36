import numpy as np
import pytest
from gielis.render import viewpoints


@pytest.mark.parametrize(
    "name, n", [("icosphere-42", 42), ("icosphere-162", 162), ("dodecahedron-20", 20),
                ("fibonacci-7", 7), ("fibonacci-300", 300)]
)
def test_sets_are_unit_vectors_of_the_named_size(name, n):
    d = viewpoints(name)
    assert d.shape == (n, 3)
    assert np.allclose(np.linalg.norm(d, axis=1), 1.0)
    assert np.array_equal(d, viewpoints(name))  # deterministic


def test_default_is_icosphere_42():
    assert np.array_equal(viewpoints(), viewpoints("icosphere-42"))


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
