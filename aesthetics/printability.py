"""Will the shape print: checked at the size it will really be printed, each check a number.

Paper 001 lost its Table I run 5 to printing ("too big and becomes incomplete", long and
thin). :func:`printability` checks one mesh at its print size (millimetres) the way a maker's
slicer would see it, each check with a number, a threshold that is an option and a plain
reason:

- closed (watertight) and consistently wound, with a positive enclosed volume;
- fits the printer's build volume (a common 220 × 220 × 250 mm bed by default);
- thinnest wall against the nozzle width: the wall at each face is the distance along its
  inward normal to the opposite surface (trimesh's ray engine). A thin region shorter than
  ``tip_mm`` is a point or an edge the slicer rounds off; a longer one is a wall or a needle
  the nozzle cannot lay down;
- overhangs: the share of the surface tilted more than ``overhang_deg`` from vertical
  (facing down, off the plate), which would need supports, in each of six orientations on
  the plate (each axis up in turn); the best one is kept and named;
- stability in that orientation: the centre of mass must lie over the convex hull of the
  contact area (the points within ``layer_mm`` of the plate);
- one part: no loose bodies, none smaller than the nozzle.

What is ours: the six orientations, the thresholds and the reading of a thin region by its
length. Self-intersection is not checked (a gielis spherical product is star-shaped and
cannot cross itself; for user files it would need a mesh-boolean library).
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse
import trimesh
from scipy.sparse.csgraph import connected_components
from scipy.spatial import ConvexHull, QhullError, cKDTree

from gielis.shapes.printsize import PRINT_SIZE_MM, format_size, print_scale

from ._checks import check_mesh
from .meshfacts import MeshFacts, facts
from .registry import NotApplicable, register

__all__ = ["printability", "print_checks", "thinnest_wall", "wall_thickness", "verdict",
           "report_scores",
           "BUILD_VOLUME_MM", "NOZZLE_MM", "OVERHANG_DEG", "MAX_SUPPORT_SHARE", "LAYER_MM",
           "TIP_MM", "ORIENTATIONS"]

#: A common bed-slinger's build volume (Ender-3 class), mm.
BUILD_VOLUME_MM = (220.0, 220.0, 250.0)
#: The usual FDM nozzle width, mm.
NOZZLE_MM = 0.4
#: Walls tilted further than this from vertical (facing down) need supports.
OVERHANG_DEG = 45.0
#: The share of the surface that may need supports before the part does not pass. A sphere
#: needs them under 14.6 % of its surface (its cap within 45° of straight down).
MAX_SUPPORT_SHARE = 0.2
#: Layer height, mm: what lies this close to the plate touches it.
LAYER_MM = 0.2
#: A thin region shorter than this (mm) is a tip or an edge, not a wall.
TIP_MM = 1.0
#: The orientations tried on the plate: which model axis points up, and its name.
ORIENTATIONS = (((0, 0, 1), "+z up (as modelled)"), ((0, 0, -1), "-z up (upside down)"),
                ((1, 0, 0), "+x up"), ((-1, 0, 0), "-x up"),
                ((0, 1, 0), "+y up"), ((0, -1, 0), "-y up"))


def wall_thickness(mesh: trimesh.Trimesh) -> np.ndarray:
    """Wall thickness at every face, in the mesh's units: inf where the ray finds no wall.

    From just inside each face's centroid a ray goes along minus the face normal; the
    thickness is the distance to the first surface it meets (trimesh's ray intersector,
    Embree when installed). On a closed, outward-wound mesh this is the depth of material
    behind the face.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    """
    mesh = check_mesh(mesh)
    mf = facts(mesh)
    eps = 1e-7 * float(mesh.scale)
    ok = np.flatnonzero(mf.area > 0)
    out = np.full(len(mesh.faces), np.inf)
    origins = mf.centers[ok] - eps * mf.normals[ok]
    locs, ray, _ = mesh.ray.intersects_location(origins, -mf.normals[ok],
                                                multiple_hits=False)
    if len(ray):
        out[ok[ray]] = np.linalg.norm(locs - origins[ray], axis=1) + eps
    return out


def _components(n: int, pairs: np.ndarray) -> tuple[int, np.ndarray]:
    """Label the connected components of ``n`` nodes joined by ``pairs`` (scipy)."""
    g = scipy.sparse.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                                shape=(n, n))
    return connected_components(g, directed=False)


def _extent_per_label(points: np.ndarray, labels: np.ndarray, k: int) -> np.ndarray:
    """Longest bounding-box side of the points of each label 0..k-1."""
    if k == 1:
        return np.array([np.ptp(points, axis=0).max()])
    order = np.argsort(labels, kind="stable")
    starts = np.searchsorted(labels[order], np.arange(k))
    p = points[order]
    return (np.maximum.reduceat(p, starts) - np.minimum.reduceat(p, starts)).max(axis=1)


def _walls(mesh, mf: MeshFacts, s: float, nozzle: float, tip: float) -> tuple[float, float]:
    """(thinnest wall in mm, share of the surface in walls thinner than the nozzle).

    A face thinner than the nozzle counts when it lies further than ``tip / 2`` from any
    face that is not: deep inside a thin sheet or along a needle, not in the narrow band
    by a sharp edge or at a point, which the slicer rounds off.
    """
    t = wall_thickness(mesh) * s
    thin = t < nozzle
    if thin.any() and not thin.all():
        c = mf.centers * s
        far, _ = cKDTree(c[~thin]).query(c[thin], distance_upper_bound=tip / 2)
        tips = np.zeros(len(t), dtype=bool)
        tips[np.flatnonzero(thin)[~np.isinf(far)]] = True
        thin &= ~tips
    else:
        tips = np.zeros(len(t), dtype=bool)
    kept = t[~tips & np.isfinite(t)]
    wall = float(kept.min()) if kept.size else math.nan
    return wall, float(mf.area[thin].sum() / mf.area.sum())


def _orientations(v: np.ndarray, f: np.ndarray, mf: MeshFacts, overhang_deg: float,
                  layer: float) -> np.ndarray:
    """Share of the surface needing supports for each of :data:`ORIENTATIONS` (v in mm)."""
    up = np.array([u for u, _ in ORIENTATIONS], dtype=np.float64).T  # (3, 6)
    h = v @ up  # vertex heights per orientation
    base = h.min(axis=0)
    top_of_face = np.maximum(np.maximum(h[f[:, 0]], h[f[:, 1]]), h[f[:, 2]])
    down = -(mf.normals @ up)  # how much each face faces the plate
    over = (down > math.sin(math.radians(overhang_deg))) & (top_of_face > base + layer)
    return (mf.area @ over) / mf.area.sum()


def _stability(v: np.ndarray, com: np.ndarray, up: np.ndarray, layer: float) -> float:
    """Distance, mm, of the centre of mass inside the contact hull (negative: it tips over).

    The contact area is the convex hull of the vertices within ``layer`` of the plate. A
    part touching at a point or along a line has no area to stand on: it gives minus the
    distance to the nearest contact point, and at most -0 (it does not stand).
    """
    h = v @ up
    foot = v[h <= h.min() + layer]
    # an orthonormal basis of the plate
    a = np.eye(3)[int(np.argmin(np.abs(up)))]
    e1 = np.cross(up, a)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(up, e1)
    pts = np.column_stack([foot @ e1, foot @ e2])
    c = np.array([com @ e1, com @ e2])
    try:
        hull = ConvexHull(pts)
    except (QhullError, ValueError):  # fewer than three points, or all on one line
        return -max(float(np.sqrt(((pts - c) ** 2).sum(axis=1)).min()), 1e-9)
    # hull.equations: n·x + d <= 0 inside, n unit
    return float(-(hull.equations[:, :2] @ c + hull.equations[:, 2]).max())


def printability(mesh: trimesh.Trimesh, *, size_mm: float | None = PRINT_SIZE_MM,
                 units: str = "mm", build_volume: tuple[float, float, float] = BUILD_VOLUME_MM,
                 nozzle_mm: float = NOZZLE_MM, overhang_deg: float = OVERHANG_DEG,
                 max_support_share: float = MAX_SUPPORT_SHARE, layer_mm: float = LAYER_MM,
                 tip_mm: float = TIP_MM) -> dict:
    """Whether ``mesh`` prints at its print size, with a number and a reason per check.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    size_mm : float or None
        Print the longest bounding-box side at this many millimetres (default
        :data:`gielis.shapes.PRINT_SIZE_MM`, the size generated shapes are exported at);
        None checks the mesh at its own size, its coordinates read in ``units``.
    units : str
        ``"mm"``, ``"cm"``, ``"m"`` or ``"in"``: the unit of a mesh checked at its own size.
    build_volume : (3,) float
        Printer build volume, mm; the part must fit it in some axis order.
    nozzle_mm : float
        Nozzle width, mm: thinner walls and smaller parts cannot be laid down.
    overhang_deg : float
        Faces tilted further than this from vertical, facing down, need supports.
    max_support_share : float
        The largest share of the surface (0-1) that may need supports and still pass.
    layer_mm : float
        Layer height, mm: what lies this close to the plate touches it (contact area) and
        needs no support.
    tip_mm : float
        A region thinner than the nozzle but shorter than this is a tip or an edge the
        slicer rounds off, not a failing wall.

    Returns
    -------
    dict
        ``ok`` (bool: every check holds), ``badges`` (short text with the number of each
        failing check, e.g. ``"0.1 mm wall"``), ``reasons`` (a sentence each),
        ``verdict`` (one line, see :func:`verdict`), ``size_mm`` ((3,) extents at the print
        size, mm), ``checked_at`` (text of that), ``watertight``, ``winding_consistent``,
        ``volume_positive``, ``fits_build_volume``, ``stable`` (bools), ``volume_mm3``,
        ``wall_mm`` (thinnest wall that counts, mm; NaN for an open mesh), ``thin_share``,
        ``support_share`` (0-1, in the best orientation), ``orientation`` (its name),
        ``stability_mm`` (how far inside the contact hull the centre of mass lies, mm),
        ``parts`` (bodies), ``smallest_part_mm``, ``wall_ok``, ``supports_ok``,
        ``one_part`` (bools per check) and the thresholds used.

    Examples
    --------
    >>> import trimesh
    >>> printability(trimesh.creation.box(extents=(20, 20, 20)), size_mm=None)["ok"]
    True
    >>> printability(trimesh.creation.box(extents=(60, 22, 0.1)), size_mm=None)["badges"]
    ['0.1 mm wall']
    """
    mesh = check_mesh(mesh)
    bv = np.asarray(build_volume, dtype=np.float64)
    if bv.shape != (3,) or not np.all(bv > 0):
        raise ValueError(f"build_volume={build_volume!r} must be three positive lengths (mm)")
    for name, val in (("nozzle_mm", nozzle_mm), ("layer_mm", layer_mm), ("tip_mm", tip_mm)):
        if not val >= 0:
            raise ValueError(f"{name}={val} must be >= 0")
    if not 0 < overhang_deg < 90:
        raise ValueError(f"overhang_deg={overhang_deg} must be between 0 and 90")
    if not 0 <= max_support_share <= 1:
        raise ValueError(f"max_support_share={max_support_share} must be in [0, 1]")
    s = print_scale(mesh, size_mm=size_mm, units=units)
    v = np.asarray(mesh.vertices, dtype=np.float64) * s
    f = np.asarray(mesh.faces, dtype=np.int64)
    mf = facts(mesh)
    dims = np.ptp(v, axis=0)
    r = {"size_mm": [float(x) for x in dims], "checked_at": format_size(dims),
         "scale": float(s), "watertight": mf.watertight,
         "winding_consistent": mf.winding_consistent,
         "nozzle_mm": float(nozzle_mm), "overhang_deg": float(overhang_deg),
         "max_support_share": float(max_support_share),
         "build_volume_mm": [float(x) for x in bv]}
    closed = mf.watertight and mf.winding_consistent
    r["volume_mm3"] = mf.volume * s ** 3 if mf.watertight else math.nan
    r["volume_positive"] = bool(mf.watertight and r["volume_mm3"] > 0)
    r["fits_build_volume"] = bool(np.all(np.sort(dims) <= np.sort(bv) + 1e-9))
    _bodies(r, mesh, mf, v, nozzle_mm)
    if closed:
        r["wall_mm"], r["thin_share"] = _walls(mesh, mf, s, nozzle_mm, tip_mm)
    else:
        r["wall_mm"], r["thin_share"] = math.nan, math.nan
    shares = _orientations(v, f, mf, overhang_deg, layer_mm)
    com = r.pop("_com")
    if not r["volume_positive"]:
        com = v.mean(axis=0)
    r.update(_best_orientation(v, com, shares, layer_mm, max_support_share))
    r["badges"], r["reasons"] = _judge(r, closed, layer_mm, tip_mm)
    r["wall_ok"] = bool(closed and r["wall_mm"] >= nozzle_mm)
    r["supports_ok"] = bool(r["support_share"] <= max_support_share)
    r["one_part"] = bool(r["parts"] == 1 and not r["tiny_parts"])
    r["ok"] = not r["badges"]
    r["verdict"] = verdict(r)
    return r


def _bodies(r: dict, mesh, mf: MeshFacts, v: np.ndarray, nozzle: float) -> None:
    """Count the separate bodies (shells enclosing material) and the smallest one's size."""
    f = np.asarray(mesh.faces, dtype=np.int64)
    k, lab = _components(len(f), mf.adjacency)
    ext = _extent_per_label(v[f.reshape(-1)], np.repeat(lab, 3), k)
    # Signed volume per shell: an inner shell wound inward is a cavity, not a part.
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    tet = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    vol = np.bincount(lab, tet, minlength=k)
    # Centre of mass of a closed surface: the volume-weighted centroids of the tetrahedra
    # each face makes with the origin (trimesh's mass_properties also computes inertia).
    total = tet.sum()
    r["_com"] = ((a + b + c) * (tet / (4.0 * total))[:, None]).sum(axis=0) if total > 0 \
        else v.mean(axis=0)
    solid = vol >= 0 if not np.any(vol > 0) else vol > 0
    r["parts"] = int(np.count_nonzero(solid))
    r["smallest_part_mm"] = float(ext[solid].min()) if solid.any() else math.nan
    r["tiny_parts"] = int(np.count_nonzero(solid & (ext < nozzle)))


