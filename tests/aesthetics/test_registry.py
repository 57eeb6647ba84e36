import inspect

import numpy as np
import pytest

import gielis.aesthetics as aesthetics
from gielis.aesthetics.registry import DIRECTIONS, INPUTS, register


def test_every_measure_is_described():
    reg = aesthetics.measures()
    assert {"view_complexity", "normal_hist", "area_hist", "axis_symmetry", "mirror_symmetry",
            "formula_symmetry", "paper_fitness", "paper_fitness_power",
            "radius_differential", "faces", "print_checks", "thinnest_wall"} <= set(reg)
    for name, m in reg.items():
        assert m.direction in DIRECTIONS
        assert set(m.needs) <= set(INPUTS)
        lo, hi = m.range
        assert lo <= hi
        params = inspect.signature(m.func).parameters
        assert all(n in params for n in m.needs), name
        for section in ("Returns", "References", "Examples"):
            assert section in m.doc, f"{name} docstring lacks {section}"


def test_default_set_is_flagged_and_excludes_costly():
    assert set(aesthetics.DEFAULT) == {n for n, m in aesthetics.measures().items() if m.default}
    assert "thinnest_wall" not in aesthetics.DEFAULT
    assert "view_complexity" in aesthetics.DEFAULT


def test_adding_a_measure_is_one_decorated_function():
    @register("test_only_measure", direction="target", target=0.5, range=(0, 1),
              needs=("mesh",))
    def f(mesh):
        """Test measure."""
        return 0.5

    try:
        import trimesh
        s = aesthetics.score(trimesh.creation.box(), measures=["test_only_measure"])
        assert s == {"test_only_measure": 0.5}
    finally:
        from gielis.aesthetics import registry
        registry._REGISTRY.pop("test_only_measure")


@pytest.mark.parametrize("kw", [dict(direction="up"), dict(needs=("pixels",)),
                                dict(direction="target"), dict(range=(1, 0))])
def test_register_rejects_bad_declarations(kw):
    args = dict(direction="maximize", range=(0, 1), needs=("mesh",)) | kw
    with pytest.raises(ValueError):
        register("bad_measure", **args)(lambda mesh: 0.0)


def test_duplicate_name_rejected():
    with pytest.raises(ValueError, match="already registered"):
        register("axis_symmetry", direction="maximize", range=(0, 1), needs=("mesh",))(
            lambda mesh: np.nan)


def test_unknown_measure_names_known_ones():
    with pytest.raises(ValueError, match="view_complexity"):
        aesthetics.get("beauty")
