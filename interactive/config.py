"""An interactive run's options: paper 000's Experiment 3 by default, written to config.json."""

from __future__ import annotations

import math
import platform
import sys
from dataclasses import asdict, dataclass, fields
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import gielis.aesthetics as aesthetics
from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import read_json, write_json

__all__ = ["SessionConfig", "Objective", "parse_objectives", "RATING"]

#: The objective the person gives.
RATING = "rating"


@dataclass(frozen=True)
class Objective:
    """One objective: the rating or a measure output, and which way is better."""

    name: str
    direction: str  # "maximize" or "minimize"

    def to_minimize(self, value: float) -> float:
        """Return the number pymoo minimizes (NaN stays NaN: the shape is then infeasible).

        Parameters
        ----------
        value : float
            The rating or the measure's value.
        """
        if value is None or not math.isfinite(value):
            return math.nan
        return -float(value) if self.direction == "maximize" else float(value)


def parse_objectives(names) -> tuple[Objective, ...]:
    """Objectives from ``rating,faces:min``-style names; the rating must be among them.

    Each measure output is read in the registry's direction unless ``:max`` or ``:min``
    follows it; the rating is always maximized.

    Parameters
    ----------
    names : str or iterable of str
        Objective names.

    Raises
    ------
    ParameterError
        For an unknown measure, a bad direction, a repeated name or no ``rating``.
    """
    if isinstance(names, str):
        names = [n.strip() for n in names.split(",") if n.strip()]
    known = aesthetics.output_index()
    out = []
    for item in names:
        n, _, way = item.partition(":")
        if way not in ("", "max", "min"):
            raise ParameterError(f"objective {item!r}: the direction after ':' must be max or "
                                 "min")
        if n == RATING:
            if way == "min":
                raise ParameterError("objective rating:min: the rating is always maximized")
            out.append(Objective(RATING, "maximize"))
            continue
        if n not in known:
            raise ParameterError(f"unknown objective {n!r}; choose rating or a measure: "
                                 f"{', '.join(known)}")
        d = known[n].direction_of(n)
        if way:
            d = "maximize" if way == "max" else "minimize"
        elif d == "target":
            raise ParameterError(f"objective {n!r} has a target value: give {n}:max or {n}:min")
        out.append(Objective(n, d))
    if RATING not in [o.name for o in out]:
        raise ParameterError(f"--objectives {','.join(names)!s} leaves out 'rating': an "
                             "interactive run has the person's rating as an objective")
    if len({o.name for o in out}) != len(out):
        raise ParameterError(f"--objectives names one objective twice: {','.join(names)}")
    return tuple(out)


@dataclass
class SessionConfig:
    """Options of ``gielis interactive``; with the seed they give the same shapes again.

    The defaults are paper 000's Experiment 3: the donut genome (13 evolved genes, the
    wrap flags fixed), 10 generations, the rating maximized and the number of faces
    U + V minimized. ``pop`` 9 fills a 3 x 3 page.
    """

    genome: str = "donut"
    range: str = "0-60"
    pop: int = 9
    generations: int = 10
    objectives: tuple[str, ...] = ("rating", "faces:min")
    seed: int = 1
    resolution: int = 64
    assist: bool = False
    assist_std: float = 0.75
    assist_min: int = 18
    assist_rho: float = 0.5
    rater: str | None = None

    def __post_init__(self):
        self.objectives = tuple(self.objectives)
        if self.genome not in ("donut", "supershape"):
            raise ParameterError(f"--genome {self.genome!r} is unknown: donut or supershape")
        for name in ("pop", "generations", "resolution", "assist_min"):
            v = getattr(self, name)
            if isinstance(v, bool) or int(v) != v or v < 1:
                raise ParameterError(f"--{name.replace('_', '-')} {v} is out of range: a "
                                     "whole number >= 1")
        if self.pop < 2:
            raise ParameterError(f"--pop {self.pop} is too small: rate at least 2 shapes")
        if not self.assist_std > 0:
            raise ParameterError(f"--assist-std {self.assist_std} must be > 0 (rating points)")
        parse_objectives(self.objectives)
        if self.rater is not None:
            known = aesthetics.output_index()
            if self.rater.partition(":")[0] not in known:
                raise ParameterError(f"--rater {self.rater!r} is not a measure output; choose "
                                     f"from: {', '.join(known)}")

    @property
    def space_name(self) -> str:
        """The parameter space's name (``donut`` or a range)."""
        return "donut" if self.genome == "donut" else self.range

    def to_dict(self) -> dict:
        """Return the options as JSON-ready values (``algorithm`` says it is an interactive run)."""
        d = asdict(self)
        # "objectives" holds the measure names a gallery reads columns by; the directions
        # given (faces:min) are kept in "objective_specs", which a resumed run reads.
        d["objectives"] = [o.name for o in parse_objectives(self.objectives)]
        d["objective_specs"] = list(self.objectives)
        d["algorithm"] = "interactive"
        return d

    @classmethod
    def from_dict(cls, d: dict) -> SessionConfig:
        """Options from :meth:`to_dict`'s output (unknown keys ignored).

        Parameters
        ----------
        d : dict
            As read from config.json.
        """
        names = {f.name for f in fields(cls)}
        kw = {k: v for k, v in d.items() if k in names}
        if "objective_specs" in d:
            kw["objectives"] = tuple(d["objective_specs"])
        return cls(**kw)

    def write(self, path: Path, space: dict) -> None:
        """Write config.json: the options, the space and the package versions.

        Parameters
        ----------
        path : Path
            The file.
        space : dict
            The parameter space (``ParameterSpace.to_dict()``).
        """
        versions = {}
        for pkg in ("gielis", "pymoo", "numpy", "scikit-learn", "trimesh", "pyrender2"):
            try:
                versions[pkg] = version(pkg)
            except PackageNotFoundError:
                versions[pkg] = "not installed"
        doc = {"config": self.to_dict(), "space": space, "versions": versions,
               "python": sys.version.split()[0], "platform": platform.platform()}
        write_json(path, doc, indent=2)

    @classmethod
    def read(cls, path: Path) -> SessionConfig:
        """Read the options of a run folder's config.json.

        Parameters
        ----------
        path : Path
            The file.

        Raises
        ------
        ParameterError
            When it is not an interactive run's config.
        """
        try:
            d = read_json(path)["config"]
        except (OSError, ValueError, KeyError) as e:
            raise ParameterError(f"{path}: not a run config ({e})") from None
        if d.get("algorithm") != "interactive":
            raise ParameterError(f"{path.parent} is not an interactive run (algorithm "
                                 f"{d.get('algorithm')!r}); resume it with gielis evolve")
        return cls.from_dict(d)
