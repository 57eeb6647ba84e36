"""The numbers the papers eyeballed: spikiness, a shape distance, bootstrap intervals.

- :func:`solidity`: enclosed volume over convex-hull volume of a mesh, and
  :func:`formula_solidity`, the same of a supershape on the formula's converged 1-D grids
  (no mesh: a 160² mesh of a high-m shape is an aliased polygon, e.g. paper 001 Table V
  run 3 has solidity 0.009 on it, 0.016 on 500², 0.038 converged). 1 for a convex shape,
  near 0 for one made of thin spikes (or thin sheets). Lower is spikier. Solidity is a
  standard shape factor of image analysis (e.g. scikit-image's ``regionprops``: area over
  convex area), used here in 3D; the threshold-free comparison across ranges is ours.
- :func:`log_radius_ratio`: log10 of the largest over the smallest radius of the spherical
  product on the formula's converged grid (paper 000's "radius differential", in log10 so spikes of
  different scale are comparable). 0 for a sphere; higher is spikier.
- :func:`d2_descriptor` / :func:`shape_distance`: the D2 shape distribution of Osada et al.
  (2002, "Shape distributions", ACM TOG 21(4)): the histogram of distances between random
  pairs of surface points, the distances divided by their mean so size does not count. The
  distance between two shapes is the total variation between their histograms, from 0
  (the same distribution) to 1 (disjoint). It needs no genome and no view, so it compares
  shapes as they are, whatever parameters made them.
- :func:`bootstrap_ci`: percentile bootstrap interval of a statistic over independent runs.
  With 5 runs it is narrow: the resamples of 5 values spread less than the t-distribution
  allows for (about 0.63x the width of the 95 % t-interval of the mean for normal data), so
  reports with few seeds give :func:`t_ci` beside it, and :func:`paired_t` where the seeds
  pair the settings.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import trimesh
from scipy.spatial.distance import pdist

from gielis.aesthetics import radius_differential
from gielis.shapes import Supershape

__all__ = ["FINE_GRID", "solidity", "log_radius_ratio", "d2_descriptor", "shape_distance",
           "mean_pairwise_distance", "bootstrap_ci", "diversity_ci", "D2_BINS", "diff_ci",
           "group_ci", "mean_of", "diversity_stat", "shape_facts", "t_ci", "paired_t",
           "formula_solidity", "is_sphere"]

#: The fine grid the spikiness measures sample (vertices per side of the spherical product).
FINE_GRID = 160
#: D2 histogram: bins over distance / mean distance in [0, D2_MAX].
D2_BINS, D2_MAX = 32, 3.0
_D2_POINTS = 1024


def solidity(mesh: trimesh.Trimesh) -> float:
    """Enclosed volume over convex-hull volume, in [0, 1]; lower is spikier (module doc).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        A closed mesh (a supershape on a fine grid).

    Returns
    -------
    float
        NaN when the hull has no volume (a flat shape).

    Examples
    --------
    >>> round(solidity(trimesh.creation.box()), 6)
    1.0
    """
    hull = mesh.convex_hull.volume
    if not hull > 0:
        return float("nan")
    return float(np.clip(abs(mesh.volume) / hull, 0.0, 1.0))


def _upper_chain(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the upper convex hull of points (x, y), left to right (monotone chain)."""
    order = np.lexsort((y, x))
    hull: list[int] = []
    for i in order:
        while len(hull) >= 2:
            a, b = hull[-2], hull[-1]
            if (x[b] - x[a]) * (y[i] - y[a]) - (y[b] - y[a]) * (x[i] - x[a]) >= 0:
                hull.pop()  # b is not above the chord a-i
            else:
                break
        hull.append(int(i))
    return x[hull], y[hull]


