"""How a supershape is sampled: one mesh per genome, and the formula measures' 1-D grids.

A supershape is the spherical product r1(θ)·r2(φ), so each profile curve can be sampled on
its own non-uniform grid, dense where it bends and sparse where it is smooth, and the
product of the two is still a watertight latitude-longitude mesh with the same topology as
a uniform one (:func:`gielis.shapes.topology.sphere_faces`). :func:`profile_grid` chooses
those positions so that every chord stays within a tolerance in millimetres of the curve
at the print size (0.2 mm at 60 mm: a common FDM layer, half a 0.4 mm nozzle, and under
half a pixel of a 128 px view of the same shape). That grid gives *the* mesh of a genome
(:func:`mesh_for`): the one rendered for the measures, print-checked, pictured and written
to STL/3MF, and the views draw it as the exported file's views draw it, so a candidate
and its file score alike (``tests/aesthetics/test_policy.py``).

The formula measures (radius differential, the papers' fitness) read 1-D grids of each
factor, not a mesh (``resolution_for(shape, "measure")``). A superformula factor
r(θ) = (|cos(mθ/4)|^n2 + |sin(mθ/4)|^n3)^(-1/n1) has about m lobes per turn, and in
``t = mθ/4`` its log radius bends with a curvature of order ``κ = max(n2, n3) / n1``, so
with a step Δt the relative radius error between samples is about ``κ·Δt²/8``: a factor
needs ``N = (t-range) / Δt`` samples with ``Δt = sqrt(8 ε / κ)`` for a relative error ε
(ε = 1e-5, at least 1024 and at most 65536 samples per factor).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .errors import InvalidShape, ParameterError
from .superformula import log_superformula

__all__ = ["USES", "resolution_for", "mesh_for", "profile_grid",
           "ProfileGrid", "samples_for", "chord_error_mm", "FINE_SAMPLES", "MAX_GRID",
           "MEASURE_EPS", "MEASURE_CAP", "EXPORT_TOLERANCE_MM"]

#: The uses :func:`resolution_for` answers: 1-D measure grids, or the one mesh's grid
#: (``"render"`` and ``"export"`` are the same grid, kept as names of what it is used for).
USES = ("measure", "mesh", "render", "export")
#: Relative radius error the formula measures' 1-D grids aim for.
MEASURE_EPS = 1e-5
#: Fewest and most samples per factor for the formula measures.
MEASURE_FLOOR, MEASURE_CAP = 1024, 65536
#: Chord tolerance of the one mesh at the print size
#: (:data:`gielis.shapes.printsize.PRINT_SIZE_MM`, the project's one print size): 0.2 mm,
#: a common FDM layer and half a 0.4 mm nozzle (a printer does not resolve finer).
EXPORT_TOLERANCE_MM = 0.2
#: Fine samples of each profile curve the one mesh's grid is chosen from
#: (:func:`profile_grid`).
FINE_SAMPLES = 4096
#: Most longitudes and latitude steps of the one mesh: where more would be needed the
#: spikes are finer than a nozzle (they fail the print checks anyway).
MAX_GRID = (384, 192)
#: Evenly spaced points each profile starts from before it is refined.
GRID_START = (16, 8)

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


def _curves(shape, n: int, *, theta=None, phi=None):
    """Fine samples of the two profile curves, both scaled as the mesh's worst ring/meridian.

    ``theta``/``phi`` given: the ring/meridian at those angles instead (the scale and the
    extent still come from the ``n`` fine samples).
    """
    ft = -np.pi + 2.0 * np.pi * np.arange(n) / n
    fp = -np.pi / 2 + np.pi * np.arange(n + 1) / n
    lr1 = log_superformula(ft, *_factor(shape, 1))
    lr2 = log_superformula(fp, *_factor(shape, 2))
    for name, lr in (("r1", lr1), ("r2", lr2)):
        if not np.all(np.isfinite(lr)):
            raise InvalidShape(f"radius {name} is zero or infinite somewhere on the fine grid",
                               getattr(shape, "genome", None))
    top1, top2 = lr1.max(), lr2.max()
    # divide out the largest radii to keep exp() in range: the scale cancels at print size
    r1, r2 = np.exp(lr1 - top1), np.exp(lr2 - top2)
    theta, phi = (ft if theta is None else theta), (fp if phi is None else phi)
    q1 = r1 if theta is ft else np.exp(log_superformula(theta, *_factor(shape, 1)) - top1)
    q2 = r2 if phi is fp else np.exp(log_superformula(phi, *_factor(shape, 2)) - top2)
    ring = np.stack([q1 * np.cos(theta), q1 * np.sin(theta)], axis=1) * (r2 * np.cos(fp)).max()
    meridian = np.stack([r1.max() * q2 * np.cos(phi), q2 * np.sin(phi)], axis=1)
    theta, phi = ft, fp
    # The largest extent of the solid. x = (r1 cos θ)(r2 cos φ) is a product of two factors,
    # the second >= 0, so its extremes are products of the factors' extremes (likewise y);
    # z = r2 sin φ does not depend on θ.
    b = r2 * np.cos(phi)
    extent = float(np.ptp(r2 * np.sin(phi)))
    for a in (r1 * np.cos(theta), r1 * np.sin(theta)):
        hi, lo = a.max(), a.min()
        extent = max(extent, max(hi * b.max(), hi * b.min()) - min(lo * b.max(), lo * b.min()))
    return ring, meridian, float(extent)


def _print_size(size_mm: float | None) -> float:
    if size_mm is not None:
        return float(size_mm)
    # printsize loads trimesh, which listing or sampling shapes must not (CLI start-up)
    from .printsize import PRINT_SIZE_MM

    return PRINT_SIZE_MM


@dataclass(frozen=True, eq=False)
class ProfileGrid:
    """A latitude-longitude grid placed along each profile curve: the one mesh's grid.

    ``theta`` holds the U longitudes (ascending, from -π, periodic: no seam duplicate);
    ``phi`` the V + 1 latitudes from pole to pole (-π/2 ... π/2, both included).
    :meth:`Supershape.mesh` takes it wherever it takes a resolution.

    Parameters
    ----------
    theta, phi : numpy.ndarray
    tolerance_mm : float, optional
        The chord tolerance it was chosen for, at the print size.
    """

    theta: np.ndarray
    phi: np.ndarray
    tolerance_mm: float | None = None

    @property
    def size(self) -> tuple[int, int]:
        """``(U, V)``: longitudes and latitude steps."""
        return len(self.theta), len(self.phi) - 1


def _fine(closed: bool, n: int) -> np.ndarray:
    if closed:
        return -np.pi + 2.0 * np.pi * np.arange(n) / n
    return -np.pi / 2 + np.pi * np.arange(n + 1) / n


def _segment_errors(points: np.ndarray, a: np.ndarray, b: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Per segment ``a[k] .. b[k]`` of ``points``: largest chord distance, and where."""
    n = len(points)
    lengths = b - a
    seg = np.repeat(np.arange(len(a)), lengths)
    starts = np.cumsum(lengths) - lengths
    j = a[seg] + np.arange(len(seg)) - starts[seg]
    p = points[j % n]
    # each chord once per segment, then spread over its points
    ends = points[a % n]
    chord = points[b % n] - ends
    pa, d = ends[seg], chord[seg]
    cross = np.abs(d[:, 0] * (p[:, 1] - pa[:, 1]) - d[:, 1] * (p[:, 0] - pa[:, 0]))
    length = np.hypot(chord[:, 0], chord[:, 1])
    if length.all():
        dist = cross / length[seg]
    else:  # a chord of zero length: the distance to its point
        length = length[seg]
        with np.errstate(invalid="ignore", divide="ignore"):
            dist = np.where(length > 0, cross / length, np.hypot(*(p - pa).T))
    err = np.maximum.reduceat(dist, starts)
    pos = np.flatnonzero(dist == err[seg])  # every segment has one: its own start at least
    # the first such point of each segment (seg[pos] ascends)
    s = seg[pos]
    first = pos[np.concatenate(([True], s[1:] != s[:-1]))]
    return err, j[first]


