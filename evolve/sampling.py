"""Sampling: the first genomes of a run, uniform over the space or around a fitted genome."""

from __future__ import annotations

import numpy as np
from pymoo.core.sampling import Sampling

__all__ = ["SpaceSampling", "SEED_SIGMA"]

#: Step of the first genomes around a fitted one, as a fraction of each gene's range:
#: 3 % moves m1 of the 0-60 range by about two lobes, so the first population varies the
#: object without losing its character.
SEED_SIGMA = 0.03


class SpaceSampling(Sampling):
    """Uniform samples of a :class:`gielis.ParameterSpace` (whole m, one-decimal n).

    Parameters
    ----------
    space : gielis.ParameterSpace
        Where to sample.
    n : int, optional
        Overrides pymoo's sample count (EP starts from λ random genomes, not μ).
    around : dict, optional
        A genome to start from (``gielis fit``'s): the first sample is that genome and the
        others are it plus Gaussian steps of ``sigma`` times each gene's range, clipped and
        rounded to the space's grid.
    sigma : float
        The step, as a fraction of each gene's range.
    """

    def __init__(self, space, n: int | None = None, around: dict | None = None,
                 sigma: float = 0.1):
        super().__init__()
        self.space = space
        self.n = n
        self.around = around
        self.sigma = sigma

    def _do(self, problem, n_samples, random_state=None, **kwargs):
        n = self.n or n_samples
        if self.around is None:
            return self.space.sample_array(random_state, n)
        x0 = self.space.to_array(self.around)
        rng = np.random.default_rng(random_state)
        step = self.sigma * (self.space.upper - self.space.lower)
        x = x0 + rng.normal(size=(n, len(x0))) * step
        x[0] = x0
        return self.space.quantize(x)
