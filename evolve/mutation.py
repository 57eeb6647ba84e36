"""Mutation: Gaussian steps on the genes, in both readings of paper 000.

Paper 000 §3.2: "The mutation method that used in this experiment is the Gaussian
mutation. Each chromosome will be compared to the mutation rate according to a fixed
probability. If the probability is greater than the mutation rate, then the chromosome is
multiplied by a mutation value." Gaussian mutation is usually additive, x + N(0, s²)
(``additive``, the default: a gene's step does not depend on its value, so a gene at 0
can leave it); the sentence says the gene is *multiplied*, x · v with v ~ N(1, σ²)
(``multiplicative``: steps proportional to the value, and a gene at 0 stays there). In
both, a gene is mutated with probability ``mutation_rate`` (the paper's 1 % or 10 %), and
the text's "greater than" is read as the rate being the probability of a mutation, as
its next sentences (10 % gives "more variety") say. ``literal`` reads both sentences as
written: a gene is multiplied by v ~ N(1, σ²) when a uniform draw is greater than the
rate, i.e. with probability 1 - rate (99 % of the genes at the paper's 1 %).

Both operators are ours rather than pymoo's ``GaussianMutation``: pymoo 0.6.2 redraws a
gene pushed out of its bounds from an unseeded generator (``mut_gauss`` calls
``repair_random_init`` without the algorithm's ``random_state``), so a run was not
repeatable from its seed and a resumed run differed from the uninterrupted one. Here the
redraw uses the run's generator.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pymoo.core.mutation import Mutation
from pymoo.operators.repair.bounds_repair import repair_random_init

from gielis.shapes.errors import ParameterError

__all__ = ["MUTATION_READINGS", "AdditiveGaussianMutation", "MultiplicativeGaussianMutation",
           "LiteralGaussianMutation", "gaussian_mutation"]


class _GaussianMutation(Mutation):
    """Mutate each gene with probability ``prob_var``, seeded even at the bounds.

    Out-of-bounds values are redrawn uniformly between the old value and the bound, from
    the run's generator.
    """

    def __init__(self, sigma: float = 0.1, prob_var: float = 0.1, **kwargs):
        super().__init__(prob=1.0, prob_var=prob_var, **kwargs)
        self.sigma = float(sigma)

    def _step(self, x, problem, cols, random_state):
        raise NotImplementedError

    def _do(self, problem, X, random_state=None, **kwargs):
        X = X.astype(float)
        prob = self.get_prob_var(problem, size=len(X))
        mut = random_state.random(X.shape) < np.asarray(prob).reshape(-1, 1)
        Xp = X.copy()
        cols = np.nonzero(mut)[1]
        Xp[mut] = self._step(X[mut], problem, cols, random_state)
        return repair_random_init(Xp, X, problem.xl, problem.xu,
                                  random_state=random_state)


class AdditiveGaussianMutation(_GaussianMutation):
    """The ``additive`` reading: x + N(0, (σ · (upper - lower))²) for each chosen gene.

    Parameters
    ----------
    sigma : float
        Standard deviation as a fraction of the gene's range (0.1).
    prob_var : float
        Probability that one gene is mutated.
    """

    def _step(self, x, problem, cols, random_state):
        span = (np.asarray(problem.xu, float) - np.asarray(problem.xl, float))[cols]
        return random_state.normal(x, self.sigma * span)


class MultiplicativeGaussianMutation(_GaussianMutation):
    """The ``multiplicative`` reading: each chosen gene is multiplied by v ~ N(1, σ²).

    Parameters
    ----------
    sigma : float
        Standard deviation of the mutation value around 1 (0.1: steps of about 10 %).
    prob_var : float
        Probability that one gene is mutated.
    """

    def _step(self, x, problem, cols, random_state):
        return x * random_state.normal(1.0, self.sigma, len(x))


class LiteralGaussianMutation(MultiplicativeGaussianMutation):
    """The ``literal`` reading: multiplied by v ~ N(1, σ²) with probability ``1 - rate``.

    "If the probability is greater than the mutation rate, then the chromosome is
    multiplied by a mutation value."

    Parameters
    ----------
    sigma : float
        Standard deviation of the mutation value around 1.
    prob_var : float
        The mutation rate; a gene is mutated with probability ``1 - prob_var``.
    """

    def __init__(self, sigma: float = 0.1, prob_var: float = 0.1, **kwargs):
        super().__init__(sigma=sigma, prob_var=1.0 - float(prob_var), **kwargs)


#: The readings of paper 000's mutation, by the name ``mutation_reading`` takes; each
#: builds the operator from ``(sigma, rate)``.
MUTATION_READINGS: dict[str, Callable[[float, float], Mutation]] = {
    "additive": AdditiveGaussianMutation,
    "multiplicative": MultiplicativeGaussianMutation,
    "literal": LiteralGaussianMutation,
}


def gaussian_mutation(reading: str, sigma: float, rate: float) -> Mutation:
    """Build the Gaussian mutation in the named reading.

    Parameters
    ----------
    reading : str
        A key of :data:`MUTATION_READINGS`.
    sigma : float
        Step size: a fraction of the gene's range (additive) or of its value
        (multiplicative).
    rate : float
        Probability in [0, 1] that one gene is mutated.

    Raises
    ------
    ParameterError
        When ``reading`` is not one of the readings.
    """
    if reading not in MUTATION_READINGS:
        raise ParameterError(f"mutation reading {reading!r} is unknown; choose from: "
                             f"{', '.join(MUTATION_READINGS)}")
    return MUTATION_READINGS[reading](float(sigma), float(rate))
