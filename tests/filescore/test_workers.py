"""Workers change speed, never numbers: file scores with views are identical with 1 or 2."""

import math

import pytest

import gielis
from gielis.filescore import score_files


def _same(a: dict, b: dict) -> bool:
    """Equal, key by key, NaN equal to NaN."""
    def nan(v):
        return isinstance(v, float) and math.isnan(v)
    return a.keys() == b.keys() and all((nan(a[k]) and nan(b[k])) or a[k] == b[k] for k in a)


@pytest.mark.slow
def test_default_measures_are_identical_with_one_or_two_workers(tmp_path):
    paths = []
    for i, name in enumerate(["star", "heart", "star", "heart", "star"]):
        p = tmp_path / f"{i}-{name}.stl"
        gielis.export_mesh(gielis.preset(name).mesh(24 + 4 * i), p)
        paths.append(p)
    one = list(score_files(paths, workers=1))
    two = list(score_files(paths, workers=2))
    assert [r.file for r in two] == [str(p) for p in paths]
    assert all(r.ok for r in one) and "view_complexity" in one[0].scores
    for a, b in zip(one, two, strict=True):
        assert _same(a.scores, b.scores), (a.file, a.scores, b.scores)
        assert _same(a.printability, b.printability)
