"""Can the shape be 3D-printed: closed, consistently wound, positive volume, fits, thick enough.

Paper 001 lost its Table I run 5 to this: "too big and becomes incomplete", long and thin.
The checks here run on the mesh scaled so its longest bounding-box side is ``size_mm``.
Self-intersection is not checked (a gielis spherical product is star-shaped and cannot
cross itself; for user files it would need a mesh-boolean library).
"""

from __future__ import annotations

import numpy as np
import trimesh

from ._checks import check_mesh
from .meshfacts import facts
from .registry import NotApplicable, register

__all__ = ["printability", "wall_thickness", "print_checks", "thinnest_wall"]

SIZE_MM = 100.0
BUILD_VOLUME_MM = (200.0, 200.0, 200.0)
MIN_WALL_MM = 1.0
N_RAYS = 512


def _ray_hits(origins: np.ndarray, dirs: np.ndarray, tris: np.ndarray,
              chunk: int = 64) -> np.ndarray:
    """Distance along each ray to its nearest triangle hit (Möller-Trumbore), inf if none."""
    v0 = tris[:, 0]
    e1 = tris[:, 1] - v0
    e2 = tris[:, 2] - v0
    out = np.full(len(origins), np.inf)
    for s in range(0, len(origins), chunk):
        o, d = origins[s:s + chunk, None, :], dirs[s:s + chunk, None, :]
        p = np.cross(d, e2[None])
        det = np.einsum("rfk,fk->rf", p, e1)
        ok = np.abs(det) > 1e-14
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tv = o - v0[None]
        u = np.einsum("rfk,rfk->rf", tv, p) * inv
        q = np.cross(tv, e1[None])
        v = np.einsum("rk,rfk->rf", d[:, 0], q) * inv
        t = np.einsum("fk,rfk->rf", e2, q) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
        out[s:s + chunk] = np.where(hit, t, np.inf).min(axis=1)
    return out


def wall_thickness(mesh: trimesh.Trimesh, *, n_rays: int = N_RAYS, seed: int = 0) -> np.ndarray:
    """Wall thickness at ``n_rays`` area-weighted surface samples, in the mesh's units.

    From each sample a ray goes inward (along minus the face normal) from just inside the
    surface; the thickness is the distance to the first surface it meets. Samples are face
    centroids drawn with probability proportional to area from ``numpy.random.default_rng
    (seed)``, so the estimate is reproducible. All rays against all triangles, vectorized.
    """
    mesh = check_mesh(mesh)
    rng = np.random.default_rng(seed)
    mf = facts(mesh)
    w = mf.area / mf.area.sum()
    idx = rng.choice(len(mesh.faces), size=min(int(n_rays), int(np.count_nonzero(w))),
                     replace=False, p=w)
    normals = mf.normals[idx]
    eps = 1e-6 * float(mesh.scale)
    origins = mf.centers[idx] - eps * normals
    tris = np.asarray(mesh.vertices, dtype=np.float64)[mesh.faces]
    return _ray_hits(origins, -normals, tris) + eps


