"""Objectives: measure outputs turned into numbers pymoo minimizes."""

from __future__ import annotations

import math
from dataclasses import dataclass

from gielis.shapes.errors import ParameterError

__all__ = ["Objective", "resolve_objectives", "DEFAULT_OBJECTIVES", "known_objectives"]

#: NSGA-II's default mix: two image-based measures (how varied the views are, and how
#: mirror-symmetric) and the papers' formula fitness (paper 001 eq. 5, linear reading).
DEFAULT_OBJECTIVES = ("view_complexity", "mirror_symmetry", "paper_fitness")


@dataclass(frozen=True)
class Objective:
    """One objective: a measure output and how to read it.

    pymoo minimizes, so a maximized output is negated and a target one becomes the
    distance to its target.
    """

    name: str
    measure: str
    direction: str
    target: float | None = None

    def to_minimize(self, value: float) -> float:
        if value is None or not math.isfinite(value):
            return math.nan
        if self.direction == "maximize":
            return -value
        if self.direction == "target":
            return abs(value - self.target)
        return value

    def from_minimized(self, f: float) -> float:
        """The measure value back from an objective value (targets lose their side)."""
        if self.direction == "maximize":
            return -f
        if self.direction == "target":
            return self.target + f
        return f


def known_objectives() -> dict[str, Objective]:
    """Every measure output the registry offers, as an objective."""
    import gielis.aesthetics as aesthetics
    out = {}
    for m in aesthetics.measures().values():
        for o in m.outputs:
            d = m.direction_of(o)
            out[o] = Objective(o, m.name, d, m.target if d == "target" else None)
    return out


def resolve_objectives(names) -> tuple[Objective, ...]:
    """Objectives by output name, each read in its registry direction unless the name
    ends in ``:max`` or ``:min``; unknown names raise ParameterError listing the choices.
    """
    if isinstance(names, str):
        names = [n.strip() for n in names.split(",") if n.strip()]
    if not names:
        raise ParameterError("--objectives is empty: name at least one measure")
    known = known_objectives()
    out = []
    for item in names:
        n, _, way = item.partition(":")
        if n not in known:
            raise ParameterError(f"unknown objective {n!r}; choose from: {', '.join(known)}")
        o = known[n]
        if way:
            if way not in ("max", "min"):
                raise ParameterError(f"objective {item!r}: the direction after ':' must be "
                                     "max or min")
            o = Objective(n, o.measure, "maximize" if way == "max" else "minimize")
        out.append(o)
    if len({o.name for o in out}) != len(out):
        raise ParameterError(f"--objectives names a measure twice: {','.join(names)}")
    return tuple(out)
