"""The learned taste: it ranks like the person when there is something to learn, not when
there is nothing; it is unsure away from what it saw; taste:RUN evolves against it."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.stats import spearmanr

from gielis.evolve.objectives import resolve_objectives
from gielis.interactive import TasteModel, load_taste, taste_features
from gielis.shapes import ParameterError

FEATURES = taste_features()


def _shapes(n, seed=0):
    rng = np.random.default_rng(seed)
    return [{f: float(v) for f, v in zip(FEATURES, rng.normal(size=len(FEATURES)), strict=True)}
            for _ in range(n)]


def _rating(m):  # a person who likes complex, symmetric shapes
    return float(np.clip(np.rint(5.5 + 2 * m["view_complexity"] + m["mirror_symmetry"]), 1, 10))


def test_features_are_the_default_measures():
    assert "view_complexity" in FEATURES and "normal_hist_entropy" in FEATURES
    assert "faces" not in FEATURES and len(FEATURES) == len(set(FEATURES))


def test_it_learns_a_taste_and_finds_none_in_noise():
    X = _shapes(60)
    y = [_rating(m) for m in X]
    model = TasteModel().fit(X, y)
    assert model.spearman > 0.8
    test = _shapes(40, seed=1)
    pred, _ = model.predict(test)
    assert spearmanr(pred, [_rating(m) for m in test]).statistic > 0.8
    noise = np.random.default_rng(5).integers(1, 11, size=60)
    assert abs(TasteModel().fit(X, noise).spearman) < 0.4


def test_too_few_or_equal_ratings_make_no_model():
    X = _shapes(10)
    assert not TasteModel().fit(X[:5], [1, 2, 3, 4, 5]).ready
    assert not TasteModel().fit(X, [7] * 10).ready
    with pytest.raises(ValueError, match="not fitted"):
        TasteModel().predict(X)


def test_it_is_surer_near_what_it_saw():
    X = _shapes(40)
    model = TasteModel().fit(X, [_rating(m) for m in X])
    _, near = model.predict(X[:10])
    far = [{f: v * 8 for f, v in m.items()} for m in _shapes(10, seed=9)]
    _, away = model.predict(far)
    assert np.median(near) < np.median(away)


def test_missing_measures_do_not_break_it():
    """A measure missing (NaN, or absent) counts as the training median of that measure, as
    the module says, and the taste still ranks like the person.

    Bug guarded: a missing value read as 0 or as the mean, NaN reaching the model (a NaN or
    constant prediction), or a shape missing a measure dropped from training; the old test
    only checked that the predictions were finite.
    """
    X = _shapes(30)
    y = [_rating(m) for m in X]
    gone = sorted(k for k in FEATURES if k != "formula_symmetry")[0]
    for m in X[::3]:
        m["formula_symmetry"] = float("nan")
        del m[gone]
    model = TasteModel().fit(X, y)
    median = {f: float(np.nanmedian([m.get(f, np.nan) for m in X])) for f in FEATURES}
    probe = _shapes(6, seed=5)
    holed = [{k: v for k, v in m.items() if k != gone} | {"formula_symmetry": float("nan")}
             for m in probe]
    filled = [m | {gone: median[gone], "formula_symmetry": median["formula_symmetry"]}
              for m in probe]
    pred, std = model.predict(holed)
    assert np.all(np.isfinite(pred)) and np.all(np.isfinite(std))
    assert np.allclose(pred, model.predict(filled)[0], rtol=1e-9, atol=1e-9)
    test = _shapes(40, seed=9)
    assert spearmanr(model.predict(test)[0], [_rating(m) for m in test])[0] > 0.6


def test_saved_taste_predicts_the_same_and_evolve_can_name_it(tmp_path):
    X = _shapes(30)
    model = TasteModel().fit(X, [_rating(m) for m in X])
    model.save(tmp_path / "taste.json")
    again = load_taste(tmp_path)
    test = _shapes(5, seed=3)
    assert np.allclose(model.predict(test)[0], again.predict(test)[0])
    (obj,) = resolve_objectives([f"taste:{tmp_path}"])
    assert obj.direction == "maximize" and set(obj.inputs) == set(FEATURES)
    assert obj.value(test[0]) == pytest.approx(model(test[0]))
    assert obj.to_minimize(obj.value(test[0])) == pytest.approx(-model(test[0]))


def test_taste_of_a_folder_without_one_is_a_clear_error(tmp_path):
    with pytest.raises(ParameterError, match="taste.json is missing"):
        resolve_objectives([f"taste:{tmp_path}"])
    (tmp_path / "taste.json").write_text(json.dumps({"features": ["a"], "X": [[1]], "y": [1]}))
    with pytest.raises(ParameterError, match="needs at least"):
        load_taste(tmp_path)
    (tmp_path / "taste.json").write_text("{not json")
    with pytest.raises(ParameterError, match="not a taste file"):
        load_taste(tmp_path)
    with pytest.raises(ParameterError, match="run folder"):
        resolve_objectives(["taste:"])
