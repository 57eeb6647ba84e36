"""A run's configuration and every default of ``gielis evolve``, written to ``config.json``.

This file is the one place defaults live: the per-algorithm population, generations and
objectives (:data:`ALGORITHM_DEFAULTS`), and every other option as a field default of
:class:`RunConfig`. Builders, the runner and the CLI read a filled-in ``RunConfig``.
"""

from __future__ import annotations

import json
import os
import platform
import sys
from dataclasses import asdict, dataclass, fields
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from gielis.aesthetics.scoring import VIEW_SET
from gielis.shapes.atomic import atomic_write
from gielis.shapes.errors import ParameterError

from .crossover import CROSSOVER_READINGS, DEFAULT_CROSSOVER_READING
from .mutation import DEFAULT_MUTATION_READING, MUTATION_READINGS

__all__ = ["RunConfig", "ConfigError", "AlgorithmDefaults", "ALGORITHM_DEFAULTS",
           "EP_OBJECTIVE", "NSGA2_OBJECTIVES", "PAPER_MOEA_OBJECTIVES", "IDENTITY",
           "package_versions"]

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


class ConfigError(ParameterError):
    """A run option with a value that is not allowed, named as :class:`RunConfig` names it.

    ``parameter`` is the field name (``pop``), ``problem`` the rest of the sentence
    (``3 is too small for nsga2 (needs >= 4)``); the CLI swaps the name for its flag.
    """

    def __init__(self, parameter: str, problem: str):
        super().__init__(f"{parameter} {problem}")
        self.parameter = parameter
        self.problem = problem


@dataclass(frozen=True)
class AlgorithmDefaults:
    """What an algorithm runs with when a :class:`RunConfig` leaves a value out."""

    pop: int
    generations: int
    objectives: tuple[str, ...]
    min_pop: int = 1


#: Per-algorithm defaults, keyed by the algorithm's name.
ALGORITHM_DEFAULTS: dict[str, AlgorithmDefaults] = {
    "nsga2": AlgorithmDefaults(40, 25, NSGA2_OBJECTIVES, min_pop=4),
    # paper 001 §III: mu + lambda with mu = 1, lambda = 100, 10 generations, eq. 5
    "ep": AlgorithmDefaults(100, 10, (EP_OBJECTIVE,)),
    # paper 000 §3.2: 200 generations, symmetry and radius differential
    "paper-moea": AlgorithmDefaults(100, 200, PAPER_MOEA_OBJECTIVES),
}

#: Fields that make a run what it is; a resumed run must agree on all of them (``workers``
#: changes speed only, ``generations`` may grow to extend a run).
IDENTITY = ("algorithm", "objectives", "genome", "range", "pop", "seed", "resolution",
            "render_size", "views", "crossover_rate", "crossover_reading", "mutation_rate",
            "mutation_reading", "sigma", "extra_measures", "require")


