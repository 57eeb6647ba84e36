"""The algorithms ``gielis evolve --algorithm`` offers: a registry of builders.

A builder takes the parameter space and a filled-in :class:`~gielis.evolve.config.RunConfig`
and returns a pymoo algorithm assembled from the operators in this package (sampling,
repair, crossover, mutation, survival). Adding one is writing a builder, registering it
with :func:`register_algorithm` and giving its defaults in
:data:`gielis.evolve.config.ALGORITHM_DEFAULTS`.
"""

from __future__ import annotations

from collections.abc import Callable

from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.core.algorithm import Algorithm
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.operators.selection.rnd import RandomSelection

from .config import ConfigError, RunConfig
from .crossover import CloneParent, rate_crossover
from .mutation import gaussian_mutation
from .repair import QuantizeRepair
from .sampling import SpaceSampling
from .survival import MuPlusLambdaSurvival, ParetoFrontSurvival

__all__ = ["ALGORITHMS", "register_algorithm", "build_algorithm", "nsga2"]

Builder = Callable[..., Algorithm]
ALGORITHMS: dict[str, Builder] = {}


def register_algorithm(name: str) -> Callable[[Builder], Builder]:
    """Register a builder ``(space, config) -> pymoo Algorithm`` under ``name``.

    Parameters
    ----------
    name : str
        The name ``RunConfig.algorithm`` (and ``--algorithm``) takes.
    """
    def deco(fn: Builder) -> Builder:
        ALGORITHMS[name] = fn
        return fn
    return deco


def build_algorithm(space, config: RunConfig) -> Algorithm:
    """Build the pymoo algorithm ``config.algorithm`` names, for ``space``.

    Parameters
    ----------
    space : gielis.ParameterSpace
        The search space.
    config : RunConfig
        The run's options (population, rates, readings).

    Raises
    ------
    ConfigError
        When no builder is registered under the name.
    """
    if config.algorithm not in ALGORITHMS:
        raise ConfigError("algorithm", f"{config.algorithm!r} is unknown; choose from: "
                          f"{', '.join(ALGORITHMS)}")
    return ALGORITHMS[config.algorithm](space, config)


def nsga2(space, pop: int) -> Algorithm:
    """Pymoo NSGA-II with SBX and polynomial mutation, children rounded to the space's grid.

    The one NSGA-II of the package: ``gielis evolve --algorithm nsga2`` and the
    interactive runs (whose population may be as small as a page of 2) both breed with it.

    Parameters
    ----------
    space : gielis.ParameterSpace
        The search space.
    pop : int
        Population size.
    """
    return NSGA2(pop_size=pop, sampling=SpaceSampling(space),
                 crossover=SBX(prob=0.9, eta=15), mutation=PM(eta=20),
                 repair=QuantizeRepair(space), eliminate_duplicates=True)


@register_algorithm("nsga2")
def _nsga2(space, cfg: RunConfig) -> Algorithm:
    """Pymoo NSGA-II with SBX and polynomial mutation, children rounded to the space's grid."""
    return nsga2(space, cfg.pop)


@register_algorithm("ep")
def _ep(space, cfg: RunConfig) -> Algorithm:
    """Paper 001's evolutionary programming: (1 + λ), Gaussian mutation of every gene.

    The parent is the best of λ = ``pop`` random genomes; each generation it makes λ
    children, each a fresh copy mutated independently (σ = ``sigma``, in the
    ``mutation_reading``), and the best of parent and children survives (elitist).
    """
    return GA(pop_size=1, n_offsprings=cfg.pop, sampling=SpaceSampling(space, n=cfg.pop),
              selection=RandomSelection(), crossover=CloneParent(),
              mutation=gaussian_mutation(cfg.mutation_reading, cfg.sigma, 1.0),
              survival=MuPlusLambdaSurvival(1), advance_after_initial_infill=True,
              repair=QuantizeRepair(space), eliminate_duplicates=False)


@register_algorithm("paper-moea")
def _paper_moea(space, cfg: RunConfig) -> Algorithm:
    """Paper 000's Experiment 2: parents are the current Pareto front.

    From the first generation on: the parents of the first children are the Pareto front
    of the random initial population (pymoo's GA would breed from all of it).

    Uniform crossover at ``crossover_rate`` (0.5 or 0.9) in the ``crossover_reading``,
    Gaussian mutation of each gene with probability ``mutation_rate`` (0.01 or 0.1) in the
    ``mutation_reading``; see :mod:`gielis.evolve.crossover` and
    :mod:`gielis.evolve.mutation` for the paper's sentences each reading reads.
    """
    return GA(pop_size=cfg.pop, n_offsprings=cfg.pop, sampling=SpaceSampling(space),
              selection=RandomSelection(),
              crossover=rate_crossover(cfg.crossover_reading, cfg.crossover_rate),
              mutation=gaussian_mutation(cfg.mutation_reading, cfg.sigma, cfg.mutation_rate),
              survival=ParetoFrontSurvival(), advance_after_initial_infill=True,
              repair=QuantizeRepair(space), eliminate_duplicates=True)
