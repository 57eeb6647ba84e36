"""The spherical product of two superformulas (Bourke; paper 001 eq. 2-4)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import TYPE_CHECKING

import numpy as np

from ._params import check_genes, number
from .errors import InvalidShape, ParameterError
from .sampling import ProfileGrid, resolution_for
from .superformula import log_superformula
from .topology import sphere_faces

if TYPE_CHECKING:  # for annotations only; mesh() imports it when it runs
    import trimesh

__all__ = ["Supershape", "GENES", "MAX_LOG_RANGE", "grid_size"]

#: The papers' genome, in their order (a = b = 1).
GENES = ("m1", "n11", "n12", "n13", "m2", "n21", "n22", "n23")

#: A shape whose largest and smallest vertex radius differ by more than e**MAX_LOG_RANGE
#: (about 1e9) is "absurd": the thin parts vanish below float32 rendering precision and
#: no printer can make it. Every preset of paper 001 is far inside (largest ~1e3).
MAX_LOG_RANGE = float(np.log(1e9))
#: Radii are normalised so the largest is 1 only when they would overflow float64 math
#: downstream; beyond this magnitude the shape is invalid.
MAX_LOG_RADIUS = float(np.log(1e12))


def grid_size(resolution) -> tuple[int, int]:
    """``(U, V)`` from a resolution given as one number (U = V), a pair or a ProfileGrid."""
    if isinstance(resolution, ProfileGrid):
        return resolution.size
    if isinstance(resolution, (tuple, list)):
        if len(resolution) != 2:
            raise ParameterError(f"resolution={resolution!r}: give N or (U, V)")
        u, v = (int(x) for x in resolution)
    else:
        u = v = int(resolution)
    if u < 3 or v < 2:
        raise ParameterError(f"resolution={resolution!r} is out of range: U must be >= 3 "
                             "and V >= 2")
    return u, v


def _angles(resolution) -> tuple[np.ndarray, np.ndarray]:
    """Return the U longitudes and V+1 latitudes (poles included) of a resolution."""
    if isinstance(resolution, ProfileGrid):
        return resolution.theta, resolution.phi
    u, v = grid_size(resolution)
    return (-np.pi + 2.0 * np.pi * np.arange(u) / u,
            -np.pi / 2 + np.pi * np.arange(v + 1) / v)


@dataclass(frozen=True)
class Supershape:
    """A Gielis supershape: the spherical product of two superformulas.

    x = r1(θ)cosθ · r2(φ)cosφ, y = r1(θ)sinθ · r2(φ)cosφ, z = r2(φ)sinφ with
    θ ∈ [-π, π], φ ∈ [-π/2, π/2] (paper 001 eq. 2-4). The genome is the papers'
    eight genes m1, n11, n12, n13 (for r1) and m2, n21, n22, n23 (for r2).

    Examples
    --------
    >>> mesh = Supershape(m1=4, n11=2, n12=2, n13=2, m2=4, n21=2, n22=2, n23=2).mesh(32)
    >>> bool(mesh.is_watertight) and mesh.euler_number == 2
    True
    """

    m1: float
    n11: float
    n12: float
    n13: float
    m2: float
    n21: float
    n22: float
    n23: float
    a1: float = 1.0
    b1: float = 1.0
    a2: float = 1.0
    b2: float = 1.0

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, number(f.name, getattr(self, f.name)))
        check_genes(self, positive=("a1", "b1", "a2", "b2"))

    # --- genome views -------------------------------------------------------------
    @property
    def genome(self) -> dict[str, float]:
        """The eight genes as a dict, in the papers' order."""
        return {g: getattr(self, g) for g in GENES}

    def to_dict(self) -> dict[str, float]:
        """Return the genes and the a, b scales as a dict."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> Supershape:
        """Build a shape from a dict of all eight genes (a, b optional)."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ParameterError(f"unknown gene {unknown[0]!r}; genes are {', '.join(GENES)}"
                                 " (and a1, b1, a2, b2)")
        missing = [g for g in GENES if g not in d]
        if missing:
            raise ParameterError(f"missing gene {missing[0]!r}; give all of {', '.join(GENES)}")
        return cls(**d)

    # --- geometry -----------------------------------------------------------------
    def log_radii(self, resolution=64) -> tuple[np.ndarray, np.ndarray]:
        """Log r1 at the U longitudes and log r2 at the V+1 latitudes (poles included)."""
        theta, phi = _angles(resolution)
        lr1 = log_superformula(theta, self.m1, self.n11, self.n12, self.n13, self.a1, self.b1)
        lr2 = log_superformula(phi, self.m2, self.n21, self.n22, self.n23, self.a2, self.b2)
        return lr1, lr2

    def _checked_log_radii(self, resolution):
        lr1, lr2 = self.log_radii(resolution)
        for name, lr in (("r1", lr1), ("r2", lr2)):
            if not np.all(np.isfinite(lr)):
                bad = "infinite" if np.any(lr == np.inf) else (
                    "zero" if np.any(lr == -np.inf) else "undefined (NaN)")
                raise InvalidShape(f"radius {name} is {bad} somewhere on the grid", self.genome)
        # Vertex radius spread: |p| = r2 * sqrt(r1^2 cos^2 φ + sin^2 φ); bound by r1, r2 spreads.
        spread = (lr1.max() - lr1.min()) + (lr2.max() - lr2.min())
        if spread > MAX_LOG_RANGE:
            raise InvalidShape(f"radii span a factor of {np.exp(min(spread, 700)):.3g} "
                               f"(limit {np.exp(MAX_LOG_RANGE):.0e}): an absurd, "
                               "unprintable shape", self.genome)
        top = lr1.max() + lr2.max()
        if top > MAX_LOG_RADIUS or top < -MAX_LOG_RADIUS:
            raise InvalidShape(f"radius of order e^{top:.0f} is out of range", self.genome)
        return lr1, lr2

    def vertices(self, resolution=64) -> np.ndarray:
        """Return the ``U(V-1)+2`` vertices of :meth:`mesh` (rings south to north, then poles)."""
        lr1, lr2 = self._checked_log_radii(resolution)
        r1, r2 = np.exp(lr1), np.exp(lr2)
        theta, phi = _angles(resolution)
        phi = phi[1:-1]
        r2i = r2[1:-1]
        rc = (r2i * np.cos(phi))[:, None] * r1[None, :]
        ring = np.stack([rc * np.cos(theta)[None, :], rc * np.sin(theta)[None, :],
                         np.broadcast_to((r2i * np.sin(phi))[:, None], rc.shape)], axis=-1)
        # cos(±π/2) is 6e-17, not 0: put the poles exactly on the axis so they weld.
        poles = np.array([[0.0, 0.0, -r2[0]], [0.0, 0.0, r2[-1]]])
        return np.concatenate([ring.reshape(-1, 3), poles])

    def resolution_for(self, use: str = "mesh", **options):
        """Return how this shape is sampled for ``use``.

        ``"measure"``: ``(U, V)`` samples per factor for the formula measures' 1-D grids;
        ``"mesh"`` (``"render"``, ``"export"``: the same) the one mesh's
        :class:`~gielis.shapes.sampling.ProfileGrid` (see
        :func:`gielis.shapes.sampling.resolution_for` for the rules and ``options``).
        """
        return resolution_for(self, use, **options)

    def check(self, resolution=64) -> None:
        """Raise :class:`InvalidShape` where :meth:`mesh` on the same grid would, unmeshed.

        The radii checks of :meth:`mesh`, at a twelfth of its cost, for callers that need
        only to know whether the genome is a valid shape (formula-only measures). The
        mesh's volume test adds nothing once they pass: each of its triangles spans a
        positive solid angle at the origin and has positive radii, so every term of the
        signed volume is positive (no difference between the two over 20000 random and
        bound-pushed genomes of the five ranges, 2026-12-17; tests/evolve/test_evaluate.py
        holds 300 of them to it).

        Parameters
        ----------
        resolution : int or (int, int)
            The grid, as for :meth:`mesh`.
        """
        self._checked_log_radii(resolution)

    def mesh(self, resolution=64) -> trimesh.Trimesh:
        """Return a watertight, outward-wound triangle mesh on a U x V grid.

        ``resolution`` is N (U = V = N) or a pair ``(U, V)``, e.g. from
        :meth:`resolution_for`: U periodic longitudes, V-1 latitude rings and two poles,
        so ``U(V-1)+2`` vertices and ``2U(V-1)`` triangles (8064 at the default 64).

        Raises
        ------
        InvalidShape
            When the radii are non-finite, zero, or span more than ``1e9``.
        """
        verts = self.vertices(resolution)
        faces = sphere_faces(*grid_size(resolution))
        # Signed volume by the divergence theorem: cheaper than trimesh's full mass
        # properties, and what guards against a surface folded by rounding.
        a, b, c = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
        vol = float(np.einsum("ij,ij->", a, np.cross(b, c))) / 6.0
        if not np.isfinite(vol) or vol <= 0:
            raise InvalidShape(f"enclosed volume is {vol:.3g}, not positive", self.genome)
        # trimesh costs ~0.7 s to import: only meshing pays for it (not `gielis presets`).
        import trimesh
        return trimesh.Trimesh(verts, faces, process=False, validate=False)

    def describe(self) -> str:
        """Return the eight genes as ``name=value`` text."""
        return ", ".join(f"{g}={getattr(self, g):g}" for g in GENES)