def formula_solidity(genome: dict) -> float:
    """Solidity of a supershape from the formula on its converged 1-D grids (no mesh).

    The enclosed volume is the formula's V̄ (⅓∫r1² dθ · ∫r2³ cos φ dφ, as the papers'
    fitness reads it). The hull of the spherical product's points (r1 cos θ · b, r1 sin θ ·
    b, z) with (b, z) = r2(φ)(cos φ, sin φ) is {(b·h, z): h in H1, (b, z) in Q}, H1 the
    hull of the first profile curve and Q that of the second (each point of the set is a
    convex combination of grid points, and the set is convex because H1 holds the origin);
    its cross-section at height z is bmax(z)·H1, so its volume is area(H1) · ∫bmax(z)² dz,
    bmax the outer chain of Q. Both are exact on the samples of
    :func:`gielis.shapes.sampling.resolution_for` ``"measure"`` (up to 65536 per factor).

    Parameters
    ----------
    genome : dict
        A supershape genome (a1, b1, a2, b2 default 1).

    Returns
    -------
    float
        In (0, 1]; NaN when a radius is zero or infinite on the grid.

    Examples
    --------
    >>> ball = dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1)
    >>> round(formula_solidity(ball), 4)
    1.0
    """
    from scipy.spatial import ConvexHull  # (SciPy: loaded when statistics are computed)

    from gielis.aesthetics.formula import dividend  # (the measures: heavy)
    from gielis.shapes.sampling import resolution_for  # (as above)

    shape = Supershape.from_dict(genome)
    u, v = resolution_for(shape, "measure")
    lr1, lr2 = shape.log_radii((u, v))
    if not (np.all(np.isfinite(lr1)) and np.all(np.isfinite(lr2))):
        return float("nan")
    # the formula's V̄: D(1) - D(2) = 7 V̄ - Σσ and D(1) - 200000 = Σσ - V̄
    d1, d2 = dividend(None, genome) - 200000.0, dividend(None, genome, scale=2.0) - 200000.0
    vol = (2.0 * d1 - d2) / 6.0
    r1, r2 = np.exp(lr1), np.exp(lr2)
    theta = -np.pi + 2.0 * np.pi * np.arange(u) / u
    phi = -np.pi / 2 + np.pi * np.arange(v + 1) / v
    area = ConvexHull(np.column_stack([r1 * np.cos(theta), r1 * np.sin(theta)])).volume
    z, b = _upper_chain(r2 * np.sin(phi), np.maximum(r2 * np.cos(phi), 0.0))
    b0, b1, dz = b[:-1], b[1:], np.diff(z)
    hull = area * float(np.sum(dz * (b0 * b0 + b0 * b1 + b1 * b1) / 3.0))
    if not hull > 0:
        return float("nan")
    return float(np.clip(vol / hull, 0.0, 1.0))


def is_sphere(genome: dict) -> bool:
    """Tell whether a supershape genome is a sphere: m1 = m2 = 0, n13 > 0 and a1 = 1.

    With m = 0 a factor is (|cos 0 / a|^n2 + |sin 0 / b|^n3)^(-1/n1), a constant: r1 = 1
    when n13 > 0 (0^n13 = 0) and a1 = 1, and then x, y, z scale alike by the constant r2,
    a sphere whatever n21, n22, n23. With n13 = 0, 0⁰ = 1 makes r1 = 2^(-1/n11): x and y
    shrink against z, a spheroid, a needle for small n11 (runs from before the exponents
    were bounded at 0.1 hold such genomes).

    Parameters
    ----------
    genome : dict
        A supershape genome (a1 defaults to 1).

    Examples
    --------
    >>> g = dict(m1=0, n11=5.3, n12=19.2, n13=0.1, m2=0, n21=3.1, n22=0.1, n23=40)
    >>> is_sphere(g), is_sphere({**g, "n13": 0.0}), is_sphere({**g, "m2": 1})
    (True, False, False)
    """
    return (genome["m1"] == 0 and genome["m2"] == 0 and float(genome["n13"]) > 0
            and float(genome["n11"]) != 0 and float(genome["n21"]) != 0
            and float(genome.get("a1", 1.0)) == 1.0)


def log_radius_ratio(genome: dict, *, grid: int | None = None) -> float:
    """log10 of largest over smallest radius; 0 = sphere.

    Parameters
    ----------
    genome : dict
        A supershape genome.
    grid : int, optional
        Longitudes and latitudes sampled; default the formula's converged grid
        (:func:`gielis.aesthetics.radius_differential` with ``resolution=None``).

    Examples
    --------
    >>> log_radius_ratio(dict(m1=0, n11=1, n12=1, n13=1, m2=0, n21=1, n22=1, n23=1))
    0.0
    """
    return float(np.log10(radius_differential(genome, resolution=grid)))


def d2_descriptor(mesh: trimesh.Trimesh, *, seed: int = 0) -> np.ndarray:
    """Return the D2 shape distribution of ``mesh`` (module doc): a histogram summing to 1.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    seed : int
        Seed of the surface sampling, so a shape always gets the same descriptor.

    Examples
    --------
    >>> h = d2_descriptor(trimesh.creation.icosphere(3))
    >>> h.shape, round(float(h.sum()), 6)
    ((32,), 1.0)
    """
    pts, _ = trimesh.sample.sample_surface(mesh, _D2_POINTS, seed=seed)
    d = pdist(pts)
    d = d / d.mean()
    h, _ = np.histogram(np.clip(d, 0, D2_MAX), bins=D2_BINS, range=(0, D2_MAX))
    return h / h.sum()


