"""Objectives: measure outputs turned into numbers pymoo minimizes."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import gielis.aesthetics as aesthetics

from .config import ConfigError

__all__ = ["Objective", "resolve_objectives", "known_objectives", "register_objective_kind"]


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
    #: A derived objective (e.g. ``taste:RUN``): computed by ``derive(measures)`` from the
    #: measure outputs in ``inputs`` instead of read from one measure.
    inputs: tuple[str, ...] = ()
    derive: Callable[[dict], float] | None = field(default=None, compare=False)

    def value(self, measures: dict) -> float:
        """Return the value for a shape's measures (a derived objective computes it)."""
        if self.derive is not None:
            return self.derive(measures)
        return measures.get(self.name, math.nan)

    def to_minimize(self, value: float) -> float:
        """Return the value pymoo minimizes for a measure value (NaN when undefined).

        Parameters
        ----------
        value : float
            The measure output.
        """
        if value is None or not math.isfinite(value):
            return math.nan
        if self.direction == "maximize":
            return -value
        if self.direction == "target":
            return abs(value - self.target)
        return value

    def from_minimized(self, f: float) -> float:
        """Return the measure value of an objective value (targets lose their side).

        Parameters
        ----------
        f : float
            A value :meth:`to_minimize` returned.
        """
        if self.direction == "maximize":
            return -f
        if self.direction == "target":
            return self.target + f
        return f


def known_objectives() -> dict[str, Objective]:
    """Every measure output the registry offers, as an objective."""
    out = {}
    for o, m in aesthetics.output_index().items():
        d = m.direction_of(o)
        out[o] = Objective(o, m.name, d, m.target if d == "target" else None)
    return out


#: Objective kinds named ``KIND:ARGUMENT`` (``taste:RUN``): kind -> resolver(argument).
_KINDS: dict[str, Callable[[str], Objective]] = {}


def register_objective_kind(kind: str, resolver: Callable[[str], Objective]) -> None:
    """Let ``KIND:ARGUMENT`` name an objective built by ``resolver(ARGUMENT)``.

    Parameters
    ----------
    kind : str
        The name before the colon (not a measure output).
    resolver : callable
        Returns an :class:`Objective` (usually derived) or raises ParameterError.
    """
    _KINDS[kind] = resolver


def resolve_objectives(names) -> tuple[Objective, ...]:
    """Objectives by output name, each read in its registry direction.

    Parameters
    ----------
    names : str or sequence of str
        Output names (a comma-separated string or a sequence), each optionally ending in
        ``:max`` or ``:min`` to force the direction.

    Raises
    ------
    ConfigError
        For an empty list, an unknown name (the choices are listed), a bad direction or a
        name given twice.
    """
    if isinstance(names, str):
        names = [n.strip() for n in names.split(",") if n.strip()]
    if not names:
        raise ConfigError("objectives", "is empty: name at least one measure")
    known = known_objectives()
    out = []
    for item in names:
        n, _, way = item.partition(":")
        if n in _KINDS:
            out.append(_KINDS[n](way))
            continue
        if n not in known:
            raise ConfigError("objectives", f"names an unknown objective {n!r}; choose "
                              f"from: {', '.join(known)}")
        o = known[n]
        if way:
            if way not in ("max", "min"):
                raise ConfigError("objectives", f"{item!r}: the direction after ':' must "
                                  "be max or min")
            o = Objective(n, o.measure, "maximize" if way == "max" else "minimize")
        out.append(o)
    if len({o.name for o in out}) != len(out):
        raise ConfigError("objectives", f"names a measure twice: {','.join(names)}")
    return tuple(out)
