"""How finely to sample a supershape: per genome, from its m and exponents, per use.

A superformula factor r(θ) = (|cos(mθ/4)|^n2 + |sin(mθ/4)|^n3)^(-1/n1) has about m lobes
per turn, and in ``t = mθ/4`` its log radius bends with a curvature of order
``κ = max(n2, n3) / n1`` (the second derivative of ``-(n/n1)·log cos t``). Sampled with a
step Δt, the relative radius error between samples is about ``κ·Δt²/8``, so a factor
needs ``N = (t-range) / Δt`` samples with ``Δt = sqrt(8 ε / κ)`` for a relative error ε.
A fixed 64 x 64 grid gives a shape with m ≈ 180 about one sample per third lobe: the mesh
is an aliased polygon, not the formula's shape.

Three uses want different grids, so each is chosen separately (:func:`resolution_for`):

``"measure"``
    Formula measures (radius differential, the papers' fitness) read 1-D grids of each
    factor, not a mesh: ε = 1e-5, at least 1024 and at most 65536 samples per factor.
``"render"``
    The mesh drawn into the views: ε = one pixel of a ``view_size`` view of the unit
    bounding sphere (1 / view_size), at least 64 (the grid every shape had before) and at
    most what the view can show: a feature narrower than two pixels does not survive
    rasterisation, so one sample per two pixels of the outline (π·view_size / 2 around,
    half that from pole to pole: 202 x 101 at 128 px, 40 000 triangles).
``"export"``
    The printed mesh: the smallest grid on a ladder (64 ... 256) whose chords stay within
    ``tolerance_mm`` of the formula's curves at ``print_size_mm`` (measured on a fine
    sample of the two profile curves; see :func:`chord_error_mm`). The cap (256 x 256,
    130 000 triangles, a 6.5 MB STL) wins when nothing on the ladder meets the tolerance:
    the spikes that need more are thinner than a nozzle and fail the print checks anyway,
    and a 512 grid made 26 MB files that filled a run's ``best/`` with gigabytes.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError
from .superformula import log_superformula

__all__ = ["USES", "resolution_for", "mesh_for", "samples_for", "chord_error_mm", "EXPORT_LADDER",
           "MEASURE_EPS", "MEASURE_CAP", "RENDER_FLOOR", "EXPORT_TOLERANCE_MM"]

#: The uses a grid is chosen for.
USES = ("measure", "render", "export")
#: Relative radius error the formula measures' 1-D grids aim for.
MEASURE_EPS = 1e-5
#: Fewest and most samples per factor for the formula measures.
MEASURE_FLOOR, MEASURE_CAP = 1024, 65536
#: Fewest longitudes/latitudes of a render mesh (the grid every shape had before).
RENDER_FLOOR = 64
#: Chord tolerance of :func:`resolution_for`'s ``"export"`` use, at the print size
#: (:data:`gielis.shapes.printsize.PRINT_SIZE_MM`, the project's one print size): 0.2 mm,
#: a common FDM layer and half a 0.4 mm nozzle (a printer does not resolve finer).
EXPORT_TOLERANCE_MM = 0.2
#: Grid sizes the export search tries, coarse to fine (all divide :data:`_FINE`).
EXPORT_LADDER = (64, 96, 128, 192, 256)
_FINE = 12288


def _factor(shape, i: int) -> tuple[float, float, float, float, float, float]:
    return (getattr(shape, f"m{i}"), getattr(shape, f"n{i}1"), getattr(shape, f"n{i}2"),
            getattr(shape, f"n{i}3"), getattr(shape, f"a{i}", 1.0), getattr(shape, f"b{i}", 1.0))


def samples_for(m: float, n1: float, n2: float, n3: float, *, span: float, eps: float,
                floor: int, cap: int) -> int:
    """Count the samples of one factor over an angle ``span`` for a relative radius error ``eps``.

    Parameters
    ----------
    m, n1, n2, n3 : float
        The factor's genes.
    span : float
        The angle range sampled: 2π for θ, π for φ.
    eps : float
        Target relative radius error between samples (``κ·Δt²/8``, module docstring).
    floor, cap : int
        Bounds of the answer.

    Returns
    -------
    int
        ``floor <= N <= cap``.

    Examples
    --------
    >>> few = samples_for(4, 10, 10, 10, span=2 * math.pi, eps=1e-3, floor=8, cap=10**6)
    >>> many = samples_for(180, 10, 10, 10, span=2 * math.pi, eps=1e-3, floor=8, cap=10**6)
    >>> few < many
    True
    """
    kappa = max(1.0, max(abs(n2), abs(n3)) / max(abs(n1), 1e-3))
    dt = math.sqrt(8.0 * eps / kappa)
    n = math.ceil(abs(m) * span / 4.0 / dt)
    return int(min(max(n, floor), cap))


def _render(shape, view_size: int) -> tuple[int, int]:
    eps = 1.0 / view_size
    caps = (math.ceil(math.pi * view_size / 2), math.ceil(math.pi * view_size / 4))
    u = samples_for(*_factor(shape, 1)[:4], span=2 * math.pi, eps=eps, floor=RENDER_FLOOR,
                    cap=max(caps[0], RENDER_FLOOR))
    v = samples_for(*_factor(shape, 2)[:4], span=math.pi, eps=eps, floor=RENDER_FLOOR,
                    cap=max(caps[1], RENDER_FLOOR))
    return u, v


def _curves(shape, n: int):
    """Fine samples of the two profile curves, both scaled as the mesh's worst ring/meridian."""
    theta = -np.pi + 2.0 * np.pi * np.arange(n) / n
    phi = -np.pi / 2 + np.pi * np.arange(n + 1) / n
    lr1 = log_superformula(theta, *_factor(shape, 1))
    lr2 = log_superformula(phi, *_factor(shape, 2))
    if not (np.all(np.isfinite(lr1)) and np.all(np.isfinite(lr2))):
        raise ParameterError(f"{shape.describe()}: a radius is zero or infinite on the fine "
                             "grid; no export grid can follow it")
    # divide out the largest radii to keep exp() in range: the scale cancels at print size
    r1, r2 = np.exp(lr1 - lr1.max()), np.exp(lr2 - lr2.max())
    ring = np.stack([r1 * np.cos(theta), r1 * np.sin(theta)], axis=1) * (r2 * np.cos(phi)).max()
    meridian = np.stack([r1.max() * r2 * np.cos(phi), r2 * np.sin(phi)], axis=1)
    # the largest extent of the solid, on a coarser 2-D grid of its points
    sub1, sub2 = slice(None, None, max(1, n // 512)), slice(None, None, max(1, n // 256))
    rc = (r2[sub2] * np.cos(phi[sub2]))[:, None] * r1[sub1][None, :]
    x, y = rc * np.cos(theta[sub1]), rc * np.sin(theta[sub1])
    z = r2[sub2] * np.sin(phi[sub2])
    extent = max(np.ptp(x), np.ptp(y), np.ptp(z))
    return ring, meridian, float(extent)


def _chord(points: np.ndarray, n: int, closed: bool) -> float:
    """Largest distance of the fine ``points`` from the chords of every ``q``-th one."""
    m = len(points) - (0 if closed else 1)
    q = m // n
    ends = np.concatenate([points, points[:1]]) if closed else points
    a = ends[0:m:q][:, None, :]
    b = ends[q:m + 1:q][:, None, :]
    idx = np.arange(m).reshape(n, q)
    p = ends[idx]
    d = b - a
    length = np.sqrt((d ** 2).sum(-1))
    cross = np.abs(d[..., 0] * (p[..., 1] - a[..., 1]) - d[..., 1] * (p[..., 0] - a[..., 0]))
    with np.errstate(invalid="ignore", divide="ignore"):
        dist = np.where(length > 0, cross / length,
                        np.sqrt(((p - a) ** 2).sum(-1)))
    return float(dist.max())


def chord_error_mm(shape, u: int, v: int, *, print_size_mm: float | None = None) -> float:
    """Largest distance (mm) between a U x V grid's chords and the formula's curves.

    Measured on the two profile curves at their largest scale in the solid (the ring
    r1(θ) at the widest latitude, the meridian r2(φ) stretched by the largest r1), each
    sampled 12288 times, with the shape scaled so its largest extent is
    ``print_size_mm``. ``u`` and ``v`` must divide 12288 (the :data:`EXPORT_LADDER` does).

    Parameters
    ----------
    shape : Supershape
        The shape.
    u, v : int
        Longitudes and latitude steps of the grid.
    print_size_mm : float
        Largest extent of the print.

    Returns
    -------
    float
        Millimetres, ``>= 0``.
    """
    print_size_mm = _print_size(print_size_mm)
    if _FINE % u or _FINE % v:
        raise ParameterError(f"grid {u} x {v}: both must divide {_FINE}")
    ring, meridian, extent = _curves(shape, _FINE)
    scale = print_size_mm / extent
    return scale * max(_chord(ring, u, closed=True), _chord(meridian, v, closed=False))


def _print_size(size_mm: float | None) -> float:
    if size_mm is not None:
        return float(size_mm)
    # printsize loads trimesh, which listing or sampling shapes must not (CLI start-up)
    from .printsize import PRINT_SIZE_MM

    return PRINT_SIZE_MM


def _export(shape, print_size_mm: float, tolerance_mm: float) -> tuple[int, int]:
    ring, meridian, extent = _curves(shape, _FINE)
    limit = tolerance_mm * extent / print_size_mm
    pick = []
    for curve, closed in ((ring, True), (meridian, False)):
        n = EXPORT_LADDER[-1]
        for cand in EXPORT_LADDER:
            if _chord(curve, cand, closed) <= limit:
                n = cand
                break
        pick.append(n)
    return pick[0], pick[1]


def resolution_for(shape, use: str = "render", *, view_size: int = 128,
                   print_size_mm: float | None = None,
                   tolerance_mm: float = EXPORT_TOLERANCE_MM) -> tuple[int, int]:
    """Return the grid ``(U, V)`` a supershape needs for one use (module docstring).

    Parameters
    ----------
    shape : Supershape
        The shape (its genes m, n1, n2, n3 per factor decide).
    use : str
        ``"measure"`` (1-D samples per factor for the formula measures), ``"render"`` or
        ``"export"``.
    view_size : int
        Pixels of the views the render mesh is drawn into (``"render"``).
    print_size_mm, tolerance_mm : float
        Print size (largest extent) and the chord tolerance (``"export"``).

    Returns
    -------
    tuple of int
        ``(U, V)``: longitudes and latitude steps; pass it to :meth:`Supershape.mesh`.

    Examples
    --------
    >>> from gielis.shapes import preset
    >>> fine = resolution_for(preset("range240-run1"), "render")
    >>> coarse = resolution_for(preset("cube"), "render")
    >>> fine[1] > coarse[1] == 64
    True
    """
    if use == "measure":
        u = samples_for(*_factor(shape, 1)[:4], span=2 * math.pi, eps=MEASURE_EPS,
                        floor=MEASURE_FLOOR, cap=MEASURE_CAP)
        v = samples_for(*_factor(shape, 2)[:4], span=math.pi, eps=MEASURE_EPS,
                        floor=MEASURE_FLOOR, cap=MEASURE_CAP)
        return u, v
    if use == "render":
        if int(view_size) < 8:
            raise ParameterError(f"view_size={view_size} is out of range: must be >= 8")
        return _render(shape, int(view_size))
    if use == "export":
        print_size_mm = _print_size(print_size_mm)
        if not (print_size_mm > 0 and tolerance_mm > 0):
            raise ParameterError(f"print_size_mm={print_size_mm:g} and tolerance_mm="
                                 f"{tolerance_mm:g} must both be > 0")
        return _export(shape, float(print_size_mm), float(tolerance_mm))
    raise ParameterError(f"use={use!r} is not one of {', '.join(USES)}")


def mesh_for(shape, use: str = "render", *, resolution=None, **options):
    """Mesh ``shape`` for ``use`` on the grid :func:`resolution_for` picks for it.

    Parameters
    ----------
    shape : Supershape or Donut
        A donut carries its own grid (its U and V genes) and is meshed as it is.
    use : str
        ``"measure"`` is not a mesh use (the formula measures sample 1-D grids), so
        ``"render"`` or ``"export"``.
    resolution : int or (int, int), optional
        A fixed grid instead of the per-genome one (0 or None: per genome).
    **options
        Passed to :func:`resolution_for` (``view_size``, ``print_size_mm``,
        ``tolerance_mm``).

    Returns
    -------
    trimesh.Trimesh
        The shape's mesh.
    """
    if not hasattr(shape, "resolution_for"):
        return shape.mesh()
    if resolution:
        return shape.mesh(resolution)
    if use not in ("render", "export"):
        raise ParameterError(f"use={use!r}: a mesh is for 'render' or 'export'")
    return shape.mesh(resolution_for(shape, use, **options))
