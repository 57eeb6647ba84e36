"""The variation operators pymoo lacks in the papers' form, and the repair to the grid."""

from __future__ import annotations

from pymoo.core.crossover import Crossover
from pymoo.core.repair import Repair
from pymoo.core.sampling import Sampling
from pymoo.util.misc import crossover_mask

__all__ = ["SpaceSampling", "QuantizeRepair", "RateUniformCrossover", "CloneParent"]


class SpaceSampling(Sampling):
    """Uniform samples of a :class:`gielis.ParameterSpace` (whole m, one-decimal n).

    ``n`` overrides pymoo's sample count (EP starts from λ random genomes, not μ).
    """

    def __init__(self, space, n: int | None = None):
        super().__init__()
        self.space = space
        self.n = n

    def _do(self, problem, n_samples, random_state=None, **kwargs):
        return self.space.sample_array(random_state, self.n or n_samples)


class QuantizeRepair(Repair):
    """Clip to the bounds and round to the space's grid after every variation, so
    children are shapes the papers' tables could hold (m whole, n with one decimal).
    """

    def __init__(self, space):
        super().__init__()
        self.space = space

    def _do(self, problem, X, **kwargs):
        return self.space.quantize(X)


class RateUniformCrossover(Crossover):
    """Uniform crossover where each gene is swapped with probability ``rate``.

    Paper 000 §3.2: "Each gene in the encoding will be crossovered by a certain
    probability determined by the crossover rate" (0.5 or 0.9). pymoo's ``UX`` swaps
    each gene with probability 0.5 only, so the rate is a parameter here.
    """

    def __init__(self, rate: float = 0.5, **kwargs):
        super().__init__(2, 2, **kwargs)
        if not 0.0 <= rate <= 1.0:
            raise ValueError(f"crossover rate {rate} is not in [0, 1]")
        self.rate = float(rate)

    def _do(self, problem, X, random_state=None, **kwargs):
        _, n_matings, n_var = X.shape
        mask = random_state.random((n_matings, n_var)) < self.rate
        return crossover_mask(X, mask)


class CloneParent(Crossover):
    """Each child starts as a new copy of its one parent (evolutionary programming).

    pymoo's ``NoCrossover`` hands back the parent individuals themselves; a mutation then
    writes into them in place, so λ "children" of one parent are one object and the
    parent's genome drifts while its stored fitness stays stale. Going through
    :meth:`Crossover.do` with ``prob=1`` makes every child a new individual holding a
    copy of the parent's genes, which the mutation may then change independently.
    """

    def __init__(self, **kwargs):
        super().__init__(1, 1, prob=1.0, **kwargs)

    def _do(self, problem, X, random_state=None, **kwargs):
        return X.copy()
