"""Named sets of camera directions spread evenly over the sphere."""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import trimesh

__all__ = ["viewpoints", "VIEWPOINT_SETS", "DEFAULT_VIEWS", "register_viewpoints", "DISTINCT_12",
           "from_azimuth_elevation", "azimuth_elevation", "view_captions"]

#: The view set a renderer uses when none is named, and the one the measures render with
#: (``gielis.aesthetics.scoring.VIEW_SET`` says why 64). Fibonacci directions, not an
#: icosphere's: those come in antipodal pairs, and an orthographic view from -d is the
#: mirror image of the one from d, so the icosphere's 42 hold only 21 distinct outlines.
DEFAULT_VIEWS = "fibonacci-64"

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


#: The people-facing default (``gielis render``): (azimuth, elevation) in degrees, azimuth from
#: +x towards +y, elevation above the x-y plane. Front and top, then five views from above
#: and five from below, each going round. The mirror planes x = 0, y = 0 and z = 0, the
#: half-turns about the axes and the point inversion map every view at least 19 degrees away
#: from every other, so no two tiles are antipodes, mirror images or half-turns of each other
#: for a shape with any of those symmetries (a supershape is always mirror-symmetric in y = 0
#: and z = 0, a donut without twist in x = 0 and z = 0); with an n-fold axis along z as well
#: (n = 3 to 6: a star, a rounded cube) two views still differ by 7 degrees or more. Each of
#: the eight octants holds a view, so a shape without symmetry is seen from every side.
DISTINCT_12 = ((0, 0), (0, 90), (0, 20), (35, 40),
               (105, 60), (210, 10), (280, 25), (30, -70),
               (105, -5), (170, -50), (235, -30), (310, -10))

#: Names of the axis views, by the unit direction they look from (+z is up in every picture).
_AXIS_NAMES = {(1, 0, 0): "front", (-1, 0, 0): "back", (0, 0, 1): "top", (0, 0, -1): "bottom"}


def from_azimuth_elevation(az_el) -> np.ndarray:
    """Return unit directions from (azimuth, elevation) pairs in degrees (azimuth +x to +y)."""
    a = np.radians(np.asarray(az_el, dtype=np.float64).reshape(-1, 2))
    az, el = a[:, 0], a[:, 1]
    d = np.column_stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    d[np.abs(d) < 1e-12] = 0.0  # cos(90°) is 6e-17: keep axis views exactly on the axis
    return _unit(d)


def azimuth_elevation(directions) -> np.ndarray:
    """(N, 2) azimuth in [0, 360) and elevation in [-90, 90] degrees of unit directions."""
    d = _unit(np.asarray(directions, dtype=np.float64).reshape(-1, 3))
    az = np.degrees(np.arctan2(d[:, 1], d[:, 0])) % 360.0
    el = np.degrees(np.arcsin(np.clip(d[:, 2], -1.0, 1.0)))
    return np.column_stack([az, el])


def view_captions(directions) -> list[str]:
    """Caption each direction: ``"az 45° el 35°"``, with the name of an axis view in front.

    Examples
    --------
    >>> view_captions(from_azimuth_elevation([(0, 0), (0, 90), (255, -45)]))
    ['front: az 0° el 0°', 'top: el 90°', 'az 255° el -45°']
    """
    d = _unit(np.asarray(directions, dtype=np.float64).reshape(-1, 3))
    out = []
    for v, (az, el) in zip(d, azimuth_elevation(d), strict=True):
        el_r, az_r = round(el), round(az) % 360
        angles = f"el {el_r}°" if abs(el_r) == 90 else f"az {az_r}° el {el_r}°"
        name = _AXIS_NAMES.get(tuple(np.round(v).astype(int).tolist()))
        out.append(f"{name}: {angles}" if name and np.max(np.abs(v)) > 1 - 1e-9 else angles)
    return out


@register_viewpoints("distinct-12")
def _distinct12() -> np.ndarray:
    return from_azimuth_elevation(DISTINCT_12)


def fibonacci(n: int) -> np.ndarray:
    """``n`` near-uniform directions on the Fibonacci (golden-angle) spiral."""
    i = np.arange(n, dtype=np.float64) + 0.5
    z = 1 - 2 * i / n
    r = np.sqrt(np.clip(1 - z * z, 0, None))
    theta = np.pi * (3 - 5**0.5) * i
    return _unit(np.column_stack([r * np.cos(theta), r * np.sin(theta), z]))


def viewpoints(name: str = DEFAULT_VIEWS) -> np.ndarray:
    """Return the unit camera directions of a named viewpoint set.

    Parameters
    ----------
    name : str
        ``"fibonacci-N"`` for any whole N >= 1 (default :data:`DEFAULT_VIEWS`),
        ``"icosphere-42"``, ``"icosphere-162"``, ``"dodecahedron-20"`` or ``"distinct-12"``
        (:data:`DISTINCT_12`, for pictures).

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
