import pytest

from gielis.aesthetics import intricacy
from gielis.evolve.evaluate import evaluate_genome
from gielis.shapes import PRESETS, mesh_for, preset, space


def test_evaluation_meshes_each_genome_on_its_own_grid():
    g = PRESETS["range240-run3"][0]
    per_genome = evaluate_genome(space("0-240"), g, ("intricacy",))
    fixed = evaluate_genome(space("0-240"), g, ("intricacy",), resolution=64)
    want = intricacy(mesh_for(preset("range240-run3"), "render", view_size=128))
    assert per_genome.measures["intricacy"] == pytest.approx(want, rel=1e-12)
    assert fixed.measures["intricacy"] == pytest.approx(
        intricacy(preset("range240-run3").mesh(64)), rel=1e-12)
    assert per_genome.measures["intricacy"] != pytest.approx(fixed.measures["intricacy"])
