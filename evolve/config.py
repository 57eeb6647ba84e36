"""A run's configuration and every default of ``gielis evolve``, written to ``config.json``.

The per-algorithm defaults (population, generations, objectives, and the operator options
each algorithm reads) are registered with the algorithm (:mod:`gielis.evolve.algorithms`);
every other option is a field default of :class:`RunConfig`. Builders, the runner and the
CLI read a filled-in ``RunConfig``.
"""

from __future__ import annotations

import os
import platform
import sys
from dataclasses import asdict, dataclass, fields
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from gielis.aesthetics.scoring import VIEW_SET
from gielis.shapes.errors import OptionError
from gielis.shapes.jsonfile import read_json, write_json

from .algorithms import (
    ALGORITHMS,
    EP_OBJECTIVE,
    NSGA2_OBJECTIVES,
    OPERATOR_OPTIONS,
    PAPER_MOEA_OBJECTIVES,
)
from .crossover import CROSSOVER_READINGS
from .mutation import MUTATION_READINGS

__all__ = ["RunConfig", "ConfigError", "EP_OBJECTIVE", "NSGA2_OBJECTIVES",
           "PAPER_MOEA_OBJECTIVES", "IDENTITY", "package_versions"]


class ConfigError(OptionError):
    """A run option with a value that is not allowed, named as :class:`RunConfig` names it.

    ``parameter`` is the field name (``pop``), ``problem`` the rest of the sentence
    (``3 is too small for nsga2 (needs >= 4)``); the CLI swaps the name for its flag.
    """


#: Fields that make a run what it is; a resumed run must agree on all of them (``workers``
#: changes speed only, ``generations`` may grow to extend a run).
IDENTITY = ("algorithm", "objectives", "genome", "range", "pop", "seed", "resolution",
            "render_size", "views", "crossover_rate", "crossover_reading", "mutation_rate",
            "mutation_reading", "sigma", "extra_measures", "require", "seed_from",
            "near_distance")


@dataclass
class RunConfig:
    """Options of ``gielis evolve``; the seed and these give the same run again.

    ``pop``, ``generations``, ``objectives`` and the operator options
    (:data:`~gielis.evolve.algorithms.OPERATOR_OPTIONS`) left out (None, empty) take the
    defaults registered with the algorithm (:data:`~gielis.evolve.algorithms.ALGORITHMS`);
    an operator option the algorithm does not read is refused, not ignored, and stays None.
    ``workers`` left out is every core.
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
    crossover_rate: float | None = None
    crossover_reading: str | None = None
    mutation_rate: float | None = None
    mutation_reading: str | None = None
    sigma: float | None = None
    extra_measures: tuple[str, ...] = ()
    #: Measure outputs every candidate must pass (value >= 1, e.g. ``print_ok``): a
    #: candidate that fails one is infeasible, whatever its objectives. None takes the
    #: algorithm's default (nsga2: ``print_ok``; ep and paper-moea: none, as the papers
    #: ran); ``()`` or ``"none"`` requires nothing.
    require: tuple[str, ...] | None = None
    #: A fit written by ``gielis fit`` (its JSON file): the first population is drawn
    #: around the fitted genes (``sigma`` of each gene's range), and the
    #: ``distance_to_original`` measure compares candidates with the fitted object.
    seed_from: str = ""
    #: The bound of ``near_original`` (``distance_to_original`` at most this).
    near_distance: float = 0.1

    def __post_init__(self):
        if self.algorithm not in ALGORITHMS:
            raise ConfigError("algorithm", f"{self.algorithm!r} is unknown; choose from: "
                              f"{', '.join(ALGORITHMS)}")
        d = ALGORITHMS[self.algorithm]
        for name in OPERATOR_OPTIONS:
            v = getattr(self, name)
            if name in d.options:
                setattr(self, name, d.options[name] if v is None else v)
            elif v is not None:
                reads = (f"reads only {', '.join(d.options)}" if d.options
                         else "reads no operator option")
                raise ConfigError(name, f"{v!r} is not used by {self.algorithm}, which "
                                  f"{reads}: leave it out")
        self.objectives = tuple(self.objectives) or d.objectives
        self.extra_measures = tuple(self.extra_measures)
        if self.require is None:
            self.require = d.require
        if isinstance(self.require, str):
            self.require = tuple(r.strip() for r in self.require.split(",") if r.strip())
        self.require = tuple(r for r in self.require if r != "none")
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
        need = ALGORITHMS[self.algorithm].min_pop
        if self.pop < need:
            raise ConfigError("pop", f"{self.pop} is too small for {self.algorithm} "
                              f"(needs >= {need})")
        for name in ("crossover_rate", "mutation_rate"):
            v = getattr(self, name)
            if v is not None and not 0 <= v <= 1:
                raise ConfigError(name, f"{v} is out of range [0, 1]")
        if not self.near_distance > 0:
            raise ConfigError("near_distance", f"{self.near_distance} must be positive")
        if self.sigma is not None and not 0 < self.sigma <= 1:
            raise ConfigError("sigma", f"{self.sigma} is out of range (0, 1]")
        if self.genome not in ("supershape", "donut"):
            raise ConfigError("genome", f"{self.genome!r} is unknown: supershape or donut")
        for name, readings in (("crossover_reading", CROSSOVER_READINGS),
                               ("mutation_reading", MUTATION_READINGS)):
            if getattr(self, name) not in (None, *readings):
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

        Operator options the algorithm does not read are dropped: configs written before
        they were refused hold them (``crossover_rate`` of an nsga2 run), with no effect.

        Parameters
        ----------
        d : dict
            Field names and values; a field left out takes its default.
        """
        names = {f.name for f in fields(cls)}
        spec = ALGORITHMS.get(d.get("algorithm", cls.algorithm))
        unread = set(OPERATOR_OPTIONS) - set(spec.options) if spec else set()
        d = {"require": (), **d}  # a run stored before require had a default required none
        return cls(**{k: v for k, v in d.items() if k in names and k not in unread})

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
        write_json(path, data, indent=2)

    @classmethod
    def read(cls, path: Path) -> RunConfig:
        """Read the config stored in a ``config.json``.

        Parameters
        ----------
        path : Path
            The file :meth:`write` wrote.
        """
        return cls.from_dict(read_json(path)["config"])


def package_versions() -> dict[str, str]:
    """Versions of gielis and the packages a run's results depend on."""
    out = {}
    for pkg in ("gielis", "pymoo", "numpy", "scipy", "trimesh", "pyrender2", "PyOpenGL",
                "scikit-image", "opencv-contrib-python-headless"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out