def _select(points: np.ndarray, closed: bool, limit: float, cap: int, start: int) -> np.ndarray:
    """Choose the indices of ``points`` whose chords stay within ``limit`` (Douglas-Peucker).

    Starts from ``start`` evenly spaced points and splits every segment whose farthest point
    lies beyond ``limit`` at that point, all segments of a round at once, until none does or
    ``cap`` points are chosen (then the worst segments are split first). A segment within
    the limit is final: only the new halves are measured again.
    """
    n = len(points) if closed else len(points) - 1
    idx = np.unique(np.round(np.linspace(0, n, start + 1)).astype(np.int64))
    a, b = idx[:-1], idx[1:]
    chosen = len(idx) - (1 if closed else 0)
    while len(a) and chosen < cap:
        err, where = _segment_errors(points, a, b)
        bad = np.flatnonzero((err > limit) & (where > a))
        if bad.size > cap - chosen:
            bad = bad[np.argsort(-err[bad], kind="stable")[:cap - chosen]]
        chosen += bad.size
        idx = np.concatenate([idx, where[bad]])
        a = np.concatenate([a[bad], where[bad]])
        b = np.concatenate([where[bad], b[bad]])
    idx = np.unique(idx)
    return idx[:-1] if closed else idx


def _limit_and_curves(shape, print_size_mm, tolerance_mm):
    print_size_mm = _print_size(print_size_mm)
    if not (print_size_mm > 0 and tolerance_mm > 0):
        raise ParameterError(f"print_size_mm={print_size_mm:g} and tolerance_mm="
                             f"{tolerance_mm:g} must both be > 0")
    ring, meridian, extent = _fine_curves(shape)
    return tolerance_mm * extent / print_size_mm, ring, meridian


