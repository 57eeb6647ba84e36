"""An interactive run's options: paper 000's Experiment 3 by default, written to config.json."""

from __future__ import annotations

import platform
import sys
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import gielis.aesthetics as aesthetics
from gielis.evolve.config import ConfigError, package_versions
from gielis.evolve.objectives import Objective, register_objective_kind, resolve_objectives
from gielis.shapes.jsonfile import read_json, write_json

__all__ = ["SessionConfig", "Objective", "parse_objectives", "RATING"]

#: The objective the person gives.
RATING = "rating"


def _rating(way: str) -> Objective:
    """Return the objective kind ``rating``: the 1-10 a person (or the rater) gives, maximized."""
    if way == "min":
        raise ConfigError("objectives", "rating:min: the rating is always maximized")
    if way not in ("", "max"):
        raise ConfigError("objectives", f"rating:{way}: the direction after ':' must be max")
    return Objective(RATING, RATING, "maximize", given=True)


register_objective_kind(RATING, _rating)


def parse_objectives(names) -> tuple[Objective, ...]:
    """Objectives from ``rating,faces:min``-style names; the rating must be among them.

    Read as ``gielis evolve`` reads them (:func:`gielis.evolve.resolve_objectives`: each
    measure output in the registry's direction unless ``:max`` or ``:min`` follows it, a
    target output as its distance to the target), with ``rating`` as one more objective
    kind, always maximized.

    Parameters
    ----------
    names : str or iterable of str
        Objective names.

    Raises
    ------
    gielis.evolve.ConfigError
        Naming ``objectives``: an unknown measure, a bad direction, a repeated name or no
        ``rating``.
    """
    if isinstance(names, str):
        names = [n.strip() for n in names.split(",") if n.strip()]
    names = list(names)
    out = resolve_objectives(names)
    if RATING not in [o.name for o in out]:
        raise ConfigError("objectives", f"{','.join(names)} leaves out 'rating': an "
                          "interactive run has the person's rating as an objective")
    return out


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
    resolution: int = 0  # 0: each genome on the grid its m and exponents need, as in evolve
    assist: bool = False
    assist_std: float = 0.75
    assist_min: int = 18
    assist_rho: float = 0.5
    rater: str | None = None

    def __post_init__(self):
        self.objectives = tuple(self.objectives)
        if self.genome not in ("donut", "supershape"):
            raise ConfigError("genome", f"{self.genome!r} is unknown: donut or supershape")
        for name in ("pop", "generations", "resolution", "assist_min"):
            v = getattr(self, name)
            low = 0 if name == "resolution" else 1
            if isinstance(v, bool) or int(v) != v or v < low:
                raise ConfigError(name, f"{v} is out of range: a whole number >= {low}")
        if self.pop < 2:
            raise ConfigError("pop", f"{self.pop} is too small: rate at least 2 shapes")
        if not self.assist_std > 0:
            raise ConfigError("assist_std", f"{self.assist_std} must be > 0 (rating points)")
        parse_objectives(self.objectives)
        if self.rater is not None:
            known = aesthetics.output_index()
            if self.rater.partition(":")[0] not in known:
                raise ConfigError("rater", f"{self.rater!r} is not a measure output; choose "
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
        doc = {"config": self.to_dict(), "space": space, "versions": package_versions(),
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
        ConfigError
            Naming ``run_dir``, when it is not an interactive run's config.
        """
        try:
            d = read_json(path)["config"]
        except (OSError, ValueError, KeyError) as e:
            raise ConfigError("run_dir", f"{path}: not a run config ({e})") from None
        if d.get("algorithm") != "interactive":
            raise ConfigError("run_dir", f"{path.parent} is not an interactive run (algorithm "
                              f"{d.get('algorithm')!r}); resume it with gielis evolve")
        return cls.from_dict(d)
