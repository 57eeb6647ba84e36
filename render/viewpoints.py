"""Named sets of camera directions spread evenly over the sphere."""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import trimesh

__all__ = ["viewpoints", "VIEWPOINT_SETS", "register_viewpoints"]

#: name -> function returning (N, 3) unit vectors; add a set with :func:`register_viewpoints`.
VIEWPOINT_SETS: dict[str, Callable[[], np.ndarray]] = {}


def register_viewpoints(name: str):
    """Register a viewpoint-set function under ``name`` (a decorator)."""

    def wrap(fn):
        VIEWPOINT_SETS[name] = fn
        return fn

    return wrap


def _unit(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _icosphere(subdivisions: int) -> np.ndarray:
    # trimesh's icosphere is deterministic: the same vertex order on every call.
    return _unit(trimesh.creation.icosphere(subdivisions=subdivisions).vertices)


@register_viewpoints("icosphere-42")
def _ico42() -> np.ndarray:
    return _icosphere(1)


@register_viewpoints("icosphere-162")
def _ico162() -> np.ndarray:
    return _icosphere(2)


@register_viewpoints("dodecahedron-20")
def _dodecahedron() -> np.ndarray:
    # The 20 vertices of a regular dodecahedron: (±1, ±1, ±1) and cyclic (0, ±1/φ, ±φ).
    phi = (1 + 5**0.5) / 2
    pts = [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
    for a in (-1 / phi, 1 / phi):
        for b in (-phi, phi):
            pts += [(0, a, b), (a, b, 0), (b, 0, a)]
    return _unit(np.array(pts))


def fibonacci(n: int) -> np.ndarray:
    """``n`` near-uniform directions on the Fibonacci (golden-angle) spiral."""
    i = np.arange(n, dtype=np.float64) + 0.5
    z = 1 - 2 * i / n
    r = np.sqrt(np.clip(1 - z * z, 0, None))
    theta = np.pi * (3 - 5**0.5) * i
    return _unit(np.column_stack([r * np.cos(theta), r * np.sin(theta), z]))


def viewpoints(name: str = "icosphere-42") -> np.ndarray:
    """Return the unit camera directions of a named viewpoint set.

    Parameters
    ----------
    name : str
        ``"icosphere-42"`` (default), ``"icosphere-162"``, ``"dodecahedron-20"`` or
        ``"fibonacci-N"`` for any whole N >= 1.

    Returns
    -------
    (N, 3) float64
        Unit vectors from the shape's centre towards each camera; the same on every call.

    Raises
    ------
    ValueError
        If ``name`` names no set; the message lists the choices.

    Examples
    --------
    >>> viewpoints("icosphere-42").shape
    (42, 3)
    >>> bool(np.allclose(np.linalg.norm(viewpoints("fibonacci-10"), axis=1), 1))
    True
    """
    if isinstance(name, str):
        if name in VIEWPOINT_SETS:
            return VIEWPOINT_SETS[name]().copy()
        m = re.fullmatch(r"fibonacci-(\d+)", name)
        if m and int(m.group(1)) >= 1:
            return fibonacci(int(m.group(1)))
    choices = ", ".join([*VIEWPOINT_SETS, "fibonacci-N"])
    raise ValueError(f"unknown viewpoint set {name!r}; choose one of: {choices}")
