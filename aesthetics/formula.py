"""The papers' formula-based fitness: paper 000 eq. 2-4, paper 001 eq. 5, radius differential.

V̄ is read as the enclosed volume of the mesh passed in and σx, σy, σz as the (population)
standard deviations of its vertex coordinates, both in the genome's own units (no
rescaling). gielis meshes a Supershape on a 64 x 64 grid by default (8064 triangles); at
that resolution the volume is within a fraction of a percent of the grid limit, and the
score is for that mesh. The papers' extra penalty for "too big" shapes names no bound and
is left out.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import trimesh
from gielis.shapes.superformula import log_superformula as log_radius

from ._checks import check_mesh, gene
from .meshfacts import facts
from .registry import NotApplicable, register

#: Grid the formula measures sample: the default mesh resolution, U = V = 64.
GRID = 64

__all__ = ["paper_fitness", "paper_fitness_power", "radius_differential", "faces"]

#: The constant of paper 000 eq. 2 / paper 001 eq. 5.
VOLUME_CONSTANT = 200000.0


def _dividend(mesh: trimesh.Trimesh) -> float:
    mesh = check_mesh(mesh)
    mf = facts(mesh)
    if not mf.watertight:
        raise NotApplicable("the mesh is not watertight: its enclosed volume V̄ is undefined")
    vol = mf.volume
    v = np.asarray(mesh.vertices, dtype=np.float64)
    d = v - v.mean(axis=0)
    sd = np.sqrt(np.einsum("ij,ij->j", d, d) / len(v))  # np.std(v, axis=0), 1.5x faster
    return (VOLUME_CONSTANT - vol) + float(sd.sum())


@register("paper_fitness", direction="maximize", range=(-np.inf, np.inf),
          needs=("mesh", "genome"), default=True)
def paper_fitness(mesh: trimesh.Trimesh, genome: Mapping[str, float]) -> float:
    """The papers' single-objective fitness, linear form.

    F = ((200000 - V̄) + σx + σy + σz) / (m1 + m2 + 1) (paper 000 eq. 2; paper 001 eq. 5
    without its |n22 - n23| term), V̄ the enclosed volume of ``mesh`` and σ the standard
    deviations of its vertex coordinates (module docstring). Higher is fitter: the (1+100)
    EP of the papers keeps the highest. Small m1 + m2 dominate it.

    Returns
    -------
    float
        Unbounded; ≈ 200000 / (m1 + m2 + 1) for shapes of unit size.

    References
    ----------
    Paper 000 eq. (2); paper 001 eq. (5).

    Examples
    --------
    >>> import trimesh
    >>> ball = trimesh.creation.icosphere(3)
    >>> g = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
    >>> paper_fitness(ball, g) > paper_fitness(ball, {**g, "m1": 4, "m2": 4})
    True
    """
    return _dividend(mesh) / (gene(genome, "m1") + gene(genome, "m2") + 1.0)


@register("paper_fitness_power", direction="maximize", range=(-np.inf, np.inf),
          needs=("mesh", "genome"),
          outputs=("paper_fitness_power_log10", "paper_fitness_factor"))
def paper_fitness_power(mesh: trimesh.Trimesh, genome: Mapping[str, float]) -> dict[str, float]:
    """The papers' fitness with the |n22 - n23| term, in both readings of the text.

    The extracted text reads the term two ways: paper 000 eq. 3 "the dividend is then power
    to the difference of n22 and n23", paper 001 eq. 5 typesets a factor
    √((n22 - n23)²) yet calls it "the power". With D = (200000 - V̄) + σx + σy + σz:

    - ``paper_fitness_power_log10`` = log10(D^|n22 - n23| / (m1 + m2 + 1))
      = |n22 - n23|·log10 D - log10(m1 + m2 + 1): the power reading, reported as its
      base-10 logarithm because D^|Δn| overflows float64 for |Δn| > ~60. NaN (not
      applicable) when D <= 0.
    - ``paper_fitness_factor`` = D·|n22 - n23| / (m1 + m2 + 1): the factor reading.

    Returns
    -------
    dict
        Both higher-is-fitter and unbounded; the factor is 0 and the log10 power -inf when
        n22 = n23.

    References
    ----------
    Paper 000 eq. (3); paper 001 eq. (5).

    Examples
    --------
    >>> import trimesh
    >>> ball = trimesh.creation.icosphere(3)
    >>> g = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5)
    >>> f = paper_fitness_power(ball, g)
    >>> f["paper_fitness_factor"] > paper_fitness(ball, g)
    True
    """
    d = _dividend(mesh)
    k = abs(gene(genome, "n22") - gene(genome, "n23"))
    den = gene(genome, "m1") + gene(genome, "m2") + 1.0
    if d <= 0:
        raise NotApplicable(f"the dividend (200000 - V̄) + Σσ = {d:.4g} is not positive: "
                            "its power is undefined")
    with np.errstate(divide="ignore"):
        log_power = k * np.log10(d) - np.log10(den) if k > 0 else -np.inf
    return {"paper_fitness_power_log10": float(log_power),
            "paper_fitness_factor": d * k / den}


@register("radius_differential", direction="maximize", range=(1.0, np.inf),
          needs=("genome",), default=True)
def radius_differential(genome: Mapping[str, float], *, resolution: int = GRID) -> float:
    """Paper 000's radius differential: largest over smallest radius on the sampled grid.

    The vertex radii of the spherical product on gielis's ``resolution`` x ``resolution``
    grid (U longitudes, V + 1 latitudes, poles included): |p| = r2(φ)·√(r1(θ)² cos² φ +
    sin² φ), computed in log space; not applicable to a donut genome (genes ``t``, ``c``).
    1 for a sphere; larger for shapes with "many different
    radii", which the paper's users rated up alongside symmetry (read as maximize).

    Returns
    -------
    float
        ``>= 1``; inf when a radius is zero or non-finite (the grid is degenerate).

    References
    ----------
    Paper 000 §3.2 (Experiment 2's second objective).

    Examples
    --------
    >>> ball = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
    >>> radius_differential(ball)
    1.0
    """
    if int(resolution) < 3:
        raise ValueError(f"resolution={resolution} is out of range: must be >= 3")
    if genome is not None and any(k in genome for k in ("t", "c")):
        raise NotApplicable("a donut genome (t, c): radius_differential reads the spherical "
                            "product's radii")
    u = v = int(resolution)
    theta = -np.pi + 2.0 * np.pi * np.arange(u) / u
    phi = -np.pi / 2 + np.pi * np.arange(v + 1) / v
    lr = []
    for i, ang in ((1, theta), (2, phi)):
        n1 = gene(genome, f"n{i}1")
        if n1 == 0:
            raise NotApplicable(f"n{i}1=0 makes the superformula undefined")
        lr.append(log_radius(ang, gene(genome, f"m{i}"), n1, gene(genome, f"n{i}2"),
                             gene(genome, f"n{i}3"), gene(genome, f"a{i}", 1.0),
                             gene(genome, f"b{i}", 1.0)))
    lr1, lr2 = lr
    if not (np.all(np.isfinite(lr1)) and np.all(np.isfinite(lr2))):
        return float("inf")
    c2, s2 = np.cos(phi) ** 2, np.sin(phi) ** 2
    with np.errstate(divide="ignore"):
        # log sqrt(r1² c² + s²), vectorized over the grid
        lq = 0.5 * np.logaddexp(2 * lr1[None, :] + np.log(c2)[:, None], np.log(s2)[:, None])
    lp = lr2[:, None] + lq
    lp = lp[np.isfinite(lp)]
    spread = float(lp.max() - lp.min())
    if spread < 1e-12:  # a sphere, up to rounding of cos² + sin²
        return 1.0
    return float(np.exp(spread)) if spread < 700 else float("inf")


@register("faces", direction="maximize", range=(0.0, np.inf), needs=("genome",))
def faces(genome: Mapping[str, float]) -> float:
    """Paper 000's second objective for the donut: the number of faces, U + V (eq. 4).

    Read from the genome's ``U`` and ``V`` (the donut's grid); not applicable to genomes
    without them. The paper's raters preferred more faces: maximize.

    Returns
    -------
    float
        ``>= 0``.

    References
    ----------
    Paper 000 eq. (4), Experiment 3.

    Examples
    --------
    >>> faces({"U": 64, "V": 32}) > faces({"U": 16, "V": 8})
    True
    """
    u, v = gene(genome, "U"), gene(genome, "V")
    if u < 0 or v < 0:
        raise ValueError(f"U={u:g} and V={v:g} must be >= 0")
    return u + v