def shape_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Total variation between two D2 descriptors: 0 same distribution, 1 disjoint.

    Parameters
    ----------
    a, b : numpy.ndarray
        Descriptors from :func:`d2_descriptor`.

    Examples
    --------
    >>> ball = d2_descriptor(trimesh.creation.icosphere(3))
    >>> rod = d2_descriptor(trimesh.creation.box(extents=(10, 1, 1)))
    >>> shape_distance(ball, ball) == 0 and shape_distance(ball, rod) > 0.2
    True
    """
    return float(0.5 * np.abs(np.asarray(a) - np.asarray(b)).sum())


def mean_pairwise_distance(descriptors: Sequence[np.ndarray]) -> float:
    """Mean :func:`shape_distance` over all pairs: how different a range's results are.

    Parameters
    ----------
    descriptors : sequence of numpy.ndarray
        At least two descriptors.
    """
    n = len(descriptors)
    if n < 2:
        return float("nan")
    return float(np.mean([shape_distance(descriptors[i], descriptors[j])
                          for i in range(n) for j in range(i + 1, n)]))


def bootstrap_ci(values: Sequence[float], stat: Callable = np.mean, *, n_boot: int = 2000,
                 level: float = 0.95, seed: int = 0) -> tuple[float, float, float]:
    """``(estimate, low, high)``: the statistic and its percentile bootstrap interval.

    Parameters
    ----------
    values : sequence of float
        One value per independent run (NaNs dropped).
    stat : callable
        The statistic (default the mean).
    n_boot, level, seed
        Resamples, interval level, and the resampling seed.

    Examples
    --------
    >>> est, lo, hi = bootstrap_ci([1.0, 2.0, 3.0, 4.0])
    >>> est == 2.5 and lo < est < hi
    True
    """
    x = np.asarray([v for v in values if np.isfinite(v)], dtype=np.float64)
    if len(x) == 0:
        return (float("nan"),) * 3
    est = float(stat(x))
    if len(x) == 1:
        return est, float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    boots = np.array([stat(x[rng.integers(0, len(x), len(x))]) for _ in range(n_boot)])
    a = (1 - level) / 2
    return est, float(np.quantile(boots, a)), float(np.quantile(boots, 1 - a))


def t_ci(values: Sequence[float], level: float = 0.95) -> tuple[float, float, float]:
    """``(mean, low, high)``: the mean and its Student t-interval (NaNs dropped).

    Parameters
    ----------
    values : sequence of float
        One value per independent run.
    level : float
        Interval level.

    Examples
    --------
    >>> m, lo, hi = t_ci([1.0, 2.0, 3.0, 4.0, 5.0])
    >>> m, round(lo, 3), round(hi, 3)
    (3.0, 1.037, 4.963)
    """
    from scipy import stats  # (SciPy's distributions, for the tests' p-values)

    x = np.asarray([v for v in values if np.isfinite(v)], dtype=np.float64)
    if len(x) == 0:
        return (float("nan"),) * 3
    m = float(x.mean())
    if len(x) < 2:
        return m, float("nan"), float("nan")
    sd = float(x.std(ddof=1))
    if sd == 0:
        return m, m, m
    h = float(stats.t.ppf(0.5 + level / 2, len(x) - 1)) * sd / np.sqrt(len(x))
    return m, float(m - h), float(m + h)


def paired_t(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float, float]:
    """``(mean difference, low, high, p)``: a paired t-test of a − b over the same seeds.

    Parameters
    ----------
    a, b : sequence of float
        One value per seed each, in the same seed order.

    Examples
    --------
    >>> d, lo, hi, p = paired_t([3.0, 4.0, 5.0, 6.0], [1.0, 2.5, 3.0, 4.5])
    >>> float(d), bool(lo > 0), bool(p < 0.01)
    (1.75, True, True)
    """
    from scipy import stats  # (as above)

    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.shape != b.shape:
        raise ValueError(f"paired values need one of each per seed: {a.shape} vs {b.shape}")
    d = a - b
    m, lo, hi = t_ci(d)
    if len(d) < 2:
        return m, lo, hi, float("nan")
    p = 1.0 if np.all(d == d[0]) and d[0] == 0 else float(stats.ttest_1samp(d, 0.0).pvalue)
    return m, lo, hi, p


def diversity_ci(descriptors: Sequence[np.ndarray], *, n_boot: int = 2000, level: float = 0.95,
                 seed: int = 0) -> tuple[float, float, float]:
    """Mean pairwise shape distance with a bootstrap interval that resamples the runs.

    Pairs of a resampled run with itself are left out (they would add zeros).

    Parameters
    ----------
    descriptors : sequence of numpy.ndarray
        One D2 descriptor per run's result.
    n_boot, level, seed
        As in :func:`bootstrap_ci`.
    """
    n = len(descriptors)
    if n < 2:
        return (float("nan"),) * 3
    dist = np.array([[shape_distance(a, b) for b in descriptors] for a in descriptors])
    est = float(dist[np.triu_indices(n, 1)].mean())
    rng = np.random.default_rng(seed)
    boots = []
    for _ in range(n_boot):
        idx = rng.integers(0, n, n)
        sub = dist[np.ix_(idx, idx)]
        mask = idx[:, None] != idx[None, :]
        if mask.any():
            boots.append(sub[mask].mean())
    a = (1 - level) / 2
    return est, float(np.quantile(boots, a)), float(np.quantile(boots, 1 - a))


def shape_facts(genome: dict, *, grid: int = FINE_GRID) -> dict:
    """Solidity, log radius ratio and D2 descriptor of one supershape genome.

    Solidity and radius ratio come from the formula's converged grids
    (:func:`formula_solidity`, :func:`log_radius_ratio`); the D2 descriptor samples the
    surface of a mesh.

    Parameters
    ----------
    genome : dict
        A supershape genome (m1, n11, ... n23).
    grid : int
        Mesh resolution for the descriptor.
    """
    mesh = Supershape.from_dict(genome).mesh(grid)
    return {"solidity": formula_solidity(genome), "log_radius_ratio": log_radius_ratio(genome),
            "d2": d2_descriptor(mesh)}


def diff_ci(a: list[float], b: list[float], n_boot: int = 2000) -> tuple[float, float, float]:
    """mean(a) - mean(b) with a 95 % bootstrap interval resampling each group.

    Parameters
    ----------
    a, b : list of float
        The two groups' values.
    n_boot : int
        Resamples.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return (float("nan"),) * 3
    rng = np.random.default_rng(3)
    boots = [a[rng.integers(0, len(a), len(a))].mean() - b[rng.integers(0, len(b), len(b))].mean()
             for _ in range(n_boot)]
    return float(a.mean() - b.mean()), float(np.quantile(boots, 0.025)), \
        float(np.quantile(boots, 0.975))


