"""Fitting a genome to a user's object: the supershape closest to a mesh, to evolve from.

A supershape is a spherical product, so its radius along the equator is ``s·r1(θ - α)``
(``r2(0) = 1``) and, once r1 is known, its radius along a meridian gives r2 directly
(:mod:`gielis.shapes.radial`). The fit uses that: in the mesh's principal frame it casts
rays from the centre, fits r1's four genes, the in-plane turn α and the scale s to the
equator, then r2's four to the meridians, then all of them together to a grid of
directions over the sphere. Each one-dimensional fit is a bounded least-squares problem
(:func:`scipy.optimize.least_squares`) on log radii for each whole ``m`` the profile's
spectrum allows (``m`` lobes per turn when n2 = n3, ``m/2`` otherwise), from the best of a
few hundred random starts; the joint fit polishes the best pairs. Each of the three
principal axes is tried as the poles' axis (or the one the user names).

The distance minimised is the **radial log error**: the area-weighted RMS of
``log ρ_fit - log ρ_object`` over directions. The distance reported is the **symmetric
Chamfer distance** between the two surfaces (mean of the mean nearest-point distances
both ways, on 20000 area-uniform samples each), in the file's units and as a fraction of
its bounding-box diagonal, with the **radial RMS** (relative to the object's RMS radius).
A mesh that is not star-shaped from its centre (a mug's handle) is fitted by its outer
envelope, the farthest hit along each ray; ``star_fraction`` says how many rays hit once.

A donut (paper 000's torus, ``range="donut"``) is not star-shaped, so it is fitted by the
Chamfer distance itself: its ten shape genes and a turn about its axis, by
:func:`scipy.optimize.differential_evolution` (whole m and twist c), between the object's
surface samples and the donut's grid points, both centred on their mean and scaled to unit
RMS radius.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial import cKDTree

from gielis.shapes import space as get_space
from gielis.shapes.errors import GielisError, ParameterError
from gielis.shapes.jsonfile import read_json
from gielis.shapes.radial import (
    direction_grid,
    directions,
    mesh_radii,
    principal_frame,
    supershape_radii,
)
from gielis.shapes.superformula import log_superformula
from gielis.shapes.supershape import GENES

__all__ = ["Fit", "fit_mesh", "reference_grid", "UPS", "STAR_SHAPED"]

#: ``up`` choices: try every principal axis, or one of them, or one of the file's axes.
UPS = ("auto", "major", "middle", "minor", "x", "y", "z")
#: Below this share of rays hitting the surface once, the object is called not star-shaped.
STAR_SHAPED = 0.98
#: The grid of directions the joint fit, the radial distance and the reference use.
REFERENCE_GRID = (96, 48)
_N_EQUATOR = 2048
_N_MERIDIANS, _N_MERIDIAN_SAMPLES = 8, 256
_RANDOM_STARTS = 192
_SAMPLES = 20000


@dataclass
class Fit:
    """The genome closest to an object, where it sits, and how close it is.

    Attributes
    ----------
    genome : dict
        The genes (quantised to the space's grid: whole m, one-decimal n).
    range : str
        The parameter space the genes lie in.
    centre, axes, scale, alpha :
        The fitted shape in the file's coordinates is ``centre + scale · Rz(alpha) p @
        axes`` for a point ``p`` of ``Supershape(**genome)``: ``axes`` rows are the frame's
        x, y, z in file coordinates, ``alpha`` the turn about z.
    up : str
        Which axis became the poles' axis.
    chamfer : float
        Symmetric Chamfer distance between the surfaces, in the file's units.
    chamfer_relative : float
        ``chamfer`` over the object's bounding-box diagonal.
    radial_rms : float
        RMS of the radius difference over directions, relative to the object's RMS radius.
    star_fraction : float
        Share of rays from the centre that cross the surface once (1: star-shaped).
    diagonal : float
        The object's bounding-box diagonal, in its units.
    seconds : float
        How long the fit took.
    reference : dict
        The object's radii on :data:`REFERENCE_GRID`, in the fitted frame and genome units:
        what the ``distance_to_original`` measure compares candidates with.
    """

    genome: dict
    range: str
    centre: list
    axes: list
    scale: float
    alpha: float
    up: str
    chamfer: float
    chamfer_relative: float
    radial_rms: float
    star_fraction: float
    diagonal: float
    seconds: float
    source: str = ""
    reference: dict = field(default_factory=dict, repr=False)
    #: The point of the shape's own frame placed at ``centre`` (a donut's centroid; 0 for a
    #: supershape, whose centre is its origin).
    origin: list = field(default_factory=lambda: [0.0, 0.0, 0.0])

    @property
    def star_shaped(self) -> bool:
        """Whether (nearly) every ray from the centre crosses the surface once."""
        return self.star_fraction >= STAR_SHAPED

    @property
    def kind(self) -> str:
        """``"supershape"`` or ``"donut"``."""
        return "donut" if self.range == "donut" else "supershape"

    def shape(self):
        """Return the fitted shape (a Supershape or a Donut), in its own frame."""
        return get_space(self.range).shape(self.genome)

    def place(self, points: np.ndarray) -> np.ndarray:
        """Map points of the fitted shape's own frame into the file's coordinates."""
        c, s = math.cos(self.alpha), math.sin(self.alpha)
        rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        local = (np.asarray(points, dtype=np.float64) - np.asarray(self.origin)) @ rz.T
        return np.asarray(self.centre) + self.scale * local @ np.asarray(self.axes)

    def mesh(self, resolution: int = 128):
        """Return the fitted shape as a mesh placed over the object (file coordinates)."""
        m = self.shape().mesh(resolution)
        m.vertices = self.place(np.asarray(m.vertices))
        return m

    def command(self) -> str:
        """Return the ``gielis shape`` command that makes the fitted shape."""
        params = ",".join(f"{k}={v:g}" for k, v in self.genome.items())
        kind = " --genome donut" if self.kind == "donut" else ""
        return f"gielis shape{kind} --params {params} -o fitted.stl"

    def to_dict(self) -> dict:
        """Return the fit as JSON-ready data (:meth:`from_dict` reads it back)."""
        d = asdict(self)
        d["kind"] = self.kind
        d["star_shaped"] = self.star_shaped
        d["command"] = self.command()
        return d

    @classmethod
    def from_dict(cls, d: dict) -> Fit:
        """Rebuild a fit from :meth:`to_dict`'s data."""
        names = set(cls.__dataclass_fields__)
        return cls(**{k: v for k, v in d.items() if k in names})

    @classmethod
    def read(cls, path) -> Fit:
        """Read a fit written as JSON (``gielis fit -o genes.json``)."""
        try:
            data = read_json(path)
            return cls.from_dict(data)
        except (OSError, ValueError, TypeError, KeyError) as e:
            raise ParameterError(f"{path}: not a fit written by gielis fit ({e})") from None


def reference_grid() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return the directions (θ, ψ) and weights of :data:`REFERENCE_GRID`."""
    return direction_grid(*REFERENCE_GRID)


# --- one profile: r(angle) = exp(ls) * superformula(angle - alpha) ------------------------

def _lobes(log_r: np.ndarray) -> int:
    """Dominant number of cycles of a uniformly sampled profile (0 when it is flat)."""
    v = log_r - log_r.mean()
    if np.ptp(v) < 1e-4:
        return 0
    spec = np.abs(np.fft.rfft(v))
    return int(np.argmax(spec[1:]) + 1)


def _m_candidates(cycles: int, per_turn: float, hi: int) -> list[int]:
    """Whole m whose lobe count (m or m/2 per turn) is near the profile's ``cycles``."""
    if cycles == 0:
        return [0]
    lobes = cycles / per_turn
    out = {0}
    for base in (lobes / 2, lobes, 2 * lobes):
        for d in (-1, 0, 1):
            m = int(round(base)) + d
            if 0 <= m <= hi:
                out.add(m)
    return sorted(out)


def _profile_model(angle, m, p, phase: bool):
    n1, n2, n3 = p[..., 0:1], p[..., 1:2], p[..., 2:3]
    a = p[..., 3:4] if phase else 0.0
    ls = p[..., 4:5] if phase else p[..., 3:4]
    return ls + log_superformula(angle - a, m, n1, n2, n3)


def _fit_profile(angle, log_r, m_list, bounds, phase, rng, keep=2):
    """Return the ``keep`` best (cost, m, params) of one profile, each with another m.

    Every m of ``m_list`` is scored from :data:`_RANDOM_STARTS` random exponents (and
    turns), each at its best scale in closed form; least squares then polishes the two
    best starts of the four most promising m.
    """
    lo_n, hi_n = bounds
    width = np.ptp(log_r) + 1.0
    lo = list(lo_n) + ([-2 * np.pi] if phase else []) + [-np.inf]
    hi = list(hi_n) + ([2 * np.pi] if phase else []) + [np.inf]
    scored = []
    for m in m_list:
        k = _RANDOM_STARTS
        p = np.column_stack([
            np.exp(rng.uniform(np.log(lo_n[0]), np.log(hi_n[0]), k)),
            np.exp(rng.uniform(np.log(max(lo_n[1], 0.05)), np.log(hi_n[1]), k)),
            np.exp(rng.uniform(np.log(max(lo_n[2], 0.05)), np.log(hi_n[2]), k)),
        ])
        extra = [rng.uniform(-np.pi, np.pi, k)] if phase else []
        p = np.column_stack([p, *extra, np.zeros(k)])
        with np.errstate(all="ignore"):
            model = _profile_model(angle[None, :], m, p, phase)
            # the best scale for each start, in closed form (a mean in log space)
            shift = np.nanmean(log_r[None, :] - model, axis=1)
            p[:, -1] = np.where(np.isfinite(shift), shift, 0.0)
            res = model + p[:, -1:] - log_r[None, :]
            cost = np.nanmean(np.where(np.isfinite(res), res, width) ** 2, axis=1)
        order = np.argsort(cost)[:2]
        scored.append((float(cost[order[0]]), m, p[order]))
    scored.sort(key=lambda t: t[0])
    results = []
    for _c, m, starts in scored[:4]:
        def resid(x, m=m):
            with np.errstate(all="ignore"):
                r = _profile_model(angle, m, x[None, :], phase)[0] - log_r
            return np.where(np.isfinite(r), r, width)

        for x0 in starts:
            x0 = np.clip(x0, np.array(lo) + 1e-9, np.array(hi) - 1e-9)
            sol = least_squares(resid, x0, bounds=(lo, hi), x_scale="jac", max_nfev=100)
            results.append((float(np.mean(sol.fun ** 2)), m, sol.x))
    results.sort(key=lambda t: t[0])
    best, seen = [], set()
    for r in results:
        if r[1] not in seen:
            seen.add(r[1])
            best.append(r)
        if len(best) == keep:
            break
    return best


# --- the whole fit ------------------------------------------------------------------------

def _rays(mesh, centre, axes, dirs_frame):
    """Radii and hit counts along directions given in the fitted frame."""
    return mesh_radii(mesh, dirs_frame @ axes, centre)


def _fit_frame(mesh, centre, axes, size, space, rng):
    lo, hi = space.lower, space.upper
    idx = {g: i for i, g in enumerate(GENES)}
    b1 = ([lo[idx[g]] for g in ("n11", "n12", "n13")], [hi[idx[g]] for g in ("n11", "n12", "n13")])
    b2 = ([lo[idx[g]] for g in ("n21", "n22", "n23")], [hi[idx[g]] for g in ("n21", "n22", "n23")])
    hi_m1, hi_m2 = int(hi[idx["m1"]]), int(hi[idx["m2"]])

    # about sixteen samples a lobe at the range's largest m
    n_eq = int(np.clip(16 * hi_m1, 512, _N_EQUATOR))
    th_e = -np.pi + 2 * np.pi * np.arange(n_eq) / n_eq
    eq, _ = _rays(mesh, centre, axes, directions(th_e, 0.0))
    ok = eq > 0
    if ok.mean() < 0.5:
        return None
    log_eq = np.log(np.where(ok, eq, np.nan) / size)
    log_eq = np.where(ok, log_eq, np.nanmedian(log_eq))
    fits1 = _fit_profile(th_e, log_eq, _m_candidates(_lobes(log_eq), 1.0, hi_m1), b1, True, rng)

    th_m = -np.pi + 2 * np.pi * (np.arange(_N_MERIDIANS) + 0.5) / _N_MERIDIANS
    psi_m = -np.pi / 2 + np.pi * (np.arange(_N_MERIDIAN_SAMPLES) + 0.5) / _N_MERIDIAN_SAMPLES
    mer, _ = _rays(mesh, centre, axes, directions(th_m[:, None], psi_m[None, :]))
    n_mer = int(np.clip(8 * hi_m2, 256, 1024))
    phi_u = -np.pi / 2 + np.pi * (np.arange(n_mer) + 0.5) / n_mer

    theta, psi, w = reference_grid()
    grid, hits = _rays(mesh, centre, axes, directions(theta[:, None], psi[None, :]))
    gok = grid > 0
    log_grid = np.log(np.where(gok, grid, 1.0) / size)
    sw = np.sqrt(w)

    candidates = []
    for _c1, m1, p1 in fits1:
        n1, a, ls = p1[:3], p1[3], p1[4]
        lr1 = log_superformula(th_m - a, m1, *n1)
        r1 = np.exp(lr1)[:, None]
        rows = []
        for k in range(_N_MERIDIANS):
            good = mer[k] > 0
            if good.sum() < 8:
                continue
            phi = np.arctan(r1[k] * np.tan(psi_m[good]))
            r2 = mer[k][good] / size / np.exp(ls) / np.sqrt((r1[k] * np.cos(phi)) ** 2
                                                             + np.sin(phi) ** 2)
            rows.append(np.interp(phi_u, phi, np.log(r2)))
        if not rows:
            continue
        log_r2 = np.median(np.array(rows), axis=0)
        fits2 = _fit_profile(phi_u, log_r2, _m_candidates(_lobes(log_r2), 0.5, hi_m2), b2,
                             False, rng)
        for _c2, m2, p2 in fits2:
            candidates.append((m1, m2, np.r_[n1, p2[:3], a, ls + p2[3]]))

    def joint(x, m1, m2):
        g = np.array([[m1, *x[0:3], m2, *x[3:6]]])
        with np.errstate(all="ignore"):
            model = np.log(supershape_radii(g, theta - x[6], psi)[0]) + x[7]
        r = np.where(gok & np.isfinite(model), model - log_grid, 3.0) * sw
        return r.ravel()

    lo_j = list(b1[0]) + list(b2[0]) + [-2 * np.pi, -np.inf]
    hi_j = list(b1[1]) + list(b2[1]) + [2 * np.pi, np.inf]
    # Polish the two candidates that start best (each polish costs as much as all the
    # one-dimensional fits together).
    starts = []
    for m1, m2, x0 in candidates:
        x0 = np.clip(x0, np.array(lo_j) + 1e-9, np.array(hi_j) - 1e-9)
        starts.append((float(np.sum(joint(x0, m1, m2) ** 2)), m1, m2, x0))
    starts.sort(key=lambda t: t[0])
    best = None
    for _c, m1, m2, x0 in starts[:2]:
        sol = least_squares(joint, x0, bounds=(lo_j, hi_j), x_scale="jac", max_nfev=80,
                            args=(m1, m2))
        cost = float(np.sum(sol.fun ** 2))
        if best is None or cost < best[0]:
            best = (cost, m1, m2, sol.x)
    if best is None:
        return None
    star = float(np.sum(w * (hits == 1)))
    return best, (theta, psi, w, grid / size, gok), star


def _quantized(space, m1, m2, x):
    genome = space.to_genome(space.quantize(np.array([m1, *x[0:3], m2, *x[3:6]]))[0])
    return genome


def _radial_rms(genome, alpha, theta, psi, w, grid, gok):
    """Relative RMS radius difference at the best scale, and that scale."""
    rho = supershape_radii([genome[g] for g in GENES], theta - alpha, psi)[0]
    ok = gok & np.isfinite(rho)
    num = float(np.sum(w * ok * rho * grid))
    den = float(np.sum(w * ok * rho * rho))
    k = num / den if den > 0 else 1.0
    err = np.sum(w * ok * (k * rho - grid) ** 2) / max(np.sum(w * ok * grid ** 2), 1e-300)
    return float(np.sqrt(err)), k


def _chamfer(a, b) -> float:
    da = cKDTree(b).query(a)[0]
    db = cKDTree(a).query(b)[0]
    return float(0.5 * (da.mean() + db.mean()))


def fit_mesh(mesh, *, range: str = "0-60", up: str = "auto", seed: int = 0,
             progress: Callable[[int, int, str], None] | None = None, source: str = "") -> Fit:
    """Find the supershape genes closest to ``mesh`` (module docstring for the method).

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The object, in any units and pose.
    range : str
        The parameter space the genes must lie in (``0-20`` ... ``0-240``).
    up : str
        Which axis is the poles' axis: ``auto`` tries the three principal axes and keeps
        the closest fit; ``major``/``middle``/``minor`` one of them; ``x``/``y``/``z`` the
        file's own axis (a vase standing on its base: ``z``).
    seed : int
        Seeds the random starts (the same seed gives the same fit).
    progress : callable, optional
        Called as ``progress(done, total, what)`` after each step.
    source : str
        Where the mesh came from (recorded in the result).

    Returns
    -------
    Fit

    Raises
    ------
    ParameterError
        For an unknown ``up`` or ``range``, or a mesh the rays from its centre do not hit.
    """
    if up not in UPS:
        raise ParameterError(f"up={up!r} is not one of {', '.join(UPS)}")
    space = get_space(range)
    t0 = time.perf_counter()
    if space.kind == "donut":
        return _fit_donut(mesh, space, up="minor" if up == "auto" else up, seed=seed,
                          progress=progress, source=source, t0=t0)
    rng = np.random.default_rng(seed)
    ups = ("major", "middle", "minor") if up == "auto" else (up,)
    total = len(ups) + 1
    tried = []
    for i, u in enumerate(ups):
        centre, axes, size = principal_frame(mesh, u)
        got = _fit_frame(mesh, centre, axes, size, space, rng)
        if progress:
            progress(i + 1, total, f"poles along the {u} axis")
        if got is None:
            continue
        (_cost, m1, m2, x), (theta, psi, w, grid, gok), star = got
        genome = _quantized(space, m1, m2, x)
        rms, k = _radial_rms(genome, x[6], theta, psi, w, grid, gok)
        tried.append((rms, u, genome, x[6], k * size, centre, axes, star, (grid, gok)))
    if not tried:
        raise ParameterError("the rays cast from the mesh's centre miss it: it is not a "
                             "closed surface around its centre")
    rms, u, genome, alpha, scale, centre, axes, star, (grid, gok) = min(tried, key=lambda t: t[0])
    fit = Fit(genome=genome, range=range, centre=[float(v) for v in centre],
              axes=np.asarray(axes).tolist(), scale=float(scale), alpha=float(alpha), up=u,
              chamfer=math.nan, chamfer_relative=math.nan, radial_rms=rms,
              star_fraction=star, diagonal=float(np.linalg.norm(mesh.extents)), seconds=0.0,
              source=source)
    import trimesh  # the surface samples; trimesh is loaded by any caller holding a mesh

    a = trimesh.sample.sample_surface(mesh, _SAMPLES, seed=seed)[0]
    b = trimesh.sample.sample_surface(fit.mesh(128), _SAMPLES, seed=seed)[0]
    fit.chamfer = _chamfer(a, b)
    fit.chamfer_relative = fit.chamfer / fit.diagonal
    # The reference the distance measure reads: the object's radii (in units of its RMS
    # radius) along theta + alpha, so that candidates compare with it unturned.
    theta, _psi, _w = reference_grid()
    radii = np.where(gok, grid, 0.0)
    src = (np.arange(len(theta)) + alpha / (2 * np.pi / len(theta))) % len(theta)
    i0 = np.floor(src).astype(int)
    f = (src - i0)[:, None]
    radii = (1 - f) * radii[i0 % len(theta)] + f * radii[(i0 + 1) % len(theta)]
    fit.reference = {"kind": "radial", "grid": list(REFERENCE_GRID),
                     "radii": np.round(radii, 6).tolist()}
    fit.seconds = time.perf_counter() - t0
    if progress:
        progress(total, total, "distances")
    return fit


# --- the donut ------------------------------------------------------------------------------

#: The donut's grid while fitting (its U and V genes only set how finely it is meshed).
_DONUT_FIT_GRID = (32, 16)
#: The fitted donut's own grid (U, V genes): fine enough to follow the fitted profiles.
DONUT_GRID = (64, 32)
_DONUT_SAMPLES = 600


def _normalised(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    c = points.mean(axis=0)
    rel = points - c
    s = float(np.sqrt(np.mean(np.einsum("ij,ij->i", rel, rel))))
    return rel / s, c, s


def _donut_points(space, x, grid) -> tuple[np.ndarray, np.ndarray, float] | None:
    genome = dict(zip([g.name for g in space.genes][:10], x[:10], strict=True))
    genome.update(U=grid[0], V=grid[1], R=1.0)
    genome["c"] = round(genome["c"])
    for m in ("m1", "m2"):
        genome[m] = round(genome[m])
    try:
        pts = space.shape(genome).vertices()
    except (ValueError, ArithmeticError, GielisError):
        return None
    if not np.all(np.isfinite(pts)):
        return None
    return _normalised(pts)


def _turn(points, alpha):
    c, s = math.cos(alpha), math.sin(alpha)
    return points @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]).T


