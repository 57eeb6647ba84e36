"""The learned taste: a Gaussian process that predicts a person's rating from the measures.

The model (ours; paper 000 has none): the shape's measure vector (the outputs of
:data:`gielis.aesthetics.DEFAULT`) with missing values filled by the training median,
standardized, and a Gaussian process with a constant x RBF kernel plus white noise
(scikit-learn's ``GaussianProcessRegressor``, targets normalized, hyperparameters fitted
by maximum likelihood). Only ratings a person (or a ``--rater`` measure standing in for
one) gave train it, never the model's own.

How well it predicts is its cross-validated rank correlation: each rating is predicted by
a model fitted without its fold (5 folds; the kernel's hyperparameters are the ones fitted
on all ratings, which makes the figure slightly optimistic), and Spearman's rho between
those predictions and the ratings is reported (1 = it orders shapes as the person does,
0 = no better than chance). The model is *confident* about a shape when the standard
deviation of its mean prediction (the white noise excluded) is below a threshold in
rating points.

A finished run keeps the training data in ``taste.json``; :func:`load_taste` refits the
same model from it (no pickled code is ever loaded from a run folder).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
from scipy.optimize import minimize
from scipy.stats import spearmanr
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel
from sklearn.impute import SimpleImputer
from sklearn.model_selection import KFold, cross_val_predict
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

import gielis.aesthetics as aesthetics
from gielis.evolve.objectives import Objective, register_objective_kind
from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import read_json, write_json

__all__ = ["TasteModel", "taste_features", "load_taste", "taste_objective", "TASTE_FILE",
           "MIN_RATINGS"]

TASTE_FILE = "taste.json"
#: Fewer ratings than this: no model (nothing to cross-validate).
MIN_RATINGS = 6


def taste_features() -> tuple[str, ...]:
    """Return the measure outputs the model reads: every output of the default measure set."""
    return tuple(o for n in aesthetics.DEFAULT for o in aesthetics.get(n).outputs)


def _short_lbfgs(obj_func, initial_theta, bounds):
    """Maximum likelihood for the kernel, at most 40 L-BFGS steps (warm starts need few)."""
    res = minimize(obj_func, initial_theta, method="L-BFGS-B", jac=True, bounds=bounds,
                   options={"maxiter": 40})
    return res.x, res.fun


def _gp() -> GaussianProcessRegressor:
    kernel = (ConstantKernel(1.0, (1e-2, 1e3)) * RBF(3.0, (1e-1, 1e3))
              + WhiteKernel(0.1, (1e-4, 1e1)))
    return GaussianProcessRegressor(kernel, normalize_y=True, optimizer=_short_lbfgs,
                                    random_state=0)


def _pipeline():
    return make_pipeline(SimpleImputer(strategy="median", keep_empty_features=True),
                         StandardScaler(), _gp())


class TasteModel:
    """Predicts ratings (1-10) from measure dicts; see the module docstring.

    Parameters
    ----------
    features : tuple of str, optional
        The measure outputs to read (default :func:`taste_features`).
    """

    def __init__(self, features: tuple[str, ...] | None = None):
        self.features = tuple(features or taste_features())
        self.X = np.empty((0, len(self.features)))
        self.y = np.empty(0)
        self.model = None
        self.spearman = math.nan

    def matrix(self, measures: list[dict]) -> np.ndarray:
        """Return the feature matrix of measure dicts (NaN where a value is missing or infinite).

        Parameters
        ----------
        measures : list of dict
            One dict of measure values per shape.
        """
        X = np.array([[float(m.get(f, math.nan)) if m.get(f) is not None else math.nan
                       for f in self.features] for m in measures], dtype=np.float64)
        X = X.reshape(len(measures), len(self.features))
        X[~np.isfinite(X)] = np.nan
        return X

    @property
    def n(self) -> int:
        """How many ratings it learned from."""
        return len(self.y)

    def fit(self, measures: list[dict], ratings: list[float]) -> TasteModel:
        """Fit on shapes' measures and their ratings; cross-validate when there are enough.

        Parameters
        ----------
        measures : list of dict
            The rated shapes' measures.
        ratings : list of float
            Their ratings, in the same order.
        """
        self.X, self.y = self.matrix(measures), np.asarray(ratings, dtype=np.float64)
        previous = self.model
        self.model, self.spearman = None, math.nan
        if self.n < MIN_RATINGS or np.ptp(self.y) == 0:
            return self
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            model = _pipeline()
            if previous is not None:  # refitting after a generation: start where it was
                model.set_params(gaussianprocessregressor__kernel=previous[-1].kernel_)
            self.model = model.fit(self.X, self.y)
            # The folds keep the kernel fitted on all ratings (no optimizer): 5 solves, not 5
            # fits, so the figure is ready with the next page; bench_interactive checks it
            # against predictions for generations not yet rated.
            fixed = _pipeline().set_params(
                gaussianprocessregressor__kernel=self.model[-1].kernel_,
                gaussianprocessregressor__optimizer=None)
            folds = KFold(min(5, self.n), shuffle=True, random_state=0)
            pred = cross_val_predict(fixed, self.X, self.y, cv=folds)
        if np.ptp(pred) > 0:
            self.spearman = float(spearmanr(pred, self.y).statistic)
        return self

    @property
    def ready(self) -> bool:
        """True once it has been fitted (enough ratings, not all equal)."""
        return self.model is not None

    def predict(self, measures: list[dict]) -> tuple[np.ndarray, np.ndarray]:
        """Predicted ratings and the standard deviation of each mean prediction.

        Parameters
        ----------
        measures : list of dict
            Shapes' measures.

        Returns
        -------
        mean, std : ndarray
            Rating points; the std leaves out the fitted white noise (how sure the model
            is of its mean, not how noisy the person is).
        """
        if not self.ready:
            raise ValueError("the taste model is not fitted yet: it needs "
                             f"{MIN_RATINGS} ratings that are not all equal")
        X = self.matrix(measures)
        pre, gp = self.model[:-1], self.model[-1]
        mean, std = gp.predict(pre.transform(X), return_std=True)
        # normalize_y: the kernel works on ratings / their std (numpy's, as sklearn's)
        noise = gp.kernel_.k2.noise_level * float(np.std(self.y) or 1.0) ** 2
        epistemic = np.sqrt(np.maximum(std ** 2 - noise, 0.0))
        return mean, epistemic

    def __call__(self, measures: dict) -> float:
        """Return the predicted rating of one shape (for evolving against the taste)."""
        return float(self.predict([measures])[0][0])

    def save(self, path: str | Path) -> Path:
        """Write the training data and the fit's figures as JSON (see :func:`load_taste`).

        Parameters
        ----------
        path : str or Path
            The file to write.
        """
        doc = {"model": "gaussian process on standardized measures (gielis.interactive.taste)",
               "features": list(self.features), "n": self.n,
               "spearman_cv": None if math.isnan(self.spearman) else self.spearman,
               "X": [[None if math.isnan(v) else float(v) for v in row] for row in self.X],
               "y": [float(v) for v in self.y]}
        return write_json(path, doc, indent=1)


def load_taste(run: str | Path) -> TasteModel:
    """Load the taste learned in an interactive run: refitted from ``RUN/taste.json``.

    Parameters
    ----------
    run : str or Path
        The run folder (or the ``taste.json`` file itself).

    Raises
    ------
    ParameterError
        When there is no taste file, it is malformed, or it holds too few ratings.
    """
    path = Path(run)
    if path.is_dir():
        path = path / TASTE_FILE
    try:
        doc = read_json(path)
        features = tuple(str(f) for f in doc["features"])
        X = [{f: (math.nan if v is None else float(v)) for f, v in zip(features, row,
                                                                        strict=True)}
             for row in doc["X"]]
        y = [float(v) for v in doc["y"]]
    except FileNotFoundError:
        raise ParameterError(f"{path} is missing: taste:RUN needs a run folder made by "
                             "'gielis interactive' with some ratings") from None
    except (ValueError, KeyError, TypeError) as e:
        raise ParameterError(f"{path} is not a taste file ({e})") from None
    model = TasteModel(features).fit(X, y)
    if not model.ready:
        raise ParameterError(f"{path} holds {len(y)} ratings: the taste model needs at least "
                             f"{MIN_RATINGS}, not all equal")
    return model


def taste_objective(run: str) -> Objective:
    """``gielis evolve --objectives taste:RUN``: maximize the rating RUN's taste predicts.

    Registered with :func:`gielis.evolve.objectives.register_objective_kind` when
    ``gielis.interactive`` is imported (the ``gielis`` command always imports it).

    Parameters
    ----------
    run : str
        The finished interactive run's folder.

    Raises
    ------
    ParameterError
        When the folder holds no usable taste (see :func:`load_taste`).
    """
    if not run:
        raise ParameterError("taste needs a run folder: taste:RUN (an interactive run)")
    model = load_taste(run)
    return Objective(name=f"taste:{run}", measure="taste", direction="maximize",
                     inputs=model.features, derive=model)


register_objective_kind("taste", taste_objective)
