"""The papers' formula-based fitness by equation, and paper 000's radius differential.

The equations, named for the paper and equation they compute (D is the dividend
``(200000 - V̄) + σx + σy + σz``, V̄ the enclosed volume, σ the standard deviations of the
vertex coordinates):

- :func:`fitness_eq2_p000`: paper 000 eq. 2, ``D / (m1 + m2 + 1)`` (no |n22 − n23| term).
- :func:`fitness_eq5_p001`: paper 001 eq. 5 as printed, ``D / (m1 + m2 + 1) · √((n22 −
  n23)²)``: the |n22 − n23| factor.
- :func:`fitness_eq3_p000_log10`: paper 000 eq. 3, the power reading, ``D^|n22 − n23| /
  (m1 + m2 + 1)``, as its base-10 logarithm so it cannot overflow.

Each takes ``units``: ``"genome"`` (default; the shape in its own units, as the papers'
text reads: there V̄ of a unit-size shape is ≤ ~500 against 200000, so it moves F by at
most 0.25 %) or ``"print"`` (the shape scaled so its largest extent is ``print_size_mm``,
V̄ in mm³ and σ in mm: at 60 mm a full box holds 216000 mm³, so the term then bounds the
bulk of the printed shape, the papers' "penalty ... if the dimension of the objects were
too big"). The registry offers the print reading as its own measures (``*_print``), so
either can be an objective.

V̄ and σ come from the formula, not from the render mesh, when the genome is a
supershape's (``grid="formula"``, the default): σ is that of the vertices of a U x V grid
chosen by :func:`gielis.shapes.sampling.resolution_for` (``"measure"``), computed from
the two factors' 1-D samples (the grid's vertex set is a product, so no mesh is built), and
V̄ = ⅓∫r1(θ)² dθ · ∫r2(φ)³ cos φ dφ by the trapezoid rule on the same samples. A donut
genome, or ``grid="mesh"``, reads them from the mesh passed in. The papers' extra
penalty for "too big" shapes names no bound and is left out.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache

import numpy as np
import trimesh

from gielis.shapes.printsize import PRINT_SIZE_MM
from gielis.shapes.sampling import resolution_for as _resolution_for
from gielis.shapes.superformula import log_superformula as log_radius
from gielis.shapes.supershape import GENES, Supershape

from ._checks import check_mesh, gene
from .meshfacts import facts
from .registry import NotApplicable, register

__all__ = ["fitness_eq2_p000", "fitness_eq5_p001", "fitness_eq3_p000_log10",
           "paper_fitness", "paper_fitness_power", "radius_differential", "faces",
           "VOLUME_CONSTANT", "UNITS"]

#: The constant of paper 000 eq. 2 / paper 001 eq. 5.
VOLUME_CONSTANT = 200000.0
#: The readings of the volume term: the genome's own units, or mm at a print size.
UNITS = ("genome", "print")

_DIV_DOC = """Parameters
    ----------
    mesh : trimesh.Trimesh
        The shape; read only for a donut genome or ``grid="mesh"`` (module docstring).
    genome : mapping
        The genes (m1, m2, and for a supershape all eight).
    units : {"genome", "print"}
        The reading of V̄ and σ: the genome's units (default) or mm at ``print_size_mm``.
    print_size_mm : float
        Largest extent of the print for ``units="print"`` (default 60).
    grid : {"formula", "mesh"}
        Where V̄ and σ come from for a supershape genome (default the formula's fine grid).\
"""


def _is_supershape(genome: Mapping) -> bool:
    return all(g in genome for g in GENES) and not any(k in genome for k in ("t", "c", "U"))


@lru_cache(maxsize=256)
def _formula_facts(genes: tuple[float, ...]) -> tuple[float, np.ndarray, float]:
    """(V̄, σ per axis, largest extent) of a supershape from its factors' 1-D samples."""
    shape = Supershape(*genes)
    u, v = _resolution_for(shape, "measure")
    lr1, lr2 = shape.log_radii((u, v))
    if not (np.all(np.isfinite(lr1)) and np.all(np.isfinite(lr2))):
        raise NotApplicable("a radius is zero or infinite on the formula's fine grid")
    if lr1.max() + lr2.max() > 230:  # r^3 of the volume integral would overflow
        raise NotApplicable("radii too large for the volume integral")
    r1, r2 = np.exp(lr1), np.exp(lr2)
    theta = -np.pi + 2.0 * np.pi * np.arange(u) / u
    phi = -np.pi / 2 + np.pi * np.arange(v + 1) / v
    vol = (r1 ** 2).mean() * 2.0 * np.pi * np.trapezoid(r2 ** 3 * np.cos(phi), phi) / 3.0
    # The grid's vertices: rings j = 1..V-1 (x = a_i b_j, y = c_i b_j, z = r2_j sin φ_j)
    # and two poles (0, 0, ∓r2); every sum over them factors into 1-D sums.
    a, c = r1 * np.cos(theta), r1 * np.sin(theta)
    b, z = (r2 * np.cos(phi))[1:-1], (r2 * np.sin(phi))
    zi, zp = z[1:-1], np.array([z[0], z[-1]])
    n = u * (v - 1) + 2
    sd = []
    for s1, s2 in ((a.sum() * b.sum(), (a ** 2).sum() * (b ** 2).sum()),
                   (c.sum() * b.sum(), (c ** 2).sum() * (b ** 2).sum()),
                   (u * zi.sum() + zp.sum(), u * (zi ** 2).sum() + (zp ** 2).sum())):
        mean = s1 / n
        sd.append(np.sqrt(max(s2 / n - mean ** 2, 0.0)))
    ext = []
    for p, q in ((a, b), (c, b)):  # a product's extremes are among its factors' extremes
        corners = np.outer([p.min(), p.max()], [q.min(), q.max(), 0.0])
        ext.append(np.ptp(corners))
    ext.append(np.ptp(z))
    return float(vol), np.array(sd), float(max(ext))


def _mesh_facts(mesh: trimesh.Trimesh) -> tuple[float, np.ndarray, float]:
    mesh = check_mesh(mesh)
    mf = facts(mesh)
    if not mf.watertight:
        raise NotApplicable("the mesh is not watertight: its enclosed volume V̄ is undefined")
    v = np.asarray(mesh.vertices, dtype=np.float64)
    d = v - v.mean(axis=0)
    sd = np.sqrt(np.einsum("ij,ij->j", d, d) / len(v))  # np.std(v, axis=0), faster
    return float(mf.volume), sd, float(np.ptp(v, axis=0).max())


def dividend(mesh: trimesh.Trimesh | None, genome: Mapping[str, float] | None, *,
             units: str = "genome", print_size_mm: float = PRINT_SIZE_MM,
             grid: str = "formula", scale: float = 1.0) -> float:
    """D = (200000 - V̄) + σx + σy + σz, the papers' dividend (module docstring).

    Parameters
    ----------
    mesh, genome
        As for :func:`fitness_eq2_p000`.
    units, print_size_mm, grid
        As for :func:`fitness_eq2_p000`.
    scale : float
        With ``units="genome"``: the coordinates times ``scale`` before V̄ and σ are taken
        (V̄ · scale³, σ · scale), a fixed unit between the genome's and the print's
        (paper 001's unit-scale reading, ``gielis experiment unit-scale``).

    Returns
    -------
    float
        Unbounded; ≈ 200000 for a unit-size shape in genome units.
    """
    if units not in UNITS:
        raise ValueError(f"units={units!r} is not one of {UNITS}")
    if grid not in ("formula", "mesh"):
        raise ValueError(f"grid={grid!r} is not 'formula' or 'mesh'")
    if not print_size_mm > 0:
        raise ValueError(f"print_size_mm={print_size_mm!r} must be > 0")
    if grid == "formula" and genome is not None and _is_supershape(genome):
        genes = tuple(gene(genome, g) for g in GENES) + tuple(
            gene(genome, k, 1.0) for k in ("a1", "b1", "a2", "b2"))
        if genes[1] == 0 or genes[5] == 0:
            raise NotApplicable("n11 or n21 = 0 makes the superformula undefined")
        vol, sd, extent = _formula_facts(genes)
    else:
        vol, sd, extent = _mesh_facts(mesh)
    if not scale > 0:
        raise ValueError(f"scale={scale!r} must be > 0")
    if units == "genome" and scale != 1.0:
        vol, sd = vol * scale ** 3, sd * scale
    if units == "print":
        if not extent > 0:
            raise NotApplicable("the shape has no extent to scale to a print size")
        s = print_size_mm / extent
        vol, sd = vol * s ** 3, sd * s
    return (VOLUME_CONSTANT - vol) + float(sd.sum())


def _den(genome) -> float:
    return gene(genome, "m1") + gene(genome, "m2") + 1.0


def _dn(genome) -> float:
    return abs(gene(genome, "n22") - gene(genome, "n23"))


def fitness_eq2_p000(mesh: trimesh.Trimesh | None, genome: Mapping[str, float], *,
                     units: str = "genome", print_size_mm: float = PRINT_SIZE_MM,
                     grid: str = "formula") -> float:
    """Paper 000 eq. 2: F = ((200000 - V̄) + σx + σy + σz) / (m1 + m2 + 1).

    Paper 000 §3.1 (eq. 2): "it was intended to find the spread of point x, y, and z over
    the symmetry number of any given object ... both the values of m1 and m2 are added
    together with a constant of 1". No |n22 − n23| term (that is eq. 3, and paper 001's
    eq. 5). V̄ and σ as in the module docstring; higher is fitter (the (1+100) EP keeps
    the highest); small m1 + m2 dominate it.
    {params}

    Returns
    -------
    float
        Unbounded; ≈ 200000 / (m1 + m2 + 1) for a unit-size shape in genome units.

    References
    ----------
    Paper 000 eq. (2), Experiment 1.

    Examples
    --------
    >>> g = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
    >>> fitness_eq2_p000(None, g) > fitness_eq2_p000(None, {{**g, "m1": 4, "m2": 4}})
    True
    """
    return dividend(mesh, genome, units=units, print_size_mm=print_size_mm,
                    grid=grid) / _den(genome)


def fitness_eq5_p001(mesh: trimesh.Trimesh | None, genome: Mapping[str, float], *,
                     units: str = "genome", print_size_mm: float = PRINT_SIZE_MM,
                     grid: str = "formula") -> float:
    """Paper 001 eq. 5 as printed: F = ((200000 - V̄) + Σσ) / (m1 + m2 + 1) · |n22 - n23|.

    Paper 001 typesets eq. 5 as the fraction times √((n22 − n23)²), a factor, while its
    text calls the term a power: "Another penalty are in pose by using the power to the
    difference of n2,2 and n2,3 ... with this penalty, thin layers or structure to the 3D
    objects can be avoided". This is the equation as printed; the power reading is
    :func:`fitness_eq3_p000_log10`. 0 when n22 = n23. Higher is fitter.
    {params}

    Returns
    -------
    float
        Unbounded, ``>= 0`` while V̄ < 200000.

    References
    ----------
    Paper 001 eq. (5), the evolutionary programming of its Tables I-V.

    Examples
    --------
    >>> g = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5)
    >>> fitness_eq5_p001(None, g) > fitness_eq5_p001(None, {{**g, "n23": 5.0}})
    True
    """
    return dividend(mesh, genome, units=units, print_size_mm=print_size_mm,
                    grid=grid) * _dn(genome) / _den(genome)


def fitness_eq3_p000_log10(mesh: trimesh.Trimesh | None, genome: Mapping[str, float], *,
                           units: str = "genome", print_size_mm: float = PRINT_SIZE_MM,
                           grid: str = "formula") -> float:
    """Paper 000 eq. 3, the power reading, as log10(D^|n22 - n23| / (m1 + m2 + 1)).

    Paper 000 §3.1: "In equation (3), a similar fitness function is used but the dividend
    is then power to the difference of n22 and n23". Reported as
    ``|n22 - n23|·log10 D - log10(m1 + m2 + 1)`` because D^|Δn| overflows float64 for
    |Δn| > ~60; the logarithm ranks genomes as the power does. Not applicable when D <= 0
    (possible with ``units="print"``); -inf when n22 = n23. Higher is fitter.
    {params}

    Returns
    -------
    float
        Unbounded; ``-inf`` when n22 = n23.

    References
    ----------
    Paper 000 eq. (3), Experiment 1.

    Examples
    --------
    >>> g = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5)
    >>> fitness_eq3_p000_log10(None, g) > 60  # D ≈ 2e5 to the 12.6th power
    True
    """
    d = dividend(mesh, genome, units=units, print_size_mm=print_size_mm, grid=grid)
    if d <= 0:
        raise NotApplicable(f"the dividend (200000 - V̄) + Σσ = {d:.4g} is not positive: "
                            "its power is undefined")
    k = _dn(genome)
    if k == 0:
        return float("-inf")
    return float(k * np.log10(d) - np.log10(_den(genome)))


for _f in (fitness_eq2_p000, fitness_eq5_p001, fitness_eq3_p000_log10):
    _f.__doc__ = _f.__doc__.format(params=_DIV_DOC)

_FITNESS = dict(direction="maximize", range=(-np.inf, np.inf), needs=("mesh", "genome"))
register("fitness_eq2_p000", default=True, **_FITNESS)(fitness_eq2_p000)
register("fitness_eq5_p001", default=True, **_FITNESS)(fitness_eq5_p001)
register("fitness_eq3_p000_log10", **_FITNESS)(fitness_eq3_p000_log10)


def _print_variant(func):
    def variant(mesh, genome, *, print_size_mm: float = PRINT_SIZE_MM,
                grid: str = "formula") -> float:
        return func(mesh, genome, units="print", print_size_mm=print_size_mm, grid=grid)

    variant.__name__ = f"{func.__name__}_print"
    variant.__doc__ = (
        f"{func.__name__} with V̄ in mm³ and σ in mm: the shape scaled so its largest "
        f"extent is print_size_mm (default 60).\n\n    The print reading of the volume "
        f"term (module docstring of gielis.aesthetics.formula): it bounds the printed "
        f"shape's bulk. Same direction and source as {func.__name__}.\n\n"
        f"    Parameters\n    ----------\n    mesh, genome, print_size_mm, grid\n"
        f"        As for {func.__name__}.\n\n    Returns\n    -------\n    float\n"
        f"        As for {func.__name__}, at the print size.\n\n"
        f"    References\n    ----------\n    As for {func.__name__}.\n\n"
        f"    Examples\n    --------\n    >>> g = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11,"
        f" n21=12.8, n22=4.9, n23=17.5)\n"
        f"    >>> {func.__name__}_print(None, g) < {func.__name__}(None, g)\n    True\n")
    return variant


for _f in (fitness_eq2_p000, fitness_eq5_p001, fitness_eq3_p000_log10):
    register(f"{_f.__name__}_print", **_FITNESS)(_print_variant(_f))


@register("paper_fitness", direction="maximize", range=(-np.inf, np.inf),
          needs=("mesh", "genome"))
def paper_fitness(mesh: trimesh.Trimesh | None, genome: Mapping[str, float],
                  **options) -> float:
    """Alias of :func:`fitness_eq2_p000` (paper 000 eq. 2), kept for stored runs.

    Earlier versions documented it as "paper 000 eq. 2 / paper 001 eq. 5, linear
    reading"; its value has always been eq. 2, without the |n22 − n23| term. New code
    should name ``fitness_eq2_p000``.

    Parameters
    ----------
    mesh, genome, **options
        As for :func:`fitness_eq2_p000`.

    Returns
    -------
    float
        ``fitness_eq2_p000(mesh, genome, **options)``.

    References
    ----------
    Paper 000 eq. (2).

    Examples
    --------
    >>> g = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5)
    >>> paper_fitness(None, g) == fitness_eq2_p000(None, g)
    True
    """
    return fitness_eq2_p000(mesh, genome, **options)


@register("paper_fitness_power", direction="maximize", range=(-np.inf, np.inf),
          needs=("mesh", "genome"),
          outputs=("paper_fitness_power_log10", "paper_fitness_factor"))
def paper_fitness_power(mesh: trimesh.Trimesh | None, genome: Mapping[str, float],
                        **options) -> dict[str, float]:
    """Aliases kept for stored runs: ``_log10`` is paper 000 eq. 3, ``_factor`` paper 001 eq. 5.

    ``paper_fitness_power_log10`` = :func:`fitness_eq3_p000_log10` (the power reading,
    in log10) and ``paper_fitness_factor`` = :func:`fitness_eq5_p001` (the factor, as
    paper 001 prints it). New code should name those.

    Parameters
    ----------
    mesh, genome, **options
        As for :func:`fitness_eq2_p000`.

    Returns
    -------
    dict
        The two values, both higher-is-fitter.

    References
    ----------
    Paper 000 eq. (3); paper 001 eq. (5).

    Examples
    --------
    >>> g = dict(m1=5, n11=7.1, n12=8.3, n13=6.1, m2=11, n21=12.8, n22=4.9, n23=17.5)
    >>> paper_fitness_power(None, g)["paper_fitness_factor"] == fitness_eq5_p001(None, g)
    True
    """
    return {"paper_fitness_power_log10": fitness_eq3_p000_log10(mesh, genome, **options),
            "paper_fitness_factor": fitness_eq5_p001(mesh, genome, **options)}


def _log_radii(genome: Mapping[str, float], u: int, v: int):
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
    return lr[0], lr[1], phi


@register("radius_differential", direction="maximize", range=(1.0, np.inf),
          needs=("genome",), default=True)
def radius_differential(genome: Mapping[str, float], *,
                        resolution: int | tuple[int, int] | None = None) -> float:
    """Paper 000's radius differential: largest over smallest radius of the shape.

    The vertex radii of the spherical product on a U x V grid (U longitudes, V + 1
    latitudes, poles included): |p| = r2(φ)·√(r1(θ)² cos² φ + sin² φ), in log space. The
    grid is chosen per genome (``resolution=None``: :func:`resolution_for` ``"measure"``,
    enough samples per lobe for its m and exponents, up to 65536 per factor), so it is
    the formula's value, not an aliased mesh's; since |p| grows with r1 at every φ, the
    extremes over the grid are those of r1's extremes, and only 1-D samples are needed.
    An int N or a pair (U, V) reads a given grid (e.g. a mesh's). Not applicable to a
    donut genome (genes ``t``, ``c``). 1 for a sphere; larger for shapes with "many
    different radii", which the paper's users rated up alongside symmetry (maximize).

    Parameters
    ----------
    genome : mapping
        The eight genes.
    resolution : int or (int, int), optional
        The grid; default per genome (above).

    Returns
    -------
    float
        ``>= 1``; inf when a radius is zero or non-finite.

    References
    ----------
    Paper 000 §3.2 (Experiment 2's second objective): "obtained by comparing all the
    radii in longitude and latitude ... for the sphere, the radius differential value will
    be 1".

    Examples
    --------
    >>> ball = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
    >>> radius_differential(ball)
    1.0
    """
    if genome is not None and any(k in genome for k in ("t", "c")):
        raise NotApplicable("a donut genome (t, c): radius_differential reads the spherical "
                            "product's radii")
    if resolution is None:
        for g in GENES:
            gene(genome, g)
        shape = Supershape(**{g: gene(genome, g) for g in GENES})
        u, v = _resolution_for(shape, "measure")
    elif isinstance(resolution, (tuple, list)):
        u, v = (int(x) for x in resolution)
    else:
        u = v = int(resolution)
    if u < 3 or v < 2:
        raise ValueError(f"resolution={resolution} is out of range: must be >= 3")
    lr1, lr2, phi = _log_radii(genome, u, v)
    if not (np.all(np.isfinite(lr1)) and np.all(np.isfinite(lr2))):
        return float("inf")
    with np.errstate(divide="ignore"):
        lc2 = np.log(np.cos(phi) ** 2)
        ls2 = np.log(np.sin(phi) ** 2)
        # log sqrt(r1² c² + s²) at r1's largest and smallest value, for every latitude
        hi = lr2 + 0.5 * np.logaddexp(2 * lr1.max() + lc2, ls2)
        lo = lr2 + 0.5 * np.logaddexp(2 * lr1.min() + lc2, ls2)
    hi, lo = hi[np.isfinite(hi)], lo[np.isfinite(lo)]
    spread = float(hi.max() - lo.min())
    if spread < 1e-12:  # a sphere, up to rounding of cos² + sin²
        return 1.0
    return float(np.exp(spread)) if spread < 700 else float("inf")


@register("faces", direction="maximize", range=(0.0, np.inf), needs=("genome",))
def faces(genome: Mapping[str, float]) -> float:
    """Paper 000's second objective for the donut: the number of faces, U + V (eq. 4).

    Read from the genome's ``U`` and ``V`` (the donut's grid); not applicable to genomes
    without them. The paper's raters preferred more faces: maximize.

    Parameters
    ----------
    genome : mapping
        The donut's genes, with ``U`` and ``V``.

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