def group_ci(by_range: dict[int, list], stat, a: tuple[int, ...], b: tuple[int, ...],
             n_boot: int = 1000) -> tuple[float, float, float]:
    """Mean of ``stat`` over ranges ``a`` minus over ranges ``b``, runs resampled per range.

    Parameters
    ----------
    by_range : dict
        Range -> the runs' items (facts dicts).
    stat : callable(items, idx) -> float
        The statistic of one range for a resample ``idx`` of its items.
    a, b : tuple of int
        The two groups of ranges.
    n_boot : int
        Resamples.
    """
    a = tuple(h for h in a if len(by_range.get(h, ())) >= 2)  # a range with one run has no spread
    b = tuple(h for h in b if len(by_range.get(h, ())) >= 2)
    if not a or not b:
        return (float("nan"),) * 3

    def diff(idx_of):
        va = np.array([stat(by_range[h], idx_of(h)) for h in a])
        vb = np.array([stat(by_range[h], idx_of(h)) for h in b])
        if not (np.isfinite(va).any() and np.isfinite(vb).any()):
            return float("nan")
        return float(np.nanmean(va) - np.nanmean(vb))

    est = diff(lambda h: np.arange(len(by_range[h])))
    rng = np.random.default_rng(11)
    boots = [diff(lambda h: rng.integers(0, len(by_range[h]), len(by_range[h])))
             for _ in range(n_boot)]
    boots = np.asarray(boots)[np.isfinite(boots)]
    return est, float(np.quantile(boots, 0.025)), float(np.quantile(boots, 0.975))


def mean_of(key: str):
    """Return a :func:`group_ci` statistic: the mean of one fact over a resample."""
    def stat(items, idx):
        v = np.array([items[i][key] for i in idx], float)
        return float(np.nanmean(v)) if np.isfinite(v).any() else float("nan")
    return stat


def diversity_stat(items, idx) -> float:
    """Compute the mean pairwise D2 distance of a resample, self-pairs left out.

    Parameters
    ----------
    items : list of dict
        A range's runs, each with its ``d2`` descriptor.
    idx : numpy.ndarray
        A resample of their indices.
    """
    idx = np.asarray(idx)
    x = np.asarray([items[i]["d2"] for i in idx], dtype=np.float64)
    dist = 0.5 * np.abs(x[:, None, :] - x[None, :, :]).sum(-1)
    mask = idx[:, None] != idx[None, :]
    return float(dist[mask].mean()) if mask.any() else float("nan")