@lru_cache(maxsize=16)
def _fine_curves(shape):
    """Return :func:`_curves` at :data:`FINE_SAMPLES`, kept for the last few shapes.

    Meshing a shape again (its picture, its file) reuses the samples (a shape is frozen, so
    it is its own key).
    """
    out = _curves(shape, FINE_SAMPLES)
    for a in out[:2]:
        a.setflags(write=False)
    return out


def _grid(ring, meridian, limit, cap=MAX_GRID) -> ProfileGrid:
    iu = _select(ring, True, limit, cap[0], GRID_START[0])
    iv = _select(meridian, False, limit, cap[1] + 1, GRID_START[1])
    return ProfileGrid(_fine(True, FINE_SAMPLES)[iu], _fine(False, FINE_SAMPLES)[iv])



def _triangles(grid: ProfileGrid) -> int:
    u, v = grid.size
    return 2 * u * (v - 1)


def profile_grid(shape, *, print_size_mm: float | None = None,
                 tolerance_mm: float = EXPORT_TOLERANCE_MM,
                 max_triangles: int | None = None) -> ProfileGrid:
    """Place the one mesh's longitudes and latitudes along the shape's two profile curves.

    The ring r1(θ)(cos θ, sin θ) at the widest latitude and the meridian
    (max r1 · r2(φ) cos φ, r2(φ) sin φ), each scaled so the solid's largest extent is
    ``print_size_mm``, are sampled :data:`FINE_SAMPLES` times each and thinned by
    Douglas-Peucker to the fewest points whose chords stay within ``tolerance_mm`` of the
    fine curve: dense where the curve bends, sparse where it is smooth; at most
    :data:`MAX_GRID` points per profile. Pure numpy, so equal genomes give equal grids.

    Parameters
    ----------
    shape : Supershape
    print_size_mm : float, optional
        Largest extent of the print (default :data:`gielis.shapes.PRINT_SIZE_MM`).
    tolerance_mm : float
        Largest chord error, mm (default :data:`EXPORT_TOLERANCE_MM`).
    max_triangles : int, optional
        A triangle budget: the tolerance is loosened in steps of 1.25 until the mesh has
        at most this many triangles (the grid then says its tolerance in ``tolerance_mm``).

    Returns
    -------
    ProfileGrid

    Examples
    --------
    >>> from gielis.shapes import preset
    >>> profile_grid(preset("sphere")).size < profile_grid(preset("star")).size
    True
    """
    limit, ring, meridian = _limit_and_curves(shape, print_size_mm, tolerance_mm)
    grid = _grid(ring, meridian, limit)
    scale = 1.0
    if max_triangles is not None and _triangles(grid) > max_triangles:
        # points per profile go as tolerance^-1/2, so triangles as 1/tolerance: jump there
        scale = _triangles(grid) / max_triangles
        grid = _grid(ring, meridian, limit * scale)
    while max_triangles is not None and _triangles(grid) > max_triangles:
        scale *= 1.25
        grid = _grid(ring, meridian, limit * scale)
    return ProfileGrid(grid.theta, grid.phi, tolerance_mm * scale)


