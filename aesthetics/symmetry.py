"""Mesh- and formula-based symmetry: ``axis_symmetry`` and ``formula_symmetry``.

The view-based ``mirror_symmetry`` lives in :mod:`aesthetics.mirror`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import trimesh
from gielis.shapes.superformula import log_superformula as log_radius

from ._checks import check_mesh, gene
from .meshfacts import facts
from .registry import NotApplicable, register

__all__ = ["axis_symmetry", "formula_symmetry", "mirror_distance", "AXIS_BINS"]


#: Bins of the cumulative distributions axis_symmetry compares (symmetric about 0).
AXIS_BINS = 1024


def mirror_distance(t: np.ndarray, w: np.ndarray, bins: int | None = None) -> float:
    """1-Wasserstein distance between a weighted 1-D distribution and its mirror (t -> -t).

    ``∫|F(u) - G(u)| du`` with F the weighted CDF of ``t`` and G(u) = 1 - F(-u) the CDF of
    ``-t``: exact over the merged sorted support when ``bins`` is None, else on ``bins``
    equal bins symmetric about 0 (one weighted bincount; a mirror-symmetric sample set
    still gives exactly 0, and the error is at most one bin width).
    """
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


@register("axis_symmetry", direction="maximize", range=(0.0, 1.0), needs=("mesh",),
          outputs=("axis_symmetry", "axis_symmetry_mean"), default=True)
def axis_symmetry(mesh: trimesh.Trimesh) -> dict[str, float]:
    """Symmetry of the surface's distribution along its principal axes (Bergen & Ross 2013).

    The surface is sampled by its face centroids weighted by face area (the limit of
    area-weighted random samples, without the noise), centred on the area-weighted mean and
    projected on each principal axis of the area-weighted covariance. Along each axis the
    cumulative distribution is compared with its mirror image by the 1-Wasserstein distance
    W (on 1024 bins), which is at most 2·E|t|; the axis scores ``1 - W / (2 E|t|)``.
    ``axis_symmetry`` is the best of the three axes (a shape with one mirror plane, like
    the heart, is symmetric along that plane's normal only, which is a principal axis), and
    ``axis_symmetry_mean`` the mean over the three. A symmetric projection is necessary for
    a mirror plane, not sufficient (a centrally symmetric shape scores 1 on every axis).
    Invariant to rotation, translation and scale.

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
    w = mf.area
    if not w.sum() > 0:
        raise NotApplicable("the mesh has zero surface area")
    c = mf.centers
    p = c - (w @ c) / w.sum()
    cov = (p * w[:, None]).T @ p / w.sum()
    _, axes = np.linalg.eigh(cov)
    t = p @ axes
    scores = []
    for k in range(3):
        spread = 2.0 * float(w @ np.abs(t[:, k])) / w.sum()
        if spread <= 1e-12 * max(1.0, float(np.abs(p).max())):
            scores.append(1.0)  # flat along this axis: trivially symmetric
            continue
        scores.append(1.0 - mirror_distance(t[:, k], w, AXIS_BINS) / spread)
    scores = np.clip(scores, 0.0, 1.0)
    return {"axis_symmetry": float(scores.max()), "axis_symmetry_mean": float(scores.mean())}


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
