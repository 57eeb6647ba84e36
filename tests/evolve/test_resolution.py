import pytest

from gielis.aesthetics import intricacy, shape_mesh
from gielis.evolve.evaluate import evaluate_genome
from gielis.shapes import PRESETS, mesh_for, preset, space


def test_evaluation_meshes_each_genome_as_its_one_mesh():
    g = PRESETS["range240-run3"][0]
    per_genome = evaluate_genome(space("0-240"), g, ("intricacy",))
    fixed = evaluate_genome(space("0-240"), g, ("intricacy",), resolution=64)
    # the one mesh, as the scoring policy holds it (at the print size, float32, welded:
    # gielis.aesthetics.shape_mesh), scores as the mesh itself does
    want = intricacy(shape_mesh(preset("range240-run3")))
    assert per_genome.measures["intricacy"] == pytest.approx(want, rel=1e-12)
    assert want == pytest.approx(intricacy(mesh_for(preset("range240-run3"))), rel=1e-6)
    assert fixed.measures["intricacy"] == pytest.approx(
        intricacy(shape_mesh(preset("range240-run3"), resolution=64)), rel=1e-12)
    assert per_genome.measures["intricacy"] != pytest.approx(fixed.measures["intricacy"])


