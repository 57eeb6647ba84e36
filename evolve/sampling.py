"""Sampling: the first genomes of a run, drawn uniformly from the parameter space."""

from __future__ import annotations

from pymoo.core.sampling import Sampling

__all__ = ["SpaceSampling"]


class SpaceSampling(Sampling):
    """Uniform samples of a :class:`gielis.ParameterSpace` (whole m, one-decimal n).

    Parameters
    ----------
    space : gielis.ParameterSpace
        Where to sample.
    n : int, optional
        Overrides pymoo's sample count (EP starts from λ random genomes, not μ).
    """

    def __init__(self, space, n: int | None = None):
        super().__init__()
        self.space = space
        self.n = n

    def _do(self, problem, n_samples, random_state=None, **kwargs):
        return self.space.sample_array(random_state, self.n or n_samples)
