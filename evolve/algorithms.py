"""The algorithms ``gielis evolve --algorithm`` offers, each built from pymoo parts.

Adding one is writing a builder ``(space, config) -> pymoo Algorithm`` and registering it
with :func:`register_algorithm`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from gielis.shapes.errors import ParameterError
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.core.survival import Survival
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.gauss import GaussianMutation
from pymoo.operators.mutation.pm import PM
from pymoo.operators.selection.rnd import RandomSelection
from pymoo.operators.survival.rank_and_crowding import RankAndCrowding
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

from .operators import CloneParent, QuantizeRepair, RateUniformCrossover, SpaceSampling

__all__ = ["ALGORITHMS", "register_algorithm", "build_algorithm", "ALGORITHM_DEFAULTS"]

Builder = Callable[..., object]
ALGORITHMS: dict[str, Builder] = {}

#: Per-algorithm defaults the CLI fills in when an option is not given.
ALGORITHM_DEFAULTS: dict[str, dict] = {
    "nsga2": {"pop": 40, "generations": 25, "objectives": None},
    # paper 001 §III: mu + lambda with mu = 1, lambda = 100, 10 generations, eq. 5
    "ep": {"pop": 100, "generations": 10, "objectives": ("paper_fitness",)},
    # paper 000 §3.2: 200 generations, symmetry and radius differential
    "paper-moea": {"pop": 100, "generations": 200,
                   "objectives": ("formula_symmetry", "radius_differential")},
}


def register_algorithm(name: str):
    def deco(fn: Builder) -> Builder:
        ALGORITHMS[name] = fn
        return fn
    return deco


def build_algorithm(name: str, space, config: dict):
    if name not in ALGORITHMS:
        raise ParameterError(f"unknown algorithm {name!r}; choose from: {', '.join(ALGORITHMS)}")
    return ALGORITHMS[name](space, config)


@register_algorithm("nsga2")
def _nsga2(space, cfg):
    """Pymoo NSGA-II with SBX and polynomial mutation, children rounded to the space's grid."""
    return NSGA2(pop_size=cfg["pop"], sampling=SpaceSampling(space),
                 crossover=SBX(prob=0.9, eta=15), mutation=PM(eta=20),
                 repair=QuantizeRepair(space), eliminate_duplicates=True)


class _MuPlusLambdaGA(GA):
    """A GA whose first generation (λ random genomes) is cut to μ survivors like every
    later one; pymoo's GA keeps the whole initial sample.
    """

    def _initialize_advance(self, infills=None, **kwargs):
        self.pop = self.survival.do(self.problem, infills, n_survive=self.pop_size,
                                    algorithm=self, random_state=self.random_state)


@register_algorithm("ep")
def _ep(space, cfg):
    """Paper 001's evolutionary programming: (1 + 100), Gaussian mutation of every gene.

    The parent is the best of λ random genomes; each generation it makes λ children by
    Gaussian mutation (σ = ``sigma`` × the gene's range, default 0.1), and the best of
    parent and children survives (elitist, so the best is never lost).
    """
    lam = int(cfg.get("pop") or 100)
    return _MuPlusLambdaGA(
        pop_size=int(cfg.get("mu", 1)), n_offsprings=lam,
        sampling=SpaceSampling(space, n=lam), selection=RandomSelection(),
        crossover=CloneParent(),
        mutation=GaussianMutation(sigma=float(cfg.get("sigma", 0.1)), prob=1.0, prob_var=1.0),
        repair=QuantizeRepair(space), eliminate_duplicates=False)


class ParetoFrontSurvival(Survival):
    """Keep only the current Pareto front (paper 000 §3.2: its parents are the front).

    A front larger than ``n_survive`` is cut by crowding distance; when nothing is
    feasible the least-violating individuals survive.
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


@register_algorithm("paper-moea")
def _paper_moea(space, cfg):
    """Paper 000's Experiment 2: parents are the current Pareto front, uniform crossover
    swapping each gene with probability ``crossover_rate`` (0.5 or 0.9), Gaussian
    mutation of each gene with probability ``mutation_rate`` (0.01 or 0.1).
    """
    n = int(cfg.get("pop") or 100)
    return GA(pop_size=n, n_offsprings=n, sampling=SpaceSampling(space),
              selection=RandomSelection(),
              crossover=RateUniformCrossover(float(cfg.get("crossover_rate", 0.5))),
              mutation=GaussianMutation(sigma=float(cfg.get("sigma", 0.1)), prob=1.0,
                                        prob_var=float(cfg.get("mutation_rate", 0.1))),
              survival=ParetoFrontSurvival(), repair=QuantizeRepair(space),
              eliminate_duplicates=True)
