"""Survival: who of parents and children is kept, for the papers' two algorithms."""

from __future__ import annotations

import numpy as np
from pymoo.algorithms.soo.nonconvex.ga import FitnessSurvival
from pymoo.core.survival import Survival
from pymoo.operators.survival.rank_and_crowding import RankAndCrowding
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

__all__ = ["MuPlusLambdaSurvival", "ParetoFrontSurvival"]


class MuPlusLambdaSurvival(FitnessSurvival):
    """Keep the best ``mu`` of parents and children, from the first generation on.

    Paper 001 §III: "the fittest individuals will be selected to seed the next
    generations". pymoo's GA asks its survival to keep the whole initial sample; this one
    keeps ``mu`` of it too, so the first parent is the best of the λ random genomes.
    Infeasible individuals rank after feasible ones (by violation).

    Parameters
    ----------
    mu : int
        How many survive (the papers' μ = 1).
    """

    def __init__(self, mu: int = 1):
        super().__init__()
        self.mu = int(mu)

    def _do(self, problem, pop, n_survive=None, **kwargs):
        return super()._do(problem, pop, n_survive=self.mu, **kwargs)


class ParetoFrontSurvival(Survival):
    """Keep only the current Pareto front (paper 000 §3.2: its parents are the front).

    Paper 000 §3.2: "The number of parents is determined by the number of individual that
    lie on the Pareto front." A front larger than ``n_survive`` is cut by crowding
    distance; when nothing is feasible the least-violating individuals survive.
    """

    def __init__(self):
        super().__init__(filter_infeasible=False)
        self._crowding = RankAndCrowding()

    def _do(self, problem, pop, *args, n_survive=None, random_state=None, **kwargs):
        cv = pop.get("CV").ravel() if pop.get("CV") is not None else np.zeros(len(pop))
        feasible = np.flatnonzero(cv <= 0)
        if len(feasible) == 0:
            return pop[np.argsort(cv, kind="stable")[: max(1, min(n_survive, len(pop)))]]
        F = pop[feasible].get("F")
        front = feasible[NonDominatedSorting().do(F, only_non_dominated_front=True)]
        survivors = pop[front]
        if n_survive is not None and len(survivors) > n_survive:
            survivors = self._crowding.do(problem, survivors, n_survive=n_survive,
                                          random_state=random_state)
        return survivors