def _best_orientation(v, com, shares, layer, max_share) -> dict:
    """Pick the orientation that fails fewest checks, then one that stands, then least support.

    Ties keep the earlier one (as modelled first).
    """
    margins = np.array([_stability(v, com, np.asarray(u, dtype=np.float64), layer)
                        for u, _ in ORIENTATIONS])
    unstable = (margins < 0).astype(int)
    fails = (shares > max_share + 1e-12).astype(int) + unstable
    # Shares within 0.1 % are a tie (a sphere's differ by tessellation only).
    best = int(np.lexsort((np.arange(len(shares)), np.round(shares, 3), unstable, fails))[0])
    if fails[0] == 0:  # as modelled (and as exported) is good enough: keep it
        best = 0
    return {"orientation": ORIENTATIONS[best][1], "support_share": float(shares[best]),
            "stable": bool(margins[best] >= 0), "stability_mm": float(margins[best]),
            "as_modelled": {"support_share": float(shares[0]), "stable": bool(margins[0] >= 0),
                            "stability_mm": float(margins[0])},
            "support_shares": {name: float(x) for (_, name), x in
                               zip(ORIENTATIONS, shares, strict=True)}}


def _judge(r: dict, closed: bool, layer: float, tip: float) -> tuple[list[str], list[str]]:
    """Name the failed checks: a badge (short, with the number) and a reason (a sentence)."""
    badges, reasons = [], []

    def fail(badge: str, reason: str) -> None:
        badges.append(badge)
        reasons.append(reason)

    if not r["watertight"]:
        fail("open mesh", "the mesh is not watertight (it has holes or open edges)")
    if not r["winding_consistent"]:
        fail("bad winding", "face winding is inconsistent (some normals point the wrong way)")
    if r["watertight"] and not r["volume_positive"]:
        fail("inside-out", f"the enclosed volume is {r['volume_mm3']:.3g} mm³, not positive "
             "(the mesh is inside-out)")
    if not r["fits_build_volume"]:
        bv = r["build_volume_mm"]
        fail("too big", f"{r['checked_at']} does not fit the {format_size(bv)} build volume")
    noz = r["nozzle_mm"]
    if closed and r["wall_mm"] < noz:
        w = r["wall_mm"]
        fail(f"{w:.2g} mm wall", f"{w:.2g} mm wall, below the {noz:g} mm nozzle "
             f"({_pct(r['thin_share'])} of the surface is thinner than the nozzle over more "
             f"than {tip:g} mm)")
    if r["parts"] > 1:
        fail(f"{r['parts']} loose parts", f"{r['parts']} separate bodies: the print comes "
             "apart (join them or print them as separate objects)")
    if r["tiny_parts"]:
        fail("part below nozzle", f"a part {r['smallest_part_mm']:.2g} mm across, smaller "
             f"than the {noz:g} mm nozzle")
    share = r["support_share"]
    if share > r["max_support_share"]:
        pct = _pct(share, r["max_support_share"])
        fail(f"needs supports on {pct}",
             f"{pct} of the surface overhangs more than {r['overhang_deg']:g}° "
             f"and needs supports even in the best orientation ({r['orientation']}); at most "
             f"{_pct(r['max_support_share'])} passes")
    if not r["stable"]:
        fail("falls over", f"printed {r['orientation']} its centre of mass is not over the "
             f"area it stands on (within {layer:g} mm of the plate): it falls over")
    return badges, reasons


