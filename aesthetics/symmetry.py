"""Mesh- and formula-based symmetry: ``axis_symmetry`` and ``formula_symmetry``.

The view-based ``mirror_symmetry`` lives in :mod:`aesthetics.mirror`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import trimesh

from gielis.shapes.superformula import log_superformula as log_radius

from ._checks import check_mesh, gene
from .meshfacts import facts
from .registry import NotApplicable, register

__all__ = ["axis_symmetry", "formula_symmetry", "mirror_distance", "surface_cdf", "AXIS_BINS"]


#: Bins of the cumulative distributions axis_symmetry compares (symmetric about 0).
AXIS_BINS = 1024
#: Eigenvalues of the surface covariance closer than this (relative to the largest) are
#: equal: their principal axes are arbitrary, so the whole eigenspace is searched.
_EQUAL_EIGEN = 1e-6
#: Directions tried in a degenerate eigenspace: a half circle (plane) or a hemisphere.
_PLANE_DIRECTIONS = 8
_SPACE_DIRECTIONS = 48


def mirror_distance(t: np.ndarray, w: np.ndarray, bins: int | None = None) -> float:
    """1-Wasserstein distance between a weighted 1-D distribution and its mirror (t -> -t).

    Parameters
    ----------
    t : (K,) array_like
        Sample positions.
    w : (K,) array_like
        Non-negative weights (not all 0).
    bins : int, optional
        None: exact over the merged sorted support; else ``bins`` equal bins symmetric
        about 0 (one weighted bincount; a mirror-symmetric sample set still gives exactly
        0, and the error is at most one bin width).

    Returns
    -------
    float
        ``∫|F(u) - G(u)| du`` with F the weighted CDF of ``t`` and G(u) = 1 - F(-u) the CDF
        of ``-t``; 0 for a distribution symmetric about 0.
    """
    t, w = np.asarray(t, dtype=np.float64), np.asarray(w, dtype=np.float64)
    if bins is not None:
        top = float(np.abs(t).max())
        if top == 0:
            return 0.0
        idx = np.minimum(((t / top + 1.0) * (bins / 2)).astype(np.int64), bins - 1)
        f = np.cumsum(np.bincount(idx, weights=w, minlength=bins)) / w.sum()
        g = 1.0 - np.r_[f[::-1][1:], 0.0]  # P(-T <= u_k) at the same right edges
        return float(np.abs(f - g).sum() * (2.0 * top / bins))
    order = np.argsort(t)
    ts, ws = t[order], w[order] / w.sum()
    cdf = np.cumsum(ws)
    u = np.sort(np.concatenate([ts, -ts[::-1]]), kind="stable")  # two sorted runs: a merge
    f = np.concatenate([[0.0], cdf])[np.searchsorted(ts, u, side="right")]
    # P(-T <= u) = P(T >= -u) = 1 - P(T < -u)
    g = 1.0 - np.concatenate([[0.0], cdf])[np.searchsorted(ts, -u, side="left")]
    return float(np.sum(np.abs(f - g)[:-1] * np.diff(u)))


def surface_cdf(tv: np.ndarray, faces: np.ndarray, area: np.ndarray, top: float,
                bins: int = AXIS_BINS) -> np.ndarray:
    """Exact CDFs of the surface's area measure projected on some directions, on a grid.

    A uniform measure on a triangle projects on a line to the triangular distribution
    between its vertices' projections a <= b <= c (mode at b), whose CDF is the sum of
    three squared ramps ``α_j (u - t_j)²₊`` with α_a = 1/(L(b - a)), α_c = 1/(L(c - b)),
    α_b = -(α_a + α_c), L = c - a. Summed over the faces with their areas, the CDF at
    each grid edge u_k is ``u_k² S0 - 2 u_k S1 + S2`` with S_p the running sums of
    ``α t^p`` below u_k: three weighted bincounts and cumulative sums per direction.

    Parameters
    ----------
    tv : (D, V) array
        The vertices' projections on D directions.
    faces : (F, 3) int array
        The triangles.
    area : (F,) array
        Face areas (weights).
    top : float
        Half-width of the grid, at least the largest ``|t|``.
    bins : int
        Grid cells over [-top, top].

    Returns
    -------
    (D, bins + 1) float64
        The CDF at the edges ``linspace(-top, top, bins + 1)``.
    """
    t0, t1, t2 = (np.take(tv, faces[:, i], axis=1) for i in range(3))
    a = np.minimum(np.minimum(t0, t1), t2)
    c = np.maximum(np.maximum(t0, t1), t2)
    b = t0 + t1
    b += t2
    b -= a
    b -= c
    # an edge-on triangle: widen its gaps to a tenth of a cell about the mode, so the ramps'
    # coefficients (~ 1 / gap²) stay small enough for u² S0 - 2u S1 + S2 not to cancel
    # away the CDF; widening both sides keeps a mirror-symmetric surface symmetric
    step = 2.0 * top / bins
    eps = 0.1 * step
    np.minimum(a, b - eps, out=a)
    np.maximum(c, b + eps, out=c)
    w = area / area.sum()
    w = w / (c - a)
    alpha_a = w / (b - a)
    alpha_c = w / (c - b)
    d = tv.shape[0]
    n = d * (bins + 1)
    offset = 1 + (bins + 1) * np.arange(d)[:, None]
    s0, s1, s2 = np.zeros(n), np.zeros(n), np.zeros(n)
    for t, al in ((a, alpha_a), (b, -(alpha_a + alpha_c)), (c, alpha_c)):
        # a ramp starting at t inside cell floor((t + top) / step) counts from the next edge
        idx = ((t + top) * (1.0 / step)).astype(np.int64)
        np.clip(idx, 0, bins - 1, out=idx)
        key = (idx + offset).ravel()
        at = al * t
        s0 += np.bincount(key, weights=al.ravel(), minlength=n)
        s1 += np.bincount(key, weights=at.ravel(), minlength=n)
        s2 += np.bincount(key, weights=(at * t).ravel(), minlength=n)
    s0, s1, s2 = (np.cumsum(x.reshape(d, bins + 1), axis=1) for x in (s0, s1, s2))
    u = np.linspace(-top, top, bins + 1)[None, :]
    return np.clip(u * u * s0 - 2.0 * u * s1 + s2, 0.0, 1.0)


def _directions(evals: np.ndarray, evecs: np.ndarray, p: np.ndarray, faces: np.ndarray,
                area: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """Axes to score as (eigenspace dimension, directions) pairs.

    One eigenvector per distinct eigenvalue. Two equal eigenvalues (a shape with a 3- or
    more-fold axis) leave the axes in their plane arbitrary: the plane's lowest non-zero
    surface harmonic fixes them instead (:func:`_plane_directions`). Three equal ones:
    evenly spread directions of space.
    """
    groups, k = [], 0
    tol = _EQUAL_EIGEN * max(float(evals.max()), 1e-300)
    while k < 3:
        j = k + 1
        while j < 3 and evals[j] - evals[k] <= tol:
            j += 1
        basis = evecs[:, k:j]
        if j - k == 1:
            groups.append((1, basis.T))
        elif j - k == 2:
            groups.append((2, _plane_directions(p, faces, area, basis)))
        else:
            groups.append((3, _hemisphere(_SPACE_DIRECTIONS)))
        k = j
    return groups


def _plane_directions(p: np.ndarray, faces: np.ndarray, area: np.ndarray,
                      basis: np.ndarray) -> np.ndarray:
    """Directions in a degenerate eigenplane that turn with the shape.

    With z the surface point's coordinate in the plane as a complex number, the moments
    M_k = ∫ z^k dA (exact per triangle: 2A k!/(k + 2)! times the complete homogeneous
    polynomial of its corners) vanish for k = 1, 2 here; the first k <= 8 with M_k not 0
    gives a phase ψ0 = arg(M_k)/k that rotates with the shape. A k-fold mirror-symmetric
    shape has its mirror normals at ψ0 + jπ/k (k even) or ψ0 + π/2 + jπ/k (k odd),
    j < k, and those k directions are scored. A plane with no such harmonic (a body of
    revolution, up to 8-fold) gets _PLANE_DIRECTIONS evenly spread ones.
    """
    xy = p @ basis
    z = xy[:, 0] + 1j * xy[:, 1]
    z0, z1, z2 = z[faces[:, 0]], z[faces[:, 1]], z[faces[:, 2]]
    scale = float(area @ np.abs(z0 + z1 + z2)) / (3.0 * float(area.sum()))
    # complete homogeneous polynomials by their recurrences: h_k(z1, z2) = z1 h_{k-1}(z1, z2)
    # + z2^k, and h_k(z0, z1, z2) = h_k(z1, z2) + z0 h_{k-1}(z0, z1, z2)
    h2, h3, z2k = np.ones_like(z0), np.ones_like(z0), np.ones_like(z0)
    total = float(area.sum())
    psi, k = None, 0
    for k in range(1, 9):
        z2k = z2k * z2
        h2 = h2 * z1 + z2k
        h3 = h2 + z0 * h3
        if k < 3:
            continue
        m = complex(area @ h3) * 2.0 * math.factorial(k) / math.factorial(k + 2)
        if abs(m) > 1e-6 * total * scale ** k:
            psi = np.angle(m) / k + (0.0 if k % 2 == 0 else 0.5 * np.pi)
            break
    if psi is None:
        phi = np.pi * np.arange(_PLANE_DIRECTIONS) / _PLANE_DIRECTIONS
    else:
        phi = psi + np.pi * np.arange(k) / k
    return (basis @ np.stack([np.cos(phi), np.sin(phi)])).T


def _hemisphere(n: int) -> np.ndarray:
    """``n`` Fibonacci directions on the upper hemisphere (mirror directions are redundant)."""
    i = np.arange(n) + 0.5
    z = 1.0 - i / n
    r = np.sqrt(1.0 - z * z)
    phi = np.pi * (1.0 + 5.0**0.5) * i
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


@register("axis_symmetry", direction="maximize", range=(0.0, 1.0), needs=("mesh",),
          outputs=("axis_symmetry", "axis_symmetry_mean"), default=True)
def axis_symmetry(mesh: trimesh.Trimesh) -> dict[str, float]:
    """Surface symmetry along the principal axes: after Bergen & Ross, on the exact surface.

    After Bergen & Ross (2013), who score symmetry from "the cumulative distribution of
    vertices across a chosen axis". Ours differs in three ways, so that the number belongs
    to the surface rather than to its tessellation: the whole surface is measured (its
    area measure, exactly: each triangle projects on a line to a triangular distribution,
    see :func:`surface_cdf`), not its vertices, whose density follows the mesher; the axes
    are the principal axes of the surface's covariance (exact second moments), not one
    chosen axis; and where eigenvalues are equal the principal axes are arbitrary, so
    other directions are scored: in a plane of two equal eigenvalues (any shape with a 3-
    or more-fold axis) the k directions fixed by its lowest surface harmonic, which are
    the mirror normals of a k-fold mirror-symmetric shape (:func:`_plane_directions`), and
    for three equal eigenvalues (a cube, a sphere, a regular tetrahedron) 48 directions
    spread over a hemisphere. Along each direction the
    CDF is compared with its mirror image (about the surface's centroid) by the
    1-Wasserstein distance W, which is at most 2·E|t|; the direction scores
    ``1 - W / (2 E|t|)``. ``axis_symmetry`` is the best direction (a shape with one mirror
    plane, like the heart, is symmetric along that plane's normal only, which is a
    principal axis), ``axis_symmetry_mean`` the mean over the three axes (each degenerate
    eigenspace contributing its directions' mean). A symmetric projection is necessary for
    a mirror plane, not sufficient (a centrally symmetric shape scores 1 on every axis).

    Invariance (tests/aesthetics/test_invariance.py), absolute: translation and scale
    1e-6; rotation and a permutation of faces or vertices 1e-6 except with three equal
    eigenvalues, 0.01 (the spread directions do not turn with the shape); tessellation
    (resolution 32, 64, 96 of a supershape; a mesh before and after a midpoint
    subdivision) 0.01. A 12-triangle box scores 1 in every pose.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The surface; its faces' areas weigh it (open or closed).

    Returns
    -------
    dict
        Both in [0, 1]; 1 when the distribution along an axis (every axis, for the mean)
        equals its mirror; lower for lopsided shapes. Higher is more symmetric.

    References
    ----------
    Bergen, S., Ross, B. J. (2013). Aesthetic 3D model evolution. GPEM 14(3), 339-367
    (symmetry from the cumulative distribution of vertices along a chosen axis).

    Examples
    --------
    >>> import trimesh
    >>> egg = trimesh.creation.icosphere(3)
    >>> egg.vertices[egg.vertices[:, 2] > 0, 2] *= 2.0
    >>> ball = trimesh.creation.icosphere(3)
    >>> axis_symmetry(egg)["axis_symmetry_mean"] < axis_symmetry(ball)["axis_symmetry_mean"]
    True
    """
    mesh = check_mesh(mesh)
    mf = facts(mesh)
    area = mf.area
    total = float(area.sum())
    if not total > 0:
        raise NotApplicable("the mesh has zero surface area")
    faces = np.asarray(mesh.faces, dtype=np.int64)
    centre = (area @ mf.centers) / total
    p = np.asarray(mesh.vertices, dtype=np.float64) - centre
    evals, evecs = np.linalg.eigh(_second_moment(p, faces, area, mf.centers - centre) / total)
    groups = _directions(evals, evecs, p, faces, area)
    dirs = np.concatenate([d for _, d in groups])
    tv = np.ascontiguousarray(dirs @ p.T)
    top = float(np.abs(tv).max())  # every vertex: an unused one only coarsens the grid
    if top == 0:
        raise NotApplicable("the mesh's faces all sit at one point")
    scores = _direction_scores(tv, faces, area, top)
    mean, k = 0.0, 0
    for dim, d in groups:  # a degenerate eigenspace counts as `dim` axes
        mean += dim * float(scores[k:k + len(d)].mean())
        k += len(d)
    return {"axis_symmetry": float(scores.max()), "axis_symmetry_mean": mean / 3.0}


def _second_moment(p: np.ndarray, faces: np.ndarray, area: np.ndarray,
                   centers: np.ndarray) -> np.ndarray:
    """∫ x xᵀ dA over the surface, exactly.

    A uniform triangle's is A/12 (Σ v_i v_iᵀ + s sᵀ) with s = Σ v_i = 3 × its centroid: the
    first sum gathers per vertex (its faces' areas), the second is 9 A c cᵀ.
    """
    wv = np.bincount(faces.ravel(), weights=np.repeat(area, 3), minlength=len(p))
    return ((p * wv[:, None]).T @ p + 9.0 * (centers * area[:, None]).T @ centers) / 12.0


def _direction_scores(tv: np.ndarray, faces: np.ndarray, area: np.ndarray,
                      top: float) -> np.ndarray:
    """``1 - W / (2 E|t|)`` of the surface projected on each direction (rows of ``tv``)."""
    f = surface_cdf(tv, faces, area, top)
    bins = f.shape[1] - 1
    du = 2.0 * top / bins
    gap = np.abs(f + f[:, ::-1] - 1.0)  # |F(u) - (1 - F(-u))|
    w = du * (gap.sum(axis=1) - 0.5 * (gap[:, 0] + gap[:, -1]))
    half = bins // 2
    below = f[:, : half + 1]
    above = 1.0 - f[:, half:]
    e_abs = du * (below.sum(axis=1) - 0.5 * (below[:, 0] + below[:, -1])
                  + above.sum(axis=1) - 0.5 * (above[:, 0] + above[:, -1]))
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(e_abs > 1e-12 * top, 1.0 - w / (2.0 * e_abs), 1.0)
    return np.clip(out, 0.0, 1.0)


def _factor_symmetry(m: float, n1: float, n2: float, n3: float, a: float, b: float) -> float:
    if m == 0:
        return 1.0  # r is constant: a circle
    lr, ls = log_radius(np.array([0.0, np.pi / m]), m, n1, n2, n3, a, b)
    if not (np.isfinite(lr) and np.isfinite(ls)):
        raise NotApplicable(f"the radius at θ = 0 or π/m is not finite (m={m:g}, n1={n1:g}, "
                            f"n2={n2:g}, n3={n3:g})")
    return float(np.exp(-abs(lr - ls)))


@register("formula_symmetry", direction="maximize", range=(0.0, 1.0), needs=("genome",),
          outputs=("formula_symmetry", "formula_symmetry_r1", "formula_symmetry_r2"),
          default=True)
def formula_symmetry(genome: Mapping[str, float]) -> dict[str, float]:
    """Paper 000's formula symmetry: the radius R at θ = 0 against S at θ = π/m.

    Our reading of paper 000 §3.2 ("R is obtained at 0 degrees and S is obtained at π/m"):
    for each superformula factor r_i with symmetry number m_i, R = r_i(0) lies on a
    symmetry axis of the m_i-fold curve and S = r_i(π/m_i) half-way to the next one
    (m θ / 4 = π/4, where the cosine and sine terms are equal). The factor scores
    ``min(R, S) / max(R, S)``, computed in log space, which is 1 when the curve is as far
    out between its lobes as on them (a circle-like, evenly balanced outline) and tends to 0
    for spiky stars; m = 0 (a circle) scores 1. ``formula_symmetry`` is the mean of the two
    factors ``formula_symmetry_r1`` (m1, n11-n13) and ``formula_symmetry_r2`` (m2, n21-n23).
    The extracted paper does not give the formula itself; this is our reading.

    Returns
    -------
    dict
        Three values in (0, 1]; higher is more symmetric (the paper maximises it).

    References
    ----------
    Paper 000 (Gielis superformula shapes through evolution, 3D printing), §3.2.

    Examples
    --------
    >>> ball = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
    >>> star = dict(m1=6, n11=5, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10)
    >>> formula_symmetry(star)["formula_symmetry"] < formula_symmetry(ball)["formula_symmetry"]
    True
    """
    out = {}
    for i in (1, 2):
        args = [gene(genome, f"m{i}"), gene(genome, f"n{i}1"), gene(genome, f"n{i}2"),
                gene(genome, f"n{i}3"), gene(genome, f"a{i}", 1.0), gene(genome, f"b{i}", 1.0)]
        if args[1] == 0:
            raise NotApplicable(f"n{i}1=0 makes the superformula undefined")
        out[f"formula_symmetry_r{i}"] = _factor_symmetry(*args)
    out = {"formula_symmetry": 0.5 * (out["formula_symmetry_r1"] + out["formula_symmetry_r2"]),
           **out}
    return out