@dataclass
class RunConfig:
    """Options of ``gielis evolve``; the seed and these give the same run again.

    ``pop``, ``generations`` and ``objectives`` left out (None, empty) take the
    algorithm's :data:`ALGORITHM_DEFAULTS`; ``workers`` left out is every core.
    ``generations`` counts rounds of children after the initial population (generation 0),
    as the papers count them. ``workers`` changes speed only, never results.
    """

    algorithm: str = "nsga2"
    objectives: tuple[str, ...] = ()
    genome: str = "supershape"
    range: str = "0-60"
    pop: int | None = None
    generations: int | None = None
    seed: int = 1
    workers: int | None = None
    resolution: int = 0  # 0: each genome on the grid its m and exponents need
    render_size: int = 128
    views: str = VIEW_SET  # the measures' own view set: see why in aesthetics.scoring
    crossover_rate: float = 0.5
    crossover_reading: str = DEFAULT_CROSSOVER_READING
    mutation_rate: float = 0.1
    mutation_reading: str = DEFAULT_MUTATION_READING
    sigma: float = 0.1
    extra_measures: tuple[str, ...] = ()
    #: Measure outputs every candidate must pass (value >= 1, e.g. ``print_ok``): a
    #: candidate that fails one is infeasible, whatever its objectives.
    require: tuple[str, ...] = ()

    def __post_init__(self):
        if self.algorithm not in ALGORITHM_DEFAULTS:
            raise ConfigError("algorithm", f"{self.algorithm!r} is unknown; choose from: "
                              f"{', '.join(ALGORITHM_DEFAULTS)}")
        d = ALGORITHM_DEFAULTS[self.algorithm]
        self.objectives = tuple(self.objectives) or d.objectives
        self.extra_measures = tuple(self.extra_measures)
        if isinstance(self.require, str):
            self.require = tuple(r.strip() for r in self.require.split(",") if r.strip())
        self.require = tuple(self.require)
        self.pop = d.pop if self.pop is None else self.pop
        self.generations = d.generations if self.generations is None else self.generations
        self.workers = (os.cpu_count() or 1) if self.workers is None else self.workers
        self._check()

    def _check(self) -> None:
        for name in ("pop", "generations", "resolution", "render_size", "workers"):
            v = getattr(self, name)
            low = 0 if name in ("generations", "resolution") else 1
            if int(v) != v or v < low:
                raise ConfigError(name, f"{v} is out of range: a whole number >= {low}")
        need = ALGORITHM_DEFAULTS[self.algorithm].min_pop
        if self.pop < need:
            raise ConfigError("pop", f"{self.pop} is too small for {self.algorithm} "
                              f"(needs >= {need})")
        for name in ("crossover_rate", "mutation_rate"):
            v = getattr(self, name)
            if not 0 <= v <= 1:
                raise ConfigError(name, f"{v} is out of range [0, 1]")
        if not 0 < self.sigma <= 1:
            raise ConfigError("sigma", f"{self.sigma} is out of range (0, 1]")
        if self.genome not in ("supershape", "donut"):
            raise ConfigError("genome", f"{self.genome!r} is unknown: supershape or donut")
        for name, readings in (("crossover_reading", CROSSOVER_READINGS),
                               ("mutation_reading", MUTATION_READINGS)):
            if getattr(self, name) not in readings:
                raise ConfigError(name, f"{getattr(self, name)!r} is unknown; choose from: "
                                  f"{', '.join(readings)}")

    @property
    def space_name(self) -> str:
        """The parameter space's name: the range, or ``donut``."""
        return "donut" if self.genome == "donut" else self.range

    def identity(self) -> dict:
        """Return the fields that make the run what it is (:data:`IDENTITY`)."""
        d = self.to_dict()
        return {k: d[k] for k in IDENTITY}

    def to_dict(self) -> dict:
        """Return the options as JSON-ready values."""
        d = asdict(self)
        d["objectives"] = list(self.objectives)
        d["extra_measures"] = list(self.extra_measures)
        d["require"] = list(self.require)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> RunConfig:
        """Make a config from :meth:`to_dict` output; unknown keys are ignored.

        Parameters
        ----------
        d : dict
            Field names and values; a field left out takes its default.
        """
        names = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})

    def write(self, path: Path, extra: dict | None = None) -> None:
        """Write ``config.json``: the options, package versions, Python and platform.

        Parameters
        ----------
        path : Path
            Where to write.
        extra : dict, optional
            More top-level keys (the runner adds the space).
        """
        data = {"config": self.to_dict(), "versions": package_versions(),
                "python": sys.version.split()[0], "platform": platform.platform()}
        data.update(extra or {})
        atomic_write(path, json.dumps(data, indent=2))

    @classmethod
    def read(cls, path: Path) -> RunConfig:
        """Read the config stored in a ``config.json``.

        Parameters
        ----------
        path : Path
            The file :meth:`write` wrote.
        """
        return cls.from_dict(json.loads(Path(path).read_text())["config"])


def package_versions() -> dict[str, str]:
    """Versions of gielis and the packages a run's results depend on."""
    out = {}
    for pkg in ("gielis", "pymoo", "numpy", "scipy", "trimesh", "pyrender2", "PyOpenGL",
                "scikit-image", "opencv-contrib-python-headless", "scikit-learn"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out
