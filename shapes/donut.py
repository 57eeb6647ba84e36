"""HE_Mesh's ``HEC_SuperDuper`` donut: the shape of paper 000's interactive experiment."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import TYPE_CHECKING

import numpy as np

from ._params import check_genes, number
from .errors import InvalidShape, ParameterError
from .superformula import log_superformula
from .supershape import MAX_LOG_RADIUS
from .topology import grid_faces

if TYPE_CHECKING:  # for annotations only; mesh() imports it when it runs
    import trimesh

__all__ = ["Donut", "DONUT_GENES"]

#: The 13 evolved parameters of paper 000's Experiment 3 (u_wrap/v_wrap are fixed booleans).
DONUT_GENES = ("m1", "n11", "n12", "n13", "m2", "n21", "n22", "n23", "t", "c", "U", "V", "R")


@dataclass(frozen=True)
class Donut:
    """The superformula "donut" of HE_Mesh's ``HEC_SuperDuper.setDonutParameters``.

    HE_Mesh's parameter array is m1, n11, n12, n13, m2, n21, n22, n23, t1, t2, d1, d2,
    c1, c2, c3; the donut sets t1 = ``t``, t2 = d1 = d2 = 0, c1 = 1, c2 = 2, c3 = ``c``
    and a = b = 1. With u = i/U, v = j/V:
    θ = (-π + 2πu)c1, φ = (-π/2 + πv)c2, φ2 = φ + c3·θ and

        x = R r1(θ)(t1 + r2(φ) cos φ2) sin θ
        y = R r1(θ)(t1 + r2(φ) cos φ2) cos θ
        z = R r2(φ) sin φ2.

    Its 15 parameters are the 10 shape values above (8 genes, ``t``, ``c``), the grid
    ``U`` and ``V``, the radius ``R`` and the booleans ``u_wrap``/``v_wrap``. With both
    wraps on the grid is glued into a closed torus (Euler characteristic 0); the seam is
    geometrically closed when the twist ``c`` is a whole number.

    Examples
    --------
    >>> d = Donut(m1=4, n11=2, n12=2, n13=2, m2=4, n21=2, n22=2, n23=2, t=2, c=0)
    >>> d.mesh().euler_number
    0
    """

    m1: float
    n11: float
    n12: float
    n13: float
    m2: float
    n21: float
    n22: float
    n23: float
    t: float = 2.0
    c: float = 0.0
    U: int = 64
    V: int = 32
    R: float = 1.0
    u_wrap: bool = True
    v_wrap: bool = True

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name in ("u_wrap", "v_wrap"):
                object.__setattr__(self, f.name, bool(v))
                continue
            v = number(f.name, v)
            if f.name in ("U", "V"):
                if v != round(v) or v < 3:
                    raise ParameterError(f"{f.name}={v:g} is out of range: a whole number >= 3")
                v = int(v)
            object.__setattr__(self, f.name, v)
        check_genes(self, positive=("R",))

    @property
    def genome(self) -> dict[str, float]:
        """The 13 evolved parameters."""
        return {g: getattr(self, g) for g in DONUT_GENES}

    def to_dict(self) -> dict:
        """Return every parameter, wrap flags included, as a dict."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> Donut:
        """Build a donut from a dict of parameters; unknown names raise ParameterError."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ParameterError(f"unknown donut parameter {unknown[0]!r}; parameters are "
                                 f"{', '.join(DONUT_GENES)}, u_wrap, v_wrap")
        return cls(**d)

    def vertices(self) -> np.ndarray:
        """Return the grid's vertices, U·V of them with both wraps on (u-major order)."""
        u_n, v_n = self.U, self.V
        nu = u_n if self.u_wrap else u_n + 1
        nv = v_n if self.v_wrap else v_n + 1
        uu = np.arange(nu) / u_n
        vv = np.arange(nv) / v_n
        theta = -np.pi + 2.0 * np.pi * uu  # c1 = 1
        phi = (-np.pi / 2 + np.pi * vv) * 2.0  # c2 = 2
        lr1 = log_superformula(theta, self.m1, self.n11, self.n12, self.n13)
        lr2 = log_superformula(phi, self.m2, self.n21, self.n22, self.n23)
        for name, lr in (("r1", lr1), ("r2", lr2)):
            if not np.all(np.isfinite(lr)):
                raise InvalidShape(f"radius {name} is non-finite somewhere on the grid",
                                   self.genome)
            if np.abs(lr).max() > MAX_LOG_RADIUS:
                raise InvalidShape(f"radius {name} is out of range (|log r| up to "
                                   f"{np.abs(lr).max():.0f})", self.genome)
        r1 = np.exp(lr1)[:, None]
        r2 = np.exp(lr2)[None, :]
        th = theta[:, None]
        phi2 = phi[None, :] + self.c * th
        ring = self.R * r1 * (self.t + r2 * np.cos(phi2))
        x = ring * np.sin(th)
        y = ring * np.cos(th)
        z = np.broadcast_to(self.R * r2 * np.sin(phi2), x.shape)
        return np.stack([x, y, z], axis=-1).reshape(-1, 3)

    def mesh(self, resolution: int | None = None) -> trimesh.Trimesh:
        """Return the donut as a triangle mesh (2UV triangles); a closed torus when both wrap.

        Parameters
        ----------
        resolution : None
            Accepted so that every shape kind meshes as ``shape.mesh(resolution)``; the
            donut's grid is part of its genome (``U``, ``V``: paper 000's second objective is
            their sum), so any value is ignored.
        """
        verts = self.vertices()
        faces = grid_faces(self.U, self.V, self.u_wrap, self.v_wrap)
        # trimesh costs ~0.7 s to import: only meshing pays for it (not `gielis presets`).
        import trimesh
        mesh = trimesh.Trimesh(verts, faces, process=False, validate=False)
        if self.u_wrap and self.v_wrap:
            # Orientation follows the sign of (t + r2 cos φ2); flip so the torus faces out.
            if mesh.volume < 0:
                mesh.invert()
        return mesh

    def describe(self) -> str:
        """Return the 13 evolved parameters as ``name=value`` text."""
        return ", ".join(f"{g}={getattr(self, g):g}" for g in DONUT_GENES)