def chord_error_mm(shape, grid, *, print_size_mm: float | None = None,
                   between: int = 15) -> float:
    """Largest distance (mm) between a grid's chords and the formula's two profile curves.

    Measured independently of :func:`profile_grid`'s fine samples: the ring and the
    meridian (at their largest scale in the solid, the shape scaled so its largest extent
    is ``print_size_mm``) are evaluated at ``between`` evenly spaced angles inside every
    interval of the grid, and each point's distance to that interval's chord is taken.

    Parameters
    ----------
    shape : Supershape
    grid : ProfileGrid or int or (int, int)
        The one mesh's grid, or a uniform U x V one.
    print_size_mm : float, optional
        Largest extent of the print.
    between : int
        Points measured inside each interval.

    Returns
    -------
    float
        Millimetres, ``>= 0``.
    """
    if not isinstance(grid, ProfileGrid):
        u, v = (grid, grid) if isinstance(grid, int) else grid
        grid = ProfileGrid(_fine(True, u), _fine(False, v))
    print_size_mm = _print_size(print_size_mm)
    extent = _fine_curves(shape)[2]
    worst = 0.0
    t = np.arange(between + 2) / (between + 1)
    for closed, knots in ((True, grid.theta), (False, grid.phi)):
        ends = np.append(knots, knots[0] + 2 * np.pi) if closed else knots
        ang = ends[:-1, None] + np.diff(ends)[:, None] * t[None, :]
        ring, meridian, _ = _curves(shape, FINE_SAMPLES, theta=ang.ravel() if closed else None,
                                    phi=None if closed else ang.ravel())
        pts = (ring if closed else meridian).reshape(ang.shape + (2,))
        a, b, p = pts[:, :1], pts[:, -1:], pts
        d = b - a
        length = np.hypot(d[..., 0], d[..., 1])
        cross = np.abs(d[..., 0] * (p[..., 1] - a[..., 1]) - d[..., 1] * (p[..., 0] - a[..., 0]))
        worst = max(worst, float((cross / np.maximum(length, 1e-300)).max()))
    return worst * print_size_mm / extent


def resolution_for(shape, use: str = "mesh", *, print_size_mm: float | None = None,
                   tolerance_mm: float = EXPORT_TOLERANCE_MM, view_size: int | None = None):
    """Return how a supershape is sampled for one use (module docstring).

    Parameters
    ----------
    shape : Supershape
        The shape (its genes decide).
    use : str
        ``"measure"``: ``(U, V)`` samples per factor for the formula measures' 1-D grids;
        ``"mesh"`` (or ``"render"``, ``"export"``: the same): the one mesh's
        :class:`ProfileGrid`.
    print_size_mm, tolerance_mm : float
        Print size (largest extent) and the chord tolerance of the mesh.
    view_size : int, optional
        Accepted for callers that name their view; the mesh does not depend on it.

    Returns
    -------
    tuple of int or ProfileGrid
        Pass a grid to :meth:`Supershape.mesh`.

    Examples
    --------
    >>> from gielis.shapes import preset
    >>> fine = resolution_for(preset("range240-run1"), "measure")
    >>> coarse = resolution_for(preset("cube"), "measure")
    >>> fine[0] > coarse[0]
    True
    """
    if use == "measure":
        u = samples_for(*_factor(shape, 1)[:4], span=2 * math.pi, eps=MEASURE_EPS,
                        floor=MEASURE_FLOOR, cap=MEASURE_CAP)
        v = samples_for(*_factor(shape, 2)[:4], span=math.pi, eps=MEASURE_EPS,
                        floor=MEASURE_FLOOR, cap=MEASURE_CAP)
        return u, v
    if use in USES:
        return profile_grid(shape, print_size_mm=print_size_mm, tolerance_mm=tolerance_mm)
    raise ParameterError(f"use={use!r} is not one of {', '.join(USES)}")


def mesh_for(shape, use: str = "mesh", *, resolution=None, **options):
    """Return *the* mesh of ``shape``: what is rendered, print-checked, pictured and printed.

    Parameters
    ----------
    shape : Supershape or Donut
        A donut carries its own grid (its U and V genes: paper 000 evolves them and counts
        them as an objective) and is meshed as it is.
    use : str
        ``"mesh"``, ``"render"`` or ``"export"``: the same mesh (one per genome, on
        :func:`profile_grid`); callers say what they use it for.
    resolution : int or (int, int), optional
        A fixed uniform grid instead of the per-genome one (0 or None: per genome).
    **options
        ``print_size_mm``, ``tolerance_mm`` for :func:`profile_grid` (``view_size`` is
        accepted and ignored).

    Returns
    -------
    trimesh.Trimesh
        The shape's mesh.
    """
    if not hasattr(shape, "resolution_for"):
        return shape.mesh()
    if resolution:
        return shape.mesh(resolution)
    if use not in USES[1:]:
        raise ParameterError(f"use={use!r}: a mesh is for 'mesh', 'render' or 'export'")
    options.pop("view_size", None)
    return shape.mesh(profile_grid(shape, **options))
