"""Crossover: how two parents' genes are mixed, in each reading of paper 000, and EP's copy.

Paper 000 §3.2 reads, of its Experiment 2: "The proportion of parent strings undergoing
crossover during a generation is controlled by the crossover rate, which determines how
frequently the crossover operator is invoked. [...] Each gene in the encoding will be
crossovered by a certain probability determined by the crossover rate." The first
sentence makes the rate the probability that a pair is crossed at all (``pair``); the
second, the probability that one gene is swapped (``gene``). Under ``gene``, with both
children kept, a rate r and 1 - r give the same offspring in distribution (swapping a gene
with probability 0.9 hands the two children the same genes as swapping with 0.1, in the
other order), so the paper's 50 % and 90 % could not differ as it reports (§4: 90 %
"creating too much randomness"). Under ``pair`` they do: a crossed pair exchanges each gene
with probability 0.5, an uncrossed pair passes on copies of the parents, so 90 % mixes
nearly twice as many pairs as 50 %. ``pair`` is therefore the default. The text's next
sentence, "If the probability is greater than the crossover rate, then 2 strings are
exchanged", read literally, swaps a gene when a uniform draw exceeds the rate, i.e. with
probability 1 - rate (``literal``): 90 % then swaps 10 % of the genes, the opposite of
the exploration the following sentences expect of it.
"""

from __future__ import annotations

from collections.abc import Callable

from pymoo.core.crossover import Crossover
from pymoo.operators.crossover.ux import UniformCrossover
from pymoo.util.misc import crossover_mask

from gielis.shapes.errors import ParameterError

__all__ = ["CROSSOVER_READINGS", "CloneParent", "GeneRateUniformCrossover",
           "PairRateUniformCrossover", "LiteralRateUniformCrossover", "rate_crossover"]


class GeneRateUniformCrossover(Crossover):
    """The ``gene`` reading: every pair is crossed; each gene swaps with probability ``rate``.

    Parameters
    ----------
    rate : float
        Probability in [0, 1] that one gene is swapped between the two children.
    """

    def __init__(self, rate: float = 0.5, **kwargs):
        super().__init__(2, 2, prob=1.0, **kwargs)
        self.rate = float(rate)

    def _do(self, problem, X, random_state=None, **kwargs):
        _, n_matings, n_var = X.shape
        mask = random_state.random((n_matings, n_var)) < self.rate
        return crossover_mask(X, mask)


class LiteralRateUniformCrossover(GeneRateUniformCrossover):
    """The ``literal`` reading: every pair is crossed; a gene swaps when a draw exceeds ``rate``.

    "If the probability is greater than the crossover rate, then 2 strings are exchanged":
    each gene swaps with probability ``1 - rate``.

    Parameters
    ----------
    rate : float
        The crossover rate in [0, 1]; a gene swaps with probability ``1 - rate``.
    """

    def _do(self, problem, X, random_state=None, **kwargs):
        _, n_matings, n_var = X.shape
        mask = random_state.random((n_matings, n_var)) > self.rate
        return crossover_mask(X, mask)


class PairRateUniformCrossover(UniformCrossover):
    """The ``pair`` reading: a pair is crossed with probability ``rate``, by uniform exchange.

    A crossed pair swaps each gene with probability 0.5 (pymoo's ``UX``); an uncrossed pair
    gives copies of the two parents (pymoo's ``Crossover.do`` with ``prob = rate``).

    Parameters
    ----------
    rate : float
        Probability in [0, 1] that a pair of parents is crossed at all.
    """

    def __init__(self, rate: float = 0.5, **kwargs):
        super().__init__(prob=float(rate), **kwargs)
        self.rate = float(rate)


#: The readings of paper 000's crossover rate, by the name ``crossover_reading`` takes.
CROSSOVER_READINGS: dict[str, Callable[[float], Crossover]] = {
    "pair": PairRateUniformCrossover,
    "gene": GeneRateUniformCrossover,
    "literal": LiteralRateUniformCrossover,
}


def rate_crossover(reading: str, rate: float) -> Crossover:
    """Build the uniform crossover of paper 000 in the named reading.

    Parameters
    ----------
    reading : str
        A key of :data:`CROSSOVER_READINGS`.
    rate : float
        The crossover rate in [0, 1].

    Raises
    ------
    ParameterError
        When ``reading`` is not one of the readings.
    """
    if reading not in CROSSOVER_READINGS:
        raise ParameterError(f"crossover reading {reading!r} is unknown; choose from: "
                             f"{', '.join(CROSSOVER_READINGS)}")
    return CROSSOVER_READINGS[reading](rate)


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