def _fit_donut(mesh, space, *, up, seed, progress, source, t0) -> Fit:
    """Fit the donut's ten shape genes and a turn by the symmetric Chamfer distance.

    The object's surface samples and each candidate's grid points are both centred on
    their mean and scaled to unit RMS radius, so the distance compares shapes; scipy's
    differential evolution searches the genes (whole m and twist c), then they are rounded
    to the space's grid.
    """
    import trimesh  # the surface samples; loaded by any caller holding a mesh
    from scipy.optimize import differential_evolution  # (only a donut fit needs it)

    centre, axes, size = principal_frame(mesh, up)
    obj = trimesh.sample.sample_surface(mesh, _DONUT_SAMPLES, seed=seed)[0]
    obj_n, obj_c, obj_s = _normalised((obj - centre) @ axes.T)
    tree = cKDTree(obj_n)
    genes = space.genes[:10]
    bounds = [(g.low, g.high) for g in genes] + [(-math.pi, math.pi)]
    integrality = [g.integer for g in genes] + [False]

    def cost(x):
        got = _donut_points(space, x, _DONUT_FIT_GRID)
        if got is None:
            return 10.0
        pts = _turn(got[0], x[10])
        return 0.5 * (tree.query(pts)[0].mean() + cKDTree(pts).query(obj_n)[0].mean())

    done = [0]

    def step(*_args, **_kw):
        done[0] += 1
        if progress and done[0] % 10 == 0:
            progress(done[0], _DE_ITER + 1, "donut genes")

    sol = differential_evolution(cost, bounds, integrality=integrality, seed=seed,
                                 popsize=_DE_POP, maxiter=_DE_ITER, tol=1e-4, polish=False,
                                 init="sobol", callback=step)
    x = np.asarray(sol.x, dtype=np.float64)
    full = space.quantize(np.r_[x[:10], DONUT_GRID, 1.0])[0]
    genome = space.to_genome(full)
    pts, c_cand, s_cand = _normalised(space.shape(genome).vertices())
    # file coordinates of a point p of the donut: centre + size-frame offset of the object's
    # samples' mean, then the candidate's normalisation undone at the object's scale
    scale = obj_s / s_cand
    fit = Fit(genome=genome, range="donut",
              centre=[float(v) for v in centre + obj_c @ axes], axes=np.asarray(axes).tolist(),
              scale=float(scale), alpha=float(x[10]), up=up, chamfer=math.nan,
              chamfer_relative=math.nan, radial_rms=math.nan, star_fraction=math.nan,
              diagonal=float(np.linalg.norm(mesh.extents)), seconds=0.0, source=source,
              origin=[float(v) for v in c_cand])
    a = trimesh.sample.sample_surface(mesh, _SAMPLES, seed=seed)[0]
    b = trimesh.sample.sample_surface(fit.mesh(), _SAMPLES, seed=seed)[0]
    fit.chamfer = _chamfer(a, b)
    fit.chamfer_relative = fit.chamfer / fit.diagonal
    # what distance_to_original compares a donut genome with: the object's samples in the
    # fitted frame, turned back by alpha and normalised as the candidates are
    fit.reference = {"kind": "points",
                     "points": np.round(_turn(obj_n, -fit.alpha), 5).tolist()}
    _, hits = mesh_radii(mesh, directions(*np.meshgrid(*reference_grid()[:2], indexing="ij"))
                         @ axes, centre)
    fit.star_fraction = float(np.mean(hits == 1))
    fit.seconds = time.perf_counter() - t0
    if progress:
        progress(_DE_ITER + 1, _DE_ITER + 1, "distances")
    return fit


#: Differential evolution's population (times the 11 parameters) and generations.
_DE_POP, _DE_ITER = 6, 40
