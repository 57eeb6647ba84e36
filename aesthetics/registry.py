"""The measure registry: each measure is one function registered with what it means.

A measure is a plain function that takes some of ``mesh``, ``views`` and ``genome`` as
keyword arguments (the registry records which) plus keyword-only options, and returns a
float, or a ``dict[str, float]`` when it yields several numbers (flat names such as
``normal_hist_dfn``). A measure that does not apply to its input raises
:class:`NotApplicable` with the reason; :func:`aesthetics.score` turns that into NaN.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["Measure", "NotApplicable", "register", "measures", "get", "output_index",
           "default_names", "INPUTS", "DIRECTIONS"]

#: What a measure may need.
INPUTS = ("mesh", "views", "genome")
#: How a measure is read: higher is better, lower is better, or closest to a target value.
DIRECTIONS = ("maximize", "minimize", "target")


class NotApplicable(ValueError):
    """The measure does not apply to this input (no genome, open mesh, ...).

    The message says why; :func:`gielis.aesthetics.score` reports it as NaN with this
    reason.
    """


@dataclass(frozen=True)
class Measure:
    """One registered measure.

    Attributes
    ----------
    name : str
        Registry name; also the score key unless ``outputs`` names several.
    func : callable
        The function; called as ``func(**{need: value for need in needs})``.
    direction : str
        ``"maximize"``, ``"minimize"`` or ``"target"`` (then ``target`` holds the value).
    range : tuple of float
        ``(low, high)``; ``inf`` where unbounded.
    needs : tuple of str
        Subset of ``("mesh", "views", "genome")``.
    outputs : tuple of str
        The flat score names it yields (``(name,)`` for a single number).
    default : bool
        In :data:`DEFAULT`, the set cheap enough to run on every candidate of an evolution.
    target : float or None
        The best value when ``direction == "target"``.
    output_directions : dict
        Directions of outputs that differ from ``direction`` (see :meth:`direction_of`).
    """

    name: str
    func: Callable
    direction: str
    range: tuple[float, float]
    needs: tuple[str, ...]
    outputs: tuple[str, ...]
    default: bool = False
    target: float | None = None
    output_directions: dict = field(default_factory=dict)

    def direction_of(self, output: str) -> str:
        """Return the direction of one output (``output_directions`` where it differs)."""
        if output not in self.outputs:
            raise ValueError(f"{self.name} has no output {output!r}; it has {self.outputs}")
        return self.output_directions.get(output, self.direction)

    @property
    def doc(self) -> str:
        """The measure function's docstring."""
        return (self.func.__doc__ or "").strip()

    @property
    def summary(self) -> str:
        """The first line of the docstring."""
        return self.doc.split("\n", 1)[0]


_REGISTRY: dict[str, Measure] = {}


def register(name: str, *, direction: str, range: tuple[float, float], needs: tuple[str, ...],
             outputs: tuple[str, ...] | None = None, default: bool = False,
             target: float | None = None,
             output_directions: dict[str, str] | None = None) -> Callable[[Callable], Callable]:
    """Register a measure function (a decorator; the function is returned unchanged).

    Raises
    ------
    ValueError
        For an unknown direction or need, a target direction without a target, or a name
        (or output name) that is already registered.
    """
    if direction not in DIRECTIONS:
        raise ValueError(f"direction={direction!r} is not one of {DIRECTIONS}")
    bad = [n for n in needs if n not in INPUTS]
    if bad or not needs:
        raise ValueError(f"needs={needs!r} must be a non-empty subset of {INPUTS}")
    if (direction == "target") != (target is not None):
        raise ValueError(f"target={target!r} must be given exactly when direction='target'")
    lo, hi = range
    if not lo <= hi:
        raise ValueError(f"range={range!r} must be (low, high) with low <= high")
    outs = tuple(outputs) if outputs else (name,)
    od = dict(output_directions or {})
    bad = [k for k, v in od.items() if k not in outs or v not in ("maximize", "minimize")]
    if bad:
        raise ValueError(f"output_directions={od!r}: {bad[0]!r} is not an output with a "
                         "maximize/minimize direction")

    def deco(func: Callable) -> Callable:
        taken = set(_REGISTRY) | set(_index(_REGISTRY))
        clash = [o for o in {name, *outs} if o in taken]
        if clash:
            raise ValueError(f"measure name {clash[0]!r} is already registered")
        _REGISTRY[name] = Measure(name, func, direction, (float(lo), float(hi)), tuple(needs),
                                  outs, bool(default), None if target is None else float(target),
                                  od)
        return func

    return deco


def measures() -> dict[str, Measure]:
    """All registered measures by name, in registration order.

    Importing :mod:`gielis.aesthetics` has already imported every measure module
    (:mod:`gielis.aesthetics._load` discovers them).
    """
    return dict(_REGISTRY)


def _index(reg: dict[str, Measure]) -> dict[str, Measure]:
    return {o: m for m in reg.values() for o in m.outputs}


def output_index() -> dict[str, Measure]:
    """Every score name (each output of each measure) -> the measure that yields it.

    The one look-up from a flat score name (``normal_hist_dfn``, ``support_share``) to its
    measure; read an output's own direction with ``index[o].direction_of(o)``.
    """
    return _index(measures())


def get(name: str) -> Measure:
    """Return the measure called ``name``, or the one with an output of that name.

    ``get("normal_hist_dfn")`` is ``normal_hist``; an unknown name raises ValueError naming
    the known ones.
    """
    reg = measures()
    found = reg.get(name) or _index(reg).get(name)
    if found is not None:
        return found
    raise ValueError(f"unknown measure {name!r}; known: {', '.join(reg)}")


def default_names() -> tuple[str, ...]:
    """Names of the measures flagged ``default`` (see :data:`aesthetics.DEFAULT`)."""
    return tuple(n for n, m in measures().items() if m.default)
