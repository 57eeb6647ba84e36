"""A run's configuration: everything needed to repeat it, written to ``config.json``."""

from __future__ import annotations

import json
import os
import platform
import sys
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

from gielis.shapes.atomic import atomic_write
from gielis.shapes.errors import ParameterError

__all__ = ["RunConfig", "package_versions"]


@dataclass
class RunConfig:
    """Options of ``gielis evolve``; the seed and these give the same run again.

    ``workers`` changes speed only, never results, and is not part of the run's identity.
    """

    algorithm: str = "nsga2"
    objectives: tuple[str, ...] = ()
    genome: str = "supershape"
    range: str = "0-60"
    pop: int = 40
    generations: int = 25
    seed: int = 1
    workers: int = field(default_factory=lambda: os.cpu_count() or 1)
    resolution: int = 64
    render_size: int = 128
    views: str = "fibonacci-42"  # aesthetics.scoring.VIEW_SET: see why there
    crossover_rate: float = 0.5
    mutation_rate: float = 0.1
    sigma: float = 0.1
    extra_measures: tuple[str, ...] = ()

    def __post_init__(self):
        self.objectives = tuple(self.objectives)
        self.extra_measures = tuple(self.extra_measures)
        for name in ("pop", "generations", "resolution", "render_size"):
            v = getattr(self, name)
            if int(v) != v or v < 1:
                raise ParameterError(f"--{name.replace('_', '-')} {v} is out of range: "
                                     "a whole number >= 1")
        if self.algorithm == "nsga2" and self.pop < 4:
            raise ParameterError(f"--pop {self.pop} is too small for nsga2: use >= 4")
        for name in ("crossover_rate", "mutation_rate"):
            v = getattr(self, name)
            if not 0 <= v <= 1:
                raise ParameterError(f"--{name.replace('_', '-')} {v} is out of range [0, 1]")
        if not 0 < self.sigma <= 1:
            raise ParameterError(f"--sigma {self.sigma} is out of range (0, 1]")
        if self.genome not in ("supershape", "donut"):
            raise ParameterError(f"--genome {self.genome!r} is unknown: supershape or donut")

    @property
    def space_name(self) -> str:
        return "donut" if self.genome == "donut" else self.range

    def to_dict(self) -> dict:
        d = asdict(self)
        d["objectives"] = list(self.objectives)
        d["extra_measures"] = list(self.extra_measures)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> RunConfig:
        names = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in d.items() if k in names})

    def write(self, path: Path, extra: dict | None = None) -> None:
        data = {"config": self.to_dict(), "versions": package_versions(),
                "python": sys.version.split()[0], "platform": platform.platform()}
        data.update(extra or {})
        atomic_write(path, json.dumps(data, indent=2))

    @classmethod
    def read(cls, path: Path) -> RunConfig:
        return cls.from_dict(json.loads(path.read_text())["config"])


def package_versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for pkg in ("gielis", "pymoo", "numpy", "scipy", "trimesh", "pyrender2", "PyOpenGL",
                "scikit-image", "opencv-contrib-python-headless"):
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out