def _pct(x: float, limit: float | None = None) -> str:
    """``"38 %"``; one decimal where rounding would read as the limit, ``"<1 %"`` near 0."""
    if 0 < x < 0.005:
        return "<1 %"
    text = f"{x * 100:.0f} %"
    if limit is not None and text == f"{limit * 100:.0f} %":
        text = f"{x * 100:.1f} %"
    return text


def verdict(report: dict) -> str:
    """One line for a printability report: ``"passes at 60 × 60 × 44 mm"`` or the badges.

    A part that passes only in another orientation than as modelled says which.

    Parameters
    ----------
    report : dict
        A :func:`printability` report (or one read back with ``ok``, ``badges`` and
        ``checked_at``).
    """
    at = report.get("checked_at")
    where = f" at {at}" if at else ""
    if report.get("ok"):
        o = report.get("orientation")
        turn = f" printed {o}" if o and o != ORIENTATIONS[0][1] else ""
        return f"passes{turn}{where}"
    badges = report.get("badges") or ["does not pass"]
    return ", ".join(badges) + where


def report_scores(report: dict) -> dict[str, float]:
    """Turn a :func:`printability` report into the :func:`print_checks` numbers.

    Parameters
    ----------
    report : dict
        A report from :func:`printability`.
    """
    return {"print_ok": float(report["ok"]),
            "printable_basic": float(report["watertight"] and report["winding_consistent"]
                                     and report["volume_positive"]),
            "watertight": float(report["watertight"]),
            "winding_consistent": float(report["winding_consistent"]),
            "volume_positive": float(report["volume_positive"]),
            "wall_mm": float(report["wall_mm"]),
            "support_share": float(report["support_share"]),
            "stable": float(report["stable"]), "parts": float(report["parts"])}


