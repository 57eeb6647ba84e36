import numpy as np
import pytest

from gielis.aesthetics import intricacy, render_views
from gielis.evolve.evaluate import evaluate_genome
from gielis.shapes import PRESETS, InvalidShape, mesh_for, preset, space
from gielis.shapes.sampling import view_mesh_for


def test_evaluation_meshes_each_genome_as_its_one_mesh():
    g = PRESETS["range240-run3"][0]
    per_genome = evaluate_genome(space("0-240"), g, ("intricacy",))
    fixed = evaluate_genome(space("0-240"), g, ("intricacy",), resolution=64)
    # the candidate is scored as its file holds it (float32 coordinates): rel 1e-6
    want = intricacy(mesh_for(preset("range240-run3")))
    assert per_genome.measures["intricacy"] == pytest.approx(want, rel=1e-6)
    assert fixed.measures["intricacy"] == pytest.approx(
        intricacy(preset("range240-run3").mesh(64)), rel=1e-6)
    assert per_genome.measures["intricacy"] != pytest.approx(fixed.measures["intricacy"])


def _shapes():
    sp = space("0-60")
    out, i = [preset("range60-run4"), preset("range120-run1")], 0
    while len(out) < 6:
        s = sp.shape(sp.sample(100 + i))
        i += 1
        try:
            s.check(64)
        except InvalidShape:
            continue
        out.append(s)
    return out


#: What the reduced view mesh may change, per view, against the full mesh (measured over
#: 25 shapes, 2026-12-18: worst view 0.957, median view 0.995).
VIEW_IOU_MIN, VIEW_IOU_MEDIAN = 0.95, 0.985


@pytest.mark.parametrize("shape", _shapes(), ids=lambda s: s.describe()[:24])
def test_the_views_reduced_mesh_draws_the_full_meshs_silhouettes(shape):
    full = mesh_for(shape)
    small = view_mesh_for(shape, full)
    a = render_views(full, "view_complexity").silhouette.astype(bool)
    b = render_views(small, "view_complexity").silhouette.astype(bool)
    iou = (a & b).sum(axis=(1, 2)) / (a | b).sum(axis=(1, 2))
    assert iou.min() >= VIEW_IOU_MIN and np.median(iou) >= VIEW_IOU_MEDIAN, iou.min()