def printability(mesh: trimesh.Trimesh, *, size_mm: float = SIZE_MM,
                 build_volume: tuple[float, float, float] = BUILD_VOLUME_MM,
                 min_wall_mm: float = MIN_WALL_MM, n_rays: int = N_RAYS) -> dict:
    """A small report on whether ``mesh`` prints at ``size_mm`` (its longest side).

    Parameters
    ----------
    mesh : trimesh.Trimesh
    size_mm : float
        Print size of the longest bounding-box side, millimetres.
    build_volume : (3,) float
        Printer build volume, mm; the scaled box must fit it in some axis order.
    min_wall_mm : float
        Thinnest wall the printer makes reliably (about 1 mm for FDM).
    n_rays : int
        Surface samples for the thinnest-wall estimate (0 skips it).

    Returns
    -------
    dict
        ``ok`` (bool), ``reasons`` (list of str, empty when ok), ``watertight``,
        ``winding_consistent``, ``volume_positive``, ``fits_build_volume`` (bools),
        ``size_mm`` ((3,) list, the scaled extents) and ``thinnest_wall_mm`` (float, NaN when
        not estimated, an estimate from ``n_rays`` samples: see :func:`wall_thickness`).

    Examples
    --------
    >>> import trimesh
    >>> printability(trimesh.creation.box())["ok"]
    True
    >>> printability(trimesh.creation.box(extents=(1, 1, 0.001)))["ok"]
    False
    """
    mesh = check_mesh(mesh)
    size_mm = float(size_mm)
    bv = np.asarray(build_volume, dtype=np.float64)
    if not size_mm > 0:
        raise ValueError(f"size_mm={size_mm} must be > 0")
    if bv.shape != (3,) or np.any(bv <= 0):
        raise ValueError(f"build_volume={build_volume!r} must be three positive lengths (mm)")
    if not min_wall_mm >= 0:
        raise ValueError(f"min_wall_mm={min_wall_mm} must be >= 0")
    reasons = []
    v = np.asarray(mesh.vertices, dtype=np.float64)
    ext = v.max(axis=0) - v.min(axis=0)
    scale = size_mm / float(ext.max()) if ext.max() > 0 else np.nan
    dims = ext * scale
    mf = facts(mesh)
    watertight = mf.watertight
    winding = mf.winding_consistent
    vol = mf.volume if watertight else float("nan")
    positive = bool(watertight and vol > 0)
    fits = bool(np.all(np.sort(dims) <= np.sort(bv) + 1e-9))
    if not watertight:
        reasons.append("the mesh is not watertight (it has holes or open edges)")
    if not winding:
        reasons.append("face winding is inconsistent (some normals point the wrong way)")
    if watertight and not positive:
        reasons.append(f"enclosed volume is {vol:.3g}, not positive (inside-out?)")
    if not fits:
        reasons.append(f"{dims[0]:.0f} x {dims[1]:.0f} x {dims[2]:.0f} mm does not fit the "
                       f"{bv[0]:.0f} x {bv[1]:.0f} x {bv[2]:.0f} mm build volume")
    wall = float("nan")
    if n_rays and watertight:
        th = wall_thickness(mesh, n_rays=n_rays)
        th = th[np.isfinite(th)]
        if th.size:
            wall = float(th.min() * scale)
            if wall < min_wall_mm:
                reasons.append(f"thinnest wall ≈ {wall:.2f} mm at {size_mm:g} mm size, below "
                               f"{min_wall_mm:g} mm")
    return {"ok": not reasons, "reasons": reasons, "watertight": watertight,
            "winding_consistent": winding, "volume_positive": positive,
            "fits_build_volume": fits, "size_mm": [float(x) for x in dims],
            "thinnest_wall_mm": wall}


@register("print_checks", direction="maximize", range=(0.0, 1.0), needs=("mesh",),
          outputs=("printable_basic", "watertight", "winding_consistent", "volume_positive"),
          default=True)
def print_checks(mesh: trimesh.Trimesh) -> dict[str, float]:
    """The cheap printability checks as 0/1 numbers: closed, consistently wound, positive.

    ``printable_basic`` is 1 when all three hold. 1 is better. The build volume always fits
    at the default print size; see :func:`printability` for the full report.

    Returns
    -------
    dict
        ``printable_basic``, ``watertight``, ``winding_consistent``, ``volume_positive``:
        each 0 or 1, maximize.

    References
    ----------
    Paper 001 §IV (a best shape that could not be printed).

    Examples
    --------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> open_box = trimesh.Trimesh(box.vertices, box.faces[:-1])
    >>> print_checks(open_box)["printable_basic"] < print_checks(box)["printable_basic"]
    True
    """
    r = printability(mesh, n_rays=0)
    return {"printable_basic": float(r["watertight"] and r["winding_consistent"]
                                     and r["volume_positive"]),
            "watertight": float(r["watertight"]),
            "winding_consistent": float(r["winding_consistent"]),
            "volume_positive": float(r["volume_positive"])}


@register("thinnest_wall", direction="maximize", range=(0.0, np.inf), needs=("mesh",),
          outputs=("thinnest_wall_mm",))
def thinnest_wall(mesh: trimesh.Trimesh, *, size_mm: float = SIZE_MM,
                  n_rays: int = N_RAYS) -> float:
    """Estimated thinnest wall, mm, with the longest side printed at ``size_mm`` (100 mm).

    The minimum over :func:`wall_thickness` at ``n_rays`` area-weighted samples; an
    estimate (an upper bound on the true minimum). Higher is sturdier; under about 1 mm an
    FDM print fails. Costly (all rays against all triangles): not in the default set.

    Returns
    -------
    float
        ``thinnest_wall_mm`` in [0, inf); higher is sturdier.

    References
    ----------
    Paper 001 §IV (Table I run 5: long and thin, could not be printed).

    Examples
    --------
    >>> import trimesh
    >>> thin = trimesh.creation.box(extents=(1, 1, 0.01))
    >>> thinnest_wall(thin, n_rays=64) < thinnest_wall(trimesh.creation.box(), n_rays=64)
    True
    """
    mesh = check_mesh(mesh)
    if not facts(mesh).watertight:
        raise NotApplicable("the mesh is not watertight: wall thickness is undefined")
    r = printability(mesh, size_mm=size_mm, n_rays=n_rays)
    return r["thinnest_wall_mm"]