@register("print_checks", direction="maximize", range=(0.0, math.inf), needs=("mesh",),
          outputs=("print_ok", "printable_basic", "watertight", "winding_consistent",
                   "volume_positive", "wall_mm", "support_share", "stable", "parts"),
          output_directions={"support_share": "minimize", "parts": "minimize"},
          default=True)
def print_checks(mesh: trimesh.Trimesh, *, size_mm: float | None = PRINT_SIZE_MM,
                 units: str = "mm", nozzle_mm: float = NOZZLE_MM,
                 overhang_deg: float = OVERHANG_DEG,
                 max_support_share: float = MAX_SUPPORT_SHARE) -> dict[str, float]:
    """Score the print checks as numbers an evolution can constrain or optimize.

    ``print_ok`` is 1 when the shape passes every check of :func:`printability` at the
    print size (by default the size generated shapes are exported at), 0 otherwise:
    maximize it, or use it as a constraint. ``printable_basic`` is 1 when the surface is
    closed, consistently wound and encloses a positive volume (1 is better; so are
    ``watertight``, ``winding_consistent``, ``volume_positive``). ``wall_mm`` is the
    thinnest wall in mm (maximize; NaN for an open mesh), ``support_share`` the share of the
    surface (0-1) needing supports in the best orientation (minimize), ``stable`` 1 when
    the part stands in that orientation, ``parts`` the number of separate bodies (1 is
    best).

    Parameters
    ----------
    mesh : trimesh.Trimesh
    size_mm, units, nozzle_mm, overhang_deg, max_support_share
        As in :func:`printability`.

    Returns
    -------
    dict
        The outputs above as floats.

    References
    ----------
    Paper 001 §IV (a best shape that could not be printed). The checks and thresholds are
    ours, after common FDM practice (0.4 mm nozzle, 45° overhangs).

    Examples
    --------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> sheet = trimesh.creation.box(extents=(60, 22, 0.1))
    >>> print_checks(sheet)["print_ok"] < print_checks(box)["print_ok"]
    True
    """
    return report_scores(printability(mesh, size_mm=size_mm, units=units, nozzle_mm=nozzle_mm,
                                      overhang_deg=overhang_deg,
                                      max_support_share=max_support_share))


@register("thinnest_wall", direction="maximize", range=(0.0, math.inf), needs=("mesh",),
          outputs=("thinnest_wall_mm",))
def thinnest_wall(mesh: trimesh.Trimesh, *, size_mm: float | None = PRINT_SIZE_MM,
                  units: str = "mm") -> float:
    """Measure the thinnest wall anywhere on the surface, mm, tips and edges included.

    The minimum of :func:`wall_thickness` over all faces at the print size; unlike
    ``wall_mm`` of :func:`print_checks` it does not discount short thin tips, so a sharp
    point reads near 0. Higher is sturdier.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    size_mm, units
        As in :func:`printability`.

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
    >>> thinnest_wall(thin) < thinnest_wall(trimesh.creation.box())
    True
    """
    mesh = check_mesh(mesh)
    if not facts(mesh).watertight:
        raise NotApplicable("the mesh is not watertight: wall thickness is undefined")
    t = wall_thickness(mesh)
    t = t[np.isfinite(t)]
    if not t.size:
        raise NotApplicable("no ray found an opposite wall")
    return float(t.min() * print_scale(mesh, size_mm=size_mm, units=units))
