"""The algorithms ``gielis evolve --algorithm`` offers: one registry of builders and defaults.

Each algorithm is registered once, with :func:`register_algorithm`: its builder, a line of
help, its population, generations and objectives, and the operator options it reads with
their defaults. :class:`~gielis.evolve.config.RunConfig` fills its left-out values from
here and refuses an operator option the algorithm does not read; ``gielis evolve --help``
prints these same values. A builder takes the parameter space and a filled-in
``RunConfig`` and returns a pymoo algorithm assembled from this package's operators.

This module imports no pymoo at the top (the builders do, when called), so the command
line reads the registry to build its help without loading the optimizer.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

__all__ = ["ALGORITHMS", "AlgorithmSpec", "OPERATOR_OPTIONS", "register_algorithm",
           "build_algorithm", "DEFAULT_CROSSOVER_READING", "DEFAULT_MUTATION_READING",
           "EP_OBJECTIVE", "NSGA2_OBJECTIVES", "PAPER_MOEA_OBJECTIVES"]

#: EP's default objective: paper 001 eq. 5 as printed (with its |n22 - n23| factor).
EP_OBJECTIVE = "fitness_eq5_p001"
#: NSGA-II's default mix, chosen from ``gielis measures --report`` (benchmarks/RESULTS.md):
#: how the outline changes between views, surface detail, and paper 001's eq. 5 as
#: printed; pairwise |Spearman rho| <= 0.50 over random genomes of every range, none
#: saturated (mirror_symmetry, the old second objective, has half its values in 0.993-0.999).
NSGA2_OBJECTIVES = ("view_complexity", "intricacy", "fitness_eq5_p001")
#: Paper 000 §3.2: "The two fitness functions used in this experiment are the symmetry
#: evaluation and radius differential."
PAPER_MOEA_OBJECTIVES = ("formula_symmetry", "radius_differential")

#: The operator options a :class:`~gielis.evolve.config.RunConfig` carries; each algorithm
#: reads a subset of them (:attr:`AlgorithmSpec.options`) and refuses the others.
OPERATOR_OPTIONS = ("crossover_rate", "crossover_reading", "mutation_rate",
                    "mutation_reading", "sigma")

#: ``pair``: the one crossover reading under which paper 000's 50 % and 90 % differ (see
#: :mod:`gielis.evolve.crossover`).
DEFAULT_CROSSOVER_READING = "pair"
#: ``additive``: the usual Gaussian mutation, whose step does not vanish at small genes.
DEFAULT_MUTATION_READING = "additive"

Builder = Callable[..., object]


@dataclass(frozen=True)
class AlgorithmSpec:
    """One registered algorithm: how to build it, what it runs with when left unsaid.

    Attributes
    ----------
    name : str
        What ``RunConfig.algorithm`` (and ``--algorithm``) takes.
    build : callable
        ``build(space, config) -> pymoo Algorithm``.
    summary : str
        A few words for ``--help`` (which paper, which experiment).
    pop, generations : int
        The defaults of ``RunConfig.pop`` and ``.generations``.
    objectives : tuple of str
        The default objectives.
    min_pop : int
        The smallest population it can run.
    options : mapping
        The operator options (of :data:`OPERATOR_OPTIONS`) it reads, with their defaults.
    require : tuple of str
        Measure outputs every candidate must pass unless the run says otherwise.
    """

    name: str
    build: Builder
    summary: str
    pop: int
    generations: int
    objectives: tuple[str, ...]
    min_pop: int = 1
    options: Mapping[str, object] = field(default_factory=dict)
    require: tuple[str, ...] = ()


ALGORITHMS: dict[str, AlgorithmSpec] = {}


def register_algorithm(name: str, *, summary: str, pop: int, generations: int,
                       objectives: tuple[str, ...], min_pop: int = 1,
                       options: Mapping[str, object] | None = None,
                       require: tuple[str, ...] = ()) -> Callable[[Builder], Builder]:
    """Register a builder ``(space, config) -> pymoo Algorithm`` with its defaults.

    Parameters
    ----------
    name : str
        The name ``RunConfig.algorithm`` (and ``--algorithm``) takes.
    summary : str
        A few words for ``--help``.
    pop, generations : int
        Default population and generations.
    objectives : tuple of str
        Default objectives.
    min_pop : int
        The smallest population the algorithm can run (default 1).
    options : mapping, optional
        The operator options it reads (names from :data:`OPERATOR_OPTIONS`) and their
        defaults; every other operator option is refused for it.
    require : tuple of str
        Measure outputs its candidates must pass by default (a run's ``require`` overrides).

    Raises
    ------
    ValueError
        For an option name not in :data:`OPERATOR_OPTIONS`.
    """
    opts = dict(options or {})
    bad = [k for k in opts if k not in OPERATOR_OPTIONS]
    if bad:
        raise ValueError(f"options={opts!r}: {bad[0]!r} is not one of {OPERATOR_OPTIONS}")

    def deco(fn: Builder) -> Builder:
        ALGORITHMS[name] = AlgorithmSpec(name, fn, summary, int(pop), int(generations),
                                         tuple(objectives), int(min_pop),
                                         MappingProxyType(opts), tuple(require))
        return fn
    return deco


def build_algorithm(space, config):
    """Build the pymoo algorithm ``config.algorithm`` names, for ``space``.

    Parameters
    ----------
    space : gielis.ParameterSpace
        The search space.
    config : RunConfig
        The run's options, filled in (it has checked the name against this registry).
    """
    return ALGORITHMS[config.algorithm].build(space, config)


def _sampling(space, cfg, n: int | None = None):
    """Uniform first genomes, or around a fit's genes when the run is seeded from one."""
    from . import _parts as p  # pymoo, as in the builders

    if not cfg.seed_from:
        return p.SpaceSampling(space, n=n)
    from .fit import Fit  # scipy's optimisers load only for a seeded run
    from .sampling import SEED_SIGMA  # (pymoo, as _parts)

    fit = Fit.read(cfg.seed_from)
    if fit.range != cfg.space_name:
        from .config import ConfigError  # (config imports this registry)

        raise ConfigError("seed_from", f"{cfg.seed_from} was fitted in the {fit.range} space, "
                          f"but the run searches {cfg.space_name}: run it there")
    return p.SpaceSampling(space, n=n, around=fit.genome, sigma=SEED_SIGMA)


@register_algorithm("nsga2", summary="default; pymoo NSGA-II, any mix of measures",
                    pop=40, generations=25, objectives=NSGA2_OBJECTIVES, min_pop=4,
                    # makers' default: only shapes that pass the print checks (require=()
                    # or "none" drops it); the papers' algorithms keep the papers' settings
                    require=("print_ok",))
def _nsga2(space, cfg):
    """Pymoo NSGA-II with SBX and polynomial mutation, children rounded to the space's grid."""
    # pymoo loads when a run builds its algorithm, not when --help reads this registry
    from . import _parts as p

    return p.NSGA2(pop_size=cfg.pop, sampling=_sampling(space, cfg),
                   crossover=p.SBX(prob=0.9, eta=15), mutation=p.PM(eta=20),
                   repair=p.QuantizeRepair(space), eliminate_duplicates=True)


# paper 001 §III: mu + lambda with mu = 1, lambda = 100, 10 generations, eq. 5
@register_algorithm("ep", summary="paper 001's (1 + lambda) evolutionary programming",
                    pop=100, generations=10, objectives=(EP_OBJECTIVE,),
                    options={"mutation_reading": DEFAULT_MUTATION_READING, "sigma": 0.1})
def _ep(space, cfg):
    """Paper 001's evolutionary programming: (1 + λ), Gaussian mutation of every gene.

    The parent is the best of λ = ``pop`` random genomes; each generation it makes λ
    children, each a fresh copy mutated independently (σ = ``sigma``, in the
    ``mutation_reading``), and the best of parent and children survives (elitist).
    """
    # pymoo loads when a run builds its algorithm, not when --help reads this registry
    from . import _parts as p

    return p.GA(pop_size=1, n_offsprings=cfg.pop, sampling=_sampling(space, cfg, n=cfg.pop),
                selection=p.RandomSelection(), crossover=p.CloneParent(),
                mutation=p.gaussian_mutation(cfg.mutation_reading, cfg.sigma, 1.0),
                survival=p.MuPlusLambdaSurvival(1), advance_after_initial_infill=True,
                repair=p.QuantizeRepair(space), eliminate_duplicates=False)


# paper 000 §3.2: 200 generations, symmetry and radius differential; rates 0.5 or 0.9
# (crossover) and 0.01 or 0.1 (mutation)
@register_algorithm("paper-moea", summary="paper 000's experiment 2, the Pareto-front GA",
                    pop=100, generations=200, objectives=PAPER_MOEA_OBJECTIVES,
                    options={"crossover_rate": 0.5,
                             "crossover_reading": DEFAULT_CROSSOVER_READING,
                             "mutation_rate": 0.1,
                             "mutation_reading": DEFAULT_MUTATION_READING, "sigma": 0.1})
def _paper_moea(space, cfg):
    """Paper 000's Experiment 2: parents are the current Pareto front.

    From the first generation on: the parents of the first children are the Pareto front
    of the random initial population (pymoo's GA would breed from all of it).

    Uniform crossover at ``crossover_rate`` (0.5 or 0.9) in the ``crossover_reading``,
    Gaussian mutation of each gene with probability ``mutation_rate`` (0.01 or 0.1) in the
    ``mutation_reading``; see :mod:`gielis.evolve.crossover` and
    :mod:`gielis.evolve.mutation` for the paper's sentences each reading reads.
    """
    # pymoo loads when a run builds its algorithm, not when --help reads this registry
    from . import _parts as p

    return p.GA(pop_size=cfg.pop, n_offsprings=cfg.pop, sampling=p.SpaceSampling(space),
                selection=p.RandomSelection(),
                crossover=p.rate_crossover(cfg.crossover_reading, cfg.crossover_rate),
                mutation=p.gaussian_mutation(cfg.mutation_reading, cfg.sigma, cfg.mutation_rate),
                survival=p.ParetoFrontSurvival(), advance_after_initial_infill=True,
                repair=p.QuantizeRepair(space), eliminate_duplicates=True)
