"""How far a candidate has drifted from a user's original object (``gielis fit``).

A run seeded from a fitted object (``gielis evolve --seed-from``) carries the object's radii
along a grid of directions in the fitted frame (:attr:`gielis.evolve.fit.Fit.reference`).
A supershape's radius along any direction is known in closed form
(:func:`gielis.shapes.radial.supershape_radii`), so the distance needs the genome only: no
mesh, no rendering, a millisecond a candidate.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy.spatial import cKDTree

from gielis.shapes.donut import DONUT_GENES, Donut
from gielis.shapes.errors import GielisError
from gielis.shapes.radial import direction_grid, supershape_radii
from gielis.shapes.supershape import GENES

from .registry import NotApplicable, register

__all__ = ["distance_to_original", "radial_distance", "points_distance", "NEAR_DISTANCE"]

#: Default bound of ``near_original``: radii within 10 % RMS of the original's.
NEAR_DISTANCE = 0.10


def radial_distance(genome: Mapping[str, float], radii: np.ndarray) -> float:
    """Relative RMS radius difference between a supershape and sampled radii, at the best scale.

    Parameters
    ----------
    genome : mapping
        The eight supershape genes.
    radii : ndarray (T, S)
        Radii along the directions of ``direction_grid(T, S)`` (0 where unknown).

    Returns
    -------
    float
        ``sqrt(Σ w (k ρ - r)² / Σ w r²)`` over the directions, weighted by solid angle,
        with the scale ``k`` that minimises it: 0 for the same shape at any size, about
        the relative radius error otherwise. ``inf`` for a genome without finite radii.
    """
    radii = np.asarray(radii, dtype=np.float64)
    theta, psi, w = direction_grid(*radii.shape)
    rho = supershape_radii([float(genome[g]) for g in GENES], theta, psi)[0]
    ok = (radii > 0) & np.isfinite(rho)
    if not ok.any():
        return float("inf")
    wr, wo = w * ok, np.where(ok, rho, 0.0)
    den = float(np.sum(wr * wo * wo))
    k = float(np.sum(wr * wo * radii)) / den if den > 0 else 0.0
    err = np.sum(wr * (k * wo - radii) ** 2) / np.sum(wr * radii ** 2)
    return float(np.sqrt(err))


def points_distance(genome: Mapping[str, float], points: np.ndarray) -> float:
    """Symmetric Chamfer distance between a donut's grid points and reference points.

    Both point sets are centred on their mean and scaled to unit RMS radius first, so the
    distance compares shapes (0: the same shape at any size and place).

    Parameters
    ----------
    genome : mapping
        The donut's 13 genes.
    points : ndarray (N, 3)
        The original's surface samples, normalised the same way.

    Returns
    -------
    float
        Mean of the mean nearest-point distances both ways, in RMS radii; ``inf`` for a
        genome that cannot be meshed.
    """
    try:
        pts = Donut.from_dict({g: genome[g] for g in DONUT_GENES}).vertices()
    except GielisError:
        return float("inf")
    rel = pts - pts.mean(axis=0)
    rel /= np.sqrt(np.mean(np.einsum("ij,ij->i", rel, rel)))
    ref = np.asarray(points, dtype=np.float64)
    return float(0.5 * (cKDTree(ref).query(rel)[0].mean() + cKDTree(rel).query(ref)[0].mean()))


@register("distance_to_original", direction="minimize", range=(0.0, np.inf),
          needs=("genome",), outputs=("distance_to_original", "near_original"),
          output_directions={"near_original": "maximize"})
def distance_to_original(genome: Mapping[str, float], *, reference: Mapping | None = None,
                         max_distance: float = NEAR_DISTANCE) -> dict[str, float]:
    """Distance of a supershape from the user's original object, and whether it is near.

    Parameters
    ----------
    genome : mapping
        The eight supershape genes.
    reference : mapping
        The original, as :class:`gielis.evolve.fit.Fit` stores it: a supershape fit's
        radii (``{"kind": "radial", "radii": [[...], ...]}``, compared by
        :func:`radial_distance`) or a donut fit's surface samples (``{"kind": "points",
        "points": [...]}``, compared by :func:`points_distance`).
    max_distance : float
        The bound of ``near_original``.

    Returns
    -------
    dict
        ``distance_to_original``: :func:`radial_distance` to the original's radii, in
        [0, inf), lower is closer (0: the same shape at some size); ``near_original``:
        1.0 when it is at most ``max_distance``, else 0.0 (a constraint:
        ``require=("near_original",)``).

    Raises
    ------
    NotApplicable
        Without a reference, or for a genome of another kind than the original's fit.

    References
    ----------
    The user's object is fitted by :func:`gielis.evolve.fit.fit_mesh`; a supershape's radius
    along any direction follows from the spherical product of Gielis (2003, *Am. J. Bot.*
    90(3)) as paper 001 eq. 2-4 write it.

    Examples
    --------
    >>> ref = {"kind": "radial", "radii": np.ones((24, 12)).tolist()}      # a sphere
    >>> sphere = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
    >>> cube = dict(m1=4, n11=10, n12=10, n13=10, m2=4, n21=10, n22=10, n23=10)
    >>> d0 = distance_to_original(sphere, reference=ref)["distance_to_original"]
    >>> d1 = distance_to_original(cube, reference=ref)["distance_to_original"]
    >>> d0 < 1e-9 < d1
    True
    """
    kind = (reference or {}).get("kind")
    if kind not in ("radial", "points"):
        raise NotApplicable("no original to compare with (a fit's reference)")
    need = GENES if kind == "radial" else DONUT_GENES
    if any(g not in genome for g in need):
        what = "supershape" if kind == "radial" else "donut"
        raise NotApplicable(f"the genome is not a {what}'s, as the original's fit is")
    if not max_distance > 0:
        raise ValueError(f"max_distance={max_distance!r} must be positive")
    if kind == "radial":
        d = radial_distance(genome, np.asarray(reference["radii"], dtype=np.float64))
    else:
        d = points_distance(genome, np.asarray(reference["points"], dtype=np.float64))
    return {"distance_to_original": d, "near_original": float(d <= max_distance)}
