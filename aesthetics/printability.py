"""Will the shape print: checked at the size it will really be printed, each check a number.

Paper 001 lost its Table I run 5 to printing ("too big and becomes incomplete", long and
thin). :func:`printability` checks one mesh at its print size (millimetres) the way a maker's
slicer would see it, each check with a number, a threshold that is an option and a plain
reason:

- closed (watertight) and consistently wound, with a positive enclosed volume;
- fits the printer's build volume (a common 220 × 220 × 250 mm bed by default);
- walls as the print lays them down: the material behind each face is measured along its
  inward normal to the opposite surface (trimesh's ray engine); in an orientation on the
  plate a layer cuts that slab to a width the nozzle must draw (``nozzle_mm``) and along
  the build axis it must be at least one layer tall (``layer_mm``), so a flat 0.2 mm plate
  prints and the same plate standing does not. A thin region shorter than ``tip_mm`` is a
  point or an edge the slicer rounds off; a longer one is a wall, a sheet or a needle.
  What fails is what the slicer would not lay, over ``max_lost_volume`` of the part: the
  walls narrower than the nozzle (which it drops: a thin tip costs little) and the rounded
  edges of its perimeters (:data:`ROUNDED_EDGE` layers deep over the side: a part under
  ~2 mm across);
- overhangs: the share of the surface tilted more than ``overhang_deg`` from vertical
  (facing down, off the plate), which would need supports, in each of six orientations on
  the plate (each axis up in turn; the columns under those faces rank them); the best one
  is kept and named, and in it the supports a slicer lays are grown on the part cut into
  layers (:mod:`gielis.aesthetics.layers`, calibrated against PrusaSlicer), downward tips
  included, against ``max_support_volume``;
- stability in that orientation: the centre of mass must lie over the convex hull of the
  first layer (the section half a layer over the plate, where a slicer cuts it), whose
  loops narrower than ``foot_mm`` lay nothing: a part touching the plate only at points or
  knife edges does not stand (PrusaSlicer: "no extrusions in the first layer");
- one part: no loose bodies, none smaller than the nozzle. Closed shells that overlap or
  lie inside one another are one body, as a slicer unions them;
- a file checked at its own size that is implausibly small in its unit gets the unit it is
  likely drawn in (``likely_units``, see :func:`gielis.shapes.likely_units`).

What is ours: the six orientations, the thresholds and the reading of a thin region by its
length. Self-intersection is not checked (a gielis spherical product is star-shaped and
cannot cross itself; for user files it would need a mesh-boolean library).
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np
import scipy.sparse
import trimesh
from scipy.sparse.csgraph import connected_components
from scipy.spatial import ConvexHull, QhullError, cKDTree

from gielis.shapes.printsize import PRINT_SIZE_MM, format_size, likely_units, print_scale

from . import layers
from ._checks import check_mesh
from .meshfacts import MeshFacts, facts
from .registry import NotApplicable, register

__all__ = ["printability", "print_checks", "thinnest_wall", "wall_thickness", "verdict",
           "report_scores", "as_printed",
           "BUILD_VOLUME_MM", "NOZZLE_MM", "OVERHANG_DEG", "MAX_SUPPORT_SHARE", "LAYER_MM",
           "TIP_MM", "ORIENTATIONS", "MAX_SUPPORT_VOLUME", "FOOT_NOZZLES", "FOOT_INSET_NOZZLES",
           "MAX_LOST_VOLUME", "ROUNDED_EDGE"]

#: A common bed-slinger's build volume (Ender-3 class), mm.
BUILD_VOLUME_MM = (220.0, 220.0, 250.0)
#: The usual FDM nozzle width, mm.
NOZZLE_MM = 0.4
#: Walls tilted further than this from vertical (facing down) need supports.
OVERHANG_DEG = 45.0
#: The share of the surface that may need supports before the part does not pass. A sphere
#: needs them under 14.6 % of its surface (its cap within 45° of straight down).
MAX_SUPPORT_SHARE = 0.2
#: The largest support volume, as a share of the part's volume, that passes: the supports
#: a slicer lays (:func:`gielis.aesthetics.layers.support_laid_mm3`, calibrated against
#: PrusaSlicer in benchmarks/bench_slicer_calibration.py, where "needs supports" is the
#: slicer's supports over 10 % of the part). A 30 mm sphere: PrusaSlicer lays 6.4 %.
MAX_SUPPORT_VOLUME = 0.1
#: The largest share of its volume a part may lose in the slicer and pass: walls thinner
#: than the nozzle in the layer plane (dropped) and the rounded edges of the perimeters
#: (:data:`ROUNDED_EDGE` layers deep over the part's side). The calibration's 5 %.
MAX_LOST_VOLUME = 0.05
#: The depth, in layer heights, a perimeter's rounded edge leaves unfilled over a part's
#: side: an extrusion ``h`` tall has semicircular sides, ``h²/2 - πh²/8`` short of a square
#: edge per layer of height ``h``: ``h (1/2 - π/8)``, 0.021 mm at 0.2 mm layers. A part
#: under ~2 mm across loses over 5 % to it (PrusaSlicer: a 2 mm needle lays 93 %, a 2 mm
#: cube 94 %, a 0.8 mm one 89 %).
ROUNDED_EDGE = 0.5 - math.pi / 8
#: Layer height, mm: what lies this close to the plate touches it.
LAYER_MM = 0.2
#: A thin region shorter than this (mm) is a tip or an edge, not a wall.
TIP_MM = 1.0
#: A first-layer loop narrower than this many nozzle widths (as ``4 area / length``: a
#: disc's diameter, twice a strip's width) lays nothing. PrusaSlicer 2.5 with gielis's
#: profile refuses ("no extrusions in the first layer") a cone on its tip whose first
#: layer is a 0.275 mm disc and slices a 0.30 mm one; slices a wedge on its edge whose
#: first layer is a 0.2 mm strip (0.4 here) but refused shapes of a default run standing on
#: two lens-shaped slivers of 0.18 and 0.42 here, and sliced two on slivers of 0.64 and
#: 0.90 (0.4 mm nozzle): 0.5 mm is the safe side.
FOOT_NOZZLES = 1.25
#: In the orientation kept, the first layer's section (on a 0.05 mm raster) must keep some
#: area when this many nozzle widths are taken off its outline, or the part does not
#: stand: a slicer draws its first perimeter half an extrusion inside the outline, and a
#: region too narrow for it lays nothing. Against PrusaSlicer on the calibration corpus
#: (303 shapes sliced or refused for their first layer), with 0.15 mm (0.375 widths of the
#: 0.4 mm nozzle): 106 of the 109 it refuses lay nothing and 175 of the 194 it slices lay
#: something (the loops' width rule alone: 49 and 183; 0.1 mm: 94 and 190). It is the side
#: that keeps a run's final set on the plate.
FOOT_INSET_NOZZLES = 0.375
#: The orientations tried on the plate: which model axis points up, and its name.
ORIENTATIONS = (((0, 0, 1), "+z up (as modelled)"), ((0, 0, -1), "-z up (upside down)"),
                ((1, 0, 0), "+x up"), ((-1, 0, 0), "-x up"),
                ((0, 1, 0), "+y up"), ((0, -1, 0), "-y up"))
#: Each orientation's up axis (0, 1, 2) and its sign, for work done per axis.
_AXIS = np.array([int(np.flatnonzero(u)[0]) for u, _ in ORIENTATIONS])
_SIGN = np.array([float(sum(u)) for u, _ in ORIENTATIONS])
#: Each orientation's up vector, (6, 3).
_UP = np.array([u for u, _ in ORIENTATIONS], dtype=np.float64)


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
    ok = np.flatnonzero(mf.area > 0)
    out = np.full(len(mesh.faces), np.inf)
    out[ok] = _depth(mesh, mf, ok, -mf.normals[ok])
    return out


def _depth(mesh, mf: MeshFacts, faces: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """Return the distance from each face's centroid along its direction to the surface.

    ``directions`` holds one unit vector per face of ``faces`` (into the material, or
    away from it); the distance is to the first surface the ray meets, inf where it meets
    none, in the mesh's units.
    """
    eps = 1e-7 * float(mesh.scale)
    out = np.full(len(faces), np.inf)
    origins = mf.centers[faces] + eps * directions
    # The first face each ray meets (the ray engine's own answer, no locations), then
    # where it meets that face's plane, as trimesh's intersects_location finds it (and
    # with its test for a ray along the plane), from the normals the facts already hold.
    tri, ray = mesh.ray.intersects_id(origins, directions, multiple_hits=False)
    if len(ray):
        o, d, n = origins[ray], directions[ray], mf.normals[tri]
        v0 = np.asarray(mesh.vertices, dtype=np.float64)[np.asarray(mesh.faces)[tri, 0]]
        across = np.einsum("ij,ij->i", d, n)
        hit = np.abs(across) > 1e-5
        dist = np.einsum("ij,ij->i", v0[hit] - o[hit], n[hit]) / across[hit]
        out[ray[hit]] = np.linalg.norm(d[hit] * dist[:, None], axis=1) + eps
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


def _walls(mesh, mf: MeshFacts, s: float, nozzle: float, layer: float, tip: float,
           buried: np.ndarray | None = None, volume: float = math.nan):
    """Per orientation: the walls, and what of the volume the slicer would not lay.

    The wall in the layer plane, the thickness along the build axis, the thin share, and
    the shares of ``volume`` (mm³) dropped and lost to rounded edges.

    The material behind a face is a slab ``t`` deep along its normal (:func:`wall_thickness`).
    With the build axis ``up`` and the normal's vertical part ``cos`` (horizontal part
    ``sin``), a layer cuts that slab ``t / sin`` wide, which the nozzle must lay down, and the
    slab is ``t / |cos|`` tall along the build axis, which must hold a layer: a flat 0.2 mm
    plate is one layer, a vertical one a wall no 0.4 mm nozzle draws. A sheet on the plate
    (its faces within a layer of it) and at least half a layer thick is not thin along the
    build axis: the slicer cuts its first layer half a layer up and lays all of it there as
    one layer (PrusaSlicer lays a 0.1 mm plate as a 0.2 mm one, and nothing of a 0.09 mm
    one), and its thickness is that layer's (:func:`_first_layer_sheets`). A face thin
    either way counts when it lies further than ``tip / 2`` from any face with a nozzle's
    depth behind it: deep inside a thin sheet or along a needle, not in the narrow band by
    a sharp edge or at a point, which the slicer rounds off.

    What the slicer loses: every slab too narrow for the nozzle in the layer plane, tips
    too (``area × t / 2`` each: the slab's half that is behind its face), and the rounded
    edges of the perimeters, :data:`ROUNDED_EDGE` layers deep over the side (each face's
    area times the horizontal part of its normal). Together at most the whole volume.

    Returns
    -------
    wall, thick, share, dropped, rounded : (6,) float arrays, one per :data:`ORIENTATIONS`
        (mm, mm, 0-1, share of ``volume``, share of ``volume``)
    """
    t = wall_thickness(mesh) * s
    # An orientation's |cos| is that of its axis, whichever way up: work per axis (3
    # columns, not 6) and give each orientation its axis's column (exactly the same values).
    cos = np.abs(mf.normals)  # (faces, 3): |n . axis|
    sin = np.sqrt(np.clip(1.0 - cos ** 2, 0.0, 1.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        w_xy = np.where(sin > 1e-9, t[:, None] / sin, np.inf)
        w_z = np.where(cos > 1e-9, t[:, None] / cos, np.inf)
    thin = (w_xy < nozzle) | (w_z < layer * (1 - 1e-9))  # (faces, 3)
    # A slab at least a nozzle deep along its normal is thick in every orientation (its
    # layer-plane width and build-axis depth are no smaller, and a layer is no taller than
    # the nozzle is wide); a thin face near one is a tip or an edge.
    deep = t >= nozzle
    tips = np.zeros(len(t), dtype=bool)
    if deep.any() and not deep.all():
        c = mf.centers * s
        far, _ = cKDTree(c[deep]).query(c[~deep], distance_upper_bound=tip / 2)
        tips[np.flatnonzero(~deep)[~np.isinf(far)]] = True
    tips = tips[:, None] & thin
    if buried is not None:  # inside another shell of a union: its ray meets that shell
        tips |= buried[:, None]
    area = mf.area * (s * s)
    slab = area * np.where(np.isfinite(t), t, 0.0) / 2.0
    narrow = w_xy < nozzle
    if buried is not None:  # inside another shell: no wall of the union
        narrow &= ~buried[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        dropped = (slab @ narrow)[_AXIS] / volume
        rounded = ROUNDED_EDGE * layer * (area @ sin)[_AXIS] / volume
        dropped = np.minimum(dropped, 1.0)
        rounded = np.minimum(rounded, 1.0 - dropped)
    thin &= ~tips
    kept = ~tips & np.isfinite(t)[:, None]
    wall = np.where(kept, w_xy, np.inf).min(axis=0, initial=np.inf)[_AXIS]
    thick = np.where(kept, w_z, np.inf).min(axis=0, initial=np.inf)[_AXIS]
    share = (mf.area @ thin[:, _AXIS]) / mf.area.sum()
    _first_layer_sheets(thick, share, mesh, mf, s, layer, nozzle, w_xy, w_z, thin, tips, kept)
    return wall, thick, share, dropped, rounded


def _first_layer_sheets(thick, share, mesh, mf, s, layer, nozzle, w_xy, w_z, thin, tips,
                        kept) -> None:
    """Count a sheet on the plate at least half a layer thick as the layer laid there.

    A sheet thinner than a layer along the build axis is laid as a whole layer or not at
    all, as the layers' mid-planes fall; on the plate the first layer, cut half a layer
    up, lays all of one at least that thick. Corrects ``thick`` and ``share`` (per
    orientation, in place) for the orientations with such faces within a layer of the
    plate (few faces, so this looks only at them).
    """
    half = kept & (w_z < layer * (1 - 1e-9)) & (w_z >= layer / 2 * (1 - 1e-9))  # (faces, 3)
    sheet = np.flatnonzero(half.any(axis=1))
    if not len(sheet):
        return
    v = np.asarray(mesh.vertices, dtype=np.float64) * s
    low = np.where(_SIGN > 0, v.min(axis=0)[_AXIS], -v.max(axis=0)[_AXIS])
    top = (v[np.asarray(mesh.faces)[sheet]] @ _UP.T).max(axis=1)  # (sheet faces, 6)
    on_plate = top - low <= layer * (1 + 1e-9)
    for o, a in enumerate(_AXIS):
        laid = sheet[on_plate[:, o] & half[sheet, a]]
        if not len(laid):
            continue
        wz = w_z[:, a].copy()
        wz[laid] = layer  # as thick as the layer that lays it
        thick[o] = np.where(kept[:, a], wz, np.inf).min(initial=np.inf)
        th = thin[:, a].copy()
        th[laid] = (w_xy[laid, a] < nozzle) & ~tips[laid, a]
        share[o] = (mf.area @ th) / mf.area.sum()


def _orientations(mesh, v: np.ndarray, f: np.ndarray, mf: MeshFacts, s: float,
                  overhang_deg: float, layer: float) -> tuple[np.ndarray, np.ndarray]:
    """Per orientation (v in mm, ``s`` mm per mesh unit): share needing supports, columns.

    For each of :data:`ORIENTATIONS`, the share of the surface that overhangs, and the
    volume (mm³) of the columns under it: what a slicer's supports fill, each overhanging
    face's area seen from below times the height of the air under it, down to the part
    below it (a ray straight down) or to the plate.
    """
    # Heights along an axis, and minus them upside down: per axis, then per orientation
    # (the same values v @ up gives, at a third of the gathering).
    c0, c1, c2 = (v.take(f[:, k], axis=0) for k in range(3))  # the corners, (faces, 3)
    lo, hi = np.minimum(np.minimum(c0, c1), c2), np.maximum(np.maximum(c0, c1), c2)
    mean = (c0 + c1 + c2) / 3.0  # as numpy's mean over the corners adds and divides
    sign = _SIGN[None, :]
    base = np.where(_SIGN > 0, v.min(axis=0)[_AXIS], -v.max(axis=0)[_AXIS])
    top_of_face = np.where(sign > 0, hi[:, _AXIS], -lo[:, _AXIS])
    down = -(mf.normals[:, _AXIS] * sign)  # how much each face faces the plate
    over = (down > math.sin(math.radians(overhang_deg))) & (top_of_face > base + layer)
    height = mean[:, _AXIS] * sign - base
    for j, (u, _) in enumerate(ORIENTATIONS):
        idx = np.flatnonzero(over[:, j])
        if len(idx):
            below = np.tile(-np.asarray(u, dtype=np.float64), (len(idx), 1))
            height[idx, j] = np.minimum(height[idx, j], _depth(mesh, mf, idx, below) * s)
    columns = ((mf.area[:, None] * (s * s) * down * height) * over).sum(axis=0)
    return (mf.area @ over) / mf.area.sum(), columns


def _first_layer(v: np.ndarray, f: np.ndarray, mf: MeshFacts, up: np.ndarray, e1, e2,
                 height: float, foot_width: float) -> tuple[np.ndarray, float]:
    """Return the section a first layer lays down: its points on the plate, and its area.

    The mesh is cut ``height`` over its lowest point along ``up`` (a slicer cuts its first
    layer in the middle of it). Each face the plane crosses gives a segment, oriented so
    the material lies on its left; the loops they form are told apart by the faces they
    cross (joined across the edges the plane cuts), and each loop's area (Green's theorem
    over its segments: positive around material, negative around a hole) and length give
    its width ``4 area / length`` (a disc's diameter, twice a thin strip's width). A loop
    narrower than ``foot_width`` lays nothing: a speck, a tip or a knife edge on the plate
    (see :data:`FOOT_NOZZLES`). A hole is not measured on its own: a tube's outer loop is
    as wide as the tube (its wall is the wall check's).

    Returns
    -------
    points : (k, 2) float
        The kept loops' segment ends (empty when the first layer lays nothing).
    area : float
        Their area less the holes', mm².
    """
    h = v @ up
    height = min(height, float(np.ptp(h)) / 2.0)  # a part under half a layer: its middle
    hf = h.take(f) - (h.min() + height)  # (faces, 3)
    over = h > h.min() + height  # per vertex: above the cut
    above = over.take(f)
    n_above = above.sum(axis=1)
    cross = np.flatnonzero((n_above == 1) | (n_above == 2))
    if not len(cross):
        return np.empty((0, 2)), 0.0
    fc, hc, ac = f[cross], hf[cross], above[cross]
    ends = []
    for a, b in ((0, 1), (1, 2), (2, 0)):  # each face has two cut edges: in edge order
        cut = ac[:, a] != ac[:, b]
        with np.errstate(invalid="ignore", divide="ignore"):
            t = np.where(cut, hc[:, a] / (hc[:, a] - hc[:, b]), 0.0)
        pa, pb = v[fc[:, a]], v[fc[:, b]]
        ends.append((cut, pa + t[:, None] * (pb - pa)))
    cuts = np.column_stack([c for c, _ in ends])
    pts = np.stack([p for _, p in ends], axis=1)  # (k, 3 edges, 3)
    first = np.argmax(cuts, axis=1)
    second = 2 - np.argmax(cuts[:, ::-1], axis=1)
    rows = np.arange(len(cross))
    p, q = pts[rows, first], pts[rows, second]
    # Material on the left of p -> q seen from above: q - p along up x normal.
    flip = np.einsum("ij,ij->i", q - p, np.cross(up, mf.normals[cross])) < 0
    p, q = np.where(flip[:, None], q, p), np.where(flip[:, None], p, q)
    p2 = np.column_stack([p @ e1, p @ e2])
    q2 = np.column_stack([q @ e1, q @ e2])
    twice_area = p2[:, 0] * q2[:, 1] - q2[:, 0] * p2[:, 1]
    length = np.sqrt(((q2 - p2) ** 2).sum(axis=1))
    # Loops: crossed faces joined across a shared edge the plane cuts.
    pos = np.full(len(f), -1)
    pos[cross] = rows
    adj = mf.adjacency
    cut_edge = over[mf.shared[:, 0]] != over[mf.shared[:, 1]]
    pairs = pos[adj[cut_edge]]
    pairs = pairs[(pairs >= 0).all(axis=1)]
    k, lab = _components(len(cross), pairs) if len(pairs) else (len(cross),
                                                                np.arange(len(cross)))
    area = np.bincount(lab, twice_area, minlength=k) / 2.0
    perimeter = np.bincount(lab, length, minlength=k)
    with np.errstate(invalid="ignore", divide="ignore"):
        width = np.where(perimeter > 0, 4.0 * area / perimeter, 0.0)
    kept = (area > 0) & (width >= foot_width)
    if not kept.any():
        return np.empty((0, 2)), 0.0
    sel = kept[lab]
    holes = area < 0  # (a hole's loop is measured by the loop around it)
    return np.vstack([p2[sel], q2[sel]]), float(area[kept].sum() + area[holes].sum())


def _stability(v: np.ndarray, f: np.ndarray, mf: MeshFacts, com: np.ndarray, up: np.ndarray,
               layer: float, foot_width: float) -> tuple[float, float]:
    """Distance, mm, of the centre of mass inside the first layer's hull, and its area.

    The contact area is the convex hull of the part's first layer (:func:`_first_layer`,
    cut half a layer over the plate, as a slicer cuts it): what the first layer lays down,
    so a coarse mesh resting on one vertex still stands on the disc a layer cuts. A first
    layer that lays nothing (a point, a knife edge, a few specks) gives minus the distance
    to the lowest point, and at most -0 (it does not stand).

    Returns
    -------
    margin : float
        mm; negative: it tips over (or stands on nothing).
    area : float
        The first layer's area, mm² (0: it lays nothing).
    """
    # an orthonormal basis of the plate, e1 x e2 = up
    a = np.eye(3)[int(np.argmin(np.abs(up)))]
    e1 = np.cross(up, a)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(up, e1)
    c = np.array([com @ e1, com @ e2])
    pts, area = _first_layer(v, f, mf, up, e1, e2, layer / 2.0, foot_width)
    if not len(pts):
        low = v[np.argmin(v @ up)]
        return -max(float(np.hypot(low @ e1 - c[0], low @ e2 - c[1])), 1e-9), 0.0
    try:
        hull = ConvexHull(pts)
    except (QhullError, ValueError):  # all on one line
        return -max(float(np.sqrt(((pts - c) ** 2).sum(axis=1)).min()), 1e-9), area
    # hull.equations: n·x + d <= 0 inside, n unit
    return float(-(hull.equations[:, :2] @ c + hull.equations[:, 2]).max()), area


def printability(mesh: trimesh.Trimesh, *, size_mm: float | None = PRINT_SIZE_MM,
                 units: str = "mm", build_volume: tuple[float, float, float] = BUILD_VOLUME_MM,
                 nozzle_mm: float = NOZZLE_MM, overhang_deg: float = OVERHANG_DEG,
                 max_support_share: float = MAX_SUPPORT_SHARE, layer_mm: float = LAYER_MM,
                 tip_mm: float = TIP_MM,
                 max_support_volume: float = MAX_SUPPORT_VOLUME,
                 foot_mm: float | None = None,
                 max_lost_volume: float = MAX_LOST_VOLUME, full: bool = True) -> dict:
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
        Faces tilted further than this from vertical, facing down, need supports: the
        surface share and the columns that choose the orientation. The supports a slicer
        lays follow the slicer's own automatic threshold (48.4° at 0.2 mm layers, see
        :mod:`gielis.aesthetics.layers`).
    max_support_share : float
        The largest share of the surface (0-1) that may need supports and still pass.
    layer_mm : float
        Layer height, mm: what lies this close to the plate touches it (contact area) and
        needs no support.
    tip_mm : float
        A region thinner than the nozzle but shorter than this is a tip or an edge the
        slicer rounds off, not a failing wall.
    max_support_volume : float
        The largest volume the supports may take, as a share of the part's, and still
        pass: the supports a slicer lays in the chosen orientation
        (:func:`gielis.aesthetics.layers.support_laid_mm3`: PrusaSlicer 2.5's rules,
        contacts stretched over its support grid and carried down to the part below or
        the plate, solid interfaces over a sparse base with a sheath). A
        small overhang high over the plate (a mushroom's cap) or a downward tip needs
        supports a surface share misses. The orientation is chosen by the solid columns
        under the overhanging faces (``support_columns_share``), which cost less.
    foot_mm : float, optional
        A loop of the first layer (the section half a layer over the plate) narrower than
        this lays nothing (default :data:`FOOT_NOZZLES` nozzle widths); a part whose first
        layer lays nothing does not stand.
    max_lost_volume : float
        The largest share of its volume the slicer may fail to lay and the part still
        pass: walls too narrow for the nozzle (dropped; a short tip costs little) and the
        rounded edges of the perimeters (:data:`ROUNDED_EDGE` layers over the side; a part
        under ~2 mm across).
    full : bool
        False computes only what decides ``ok``: the supports a slicer lays (the costliest
        check, tens of ms) are estimated only when every other check passes, and are NaN
        (``supports_ok`` then read from the columns) when another check has failed.
        :func:`print_checks`, the measure a run scores, does so; its numbers are the same.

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
        ``first_layer_mm2`` (the area the first layer lays down, mm²),
        ``first_layer_laid_mm2`` (that section less a :data:`FOOT_INSET_NOZZLES` rim, on a
        raster, in the orientation kept; NaN where the part already falls over),
        ``support_volume_share`` (the supports laid, a share of the volume; NaN for an
        open mesh), ``support_columns_share`` (the solid columns under the overhanging
        faces, the same share), ``lost_volume_share`` (dropped + rounded),
        ``dropped_share``, ``rounded_share`` (the slicer's losses, shares of the volume),
        ``parts`` (bodies), ``smallest_part_mm``, ``wall_ok``, ``supports_ok``,
        ``one_part`` (bools per check) and the thresholds used.

    Examples
    --------
    >>> import trimesh
    >>> printability(trimesh.creation.box(extents=(20, 20, 20)), size_mm=None)["ok"]
    True
    >>> printability(trimesh.creation.box(extents=(60, 22, 0.05)), size_mm=None)["badges"]
    ['0.05 mm thick']
    >>> printability(trimesh.creation.box(extents=(60, 22, 0.2)), size_mm=None)["ok"]
    True
    """
    mesh = check_mesh(mesh)
    if foot_mm is None:
        foot_mm = FOOT_NOZZLES * nozzle_mm
    bv = np.asarray(build_volume, dtype=np.float64)
    if bv.shape != (3,) or not np.all(bv > 0):
        raise ValueError(f"build_volume={build_volume!r} must be three positive lengths (mm)")
    for name, val in (("nozzle_mm", nozzle_mm), ("layer_mm", layer_mm), ("tip_mm", tip_mm),
                      ("foot_mm", foot_mm), ("max_lost_volume", max_lost_volume)):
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
         "max_support_share": float(max_support_share), "foot_mm": float(foot_mm),
         "build_volume_mm": [float(x) for x in bv]}
    closed = mf.watertight and mf.winding_consistent
    r["volume_mm3"] = mf.volume * s ** 3 if mf.watertight else math.nan
    r["volume_positive"] = bool(mf.watertight and r["volume_mm3"] > 0)
    r["fits_build_volume"] = bool(np.all(np.sort(dims) <= np.sort(bv) + 1e-9))
    r["layer_mm"] = float(layer_mm)
    if size_mm is None:  # a size the file's unit makes implausible: the unit it may be in
        r["units"] = units
        r["likely_units"] = likely_units(float(np.ptp(mesh.vertices, axis=0).max()), units)
    _bodies(r, mesh, mf, v, nozzle_mm)
    n = len(ORIENTATIONS)
    vol = r["volume_mm3"] if r["volume_positive"] else math.nan
    if closed:
        walls = _walls(mesh, mf, s, nozzle_mm, layer_mm, tip_mm, r.pop("_buried", None), vol)
        lost = walls[3] + walls[4]
        thin = (walls[1] < layer_mm * (1 - 1e-9)) | (lost > max_lost_volume + 1e-12)
    else:
        r.pop("_buried", None)
        walls = tuple(np.full(n, math.nan) for _ in range(5))
        thin = np.zeros(n, dtype=bool)
    shares, columns = _orientations(mesh, v, f, mf, s, overhang_deg, layer_mm)
    with np.errstate(invalid="ignore", divide="ignore"):
        col_share = columns / vol if vol > 0 else np.zeros_like(columns)
    supported = (shares > max_support_share + 1e-12) | (col_share > max_support_volume + 1e-12)
    com = r.pop("_com")
    if not r["volume_positive"]:
        com = v.mean(axis=0)
    lows = r.pop("_part_lows")
    # Bodies apart print as separate pieces if each rests on the plate (within half a layer).
    apart = (lows > layer_mm / 2).any(axis=0) if lows is not None else np.zeros(n, bool)
    r.update(_best_orientation(v, f, mf, com, shares, layer_mm, supported, thin, foot_mm,
                               apart))
    best = [name for _, name in ORIENTATIONS].index(r["orientation"])
    r["parts_on_plate"] = not bool(apart[best])
    r["support_columns_share"] = float(col_share[best])
    laid = partial(_laid_share, mesh, s, f, mf, ORIENTATIONS[best][0], vol, closed,
                   nozzle_mm, layer_mm)
    r["support_volume_share"] = laid() if full else math.nan
    r["max_support_volume"] = float(max_support_volume)
    r["wall_mm"], r["thickness_mm"], r["thin_share"], r["dropped_share"], \
        r["rounded_share"] = (float(x[best]) if np.isfinite(x[best]) else math.nan
                              for x in walls)
    r["lost_volume_share"] = r["dropped_share"] + r["rounded_share"]
    r["max_lost_volume"] = float(max_lost_volume)
    _first_perimeter(r, v, f, ORIENTATIONS[best][0], closed, layer_mm, nozzle_mm)
    r["badges"], r["reasons"] = _judge(r, closed, layer_mm, tip_mm)
    if not full and not r["badges"]:  # everything else passes: the supports decide
        r["support_volume_share"] = laid()
        r["badges"], r["reasons"] = _judge(r, closed, layer_mm, tip_mm)
    r["wall_ok"] = bool(closed and not thin[best])
    supports = r["support_volume_share"]
    if math.isnan(supports) and not full:
        supports = r["support_columns_share"]
    r["supports_ok"] = bool(r["support_share"] <= max_support_share
                            and not supports > max_support_volume + 1e-12)
    r["one_part"] = bool(r["parts"] == 1 and not r["tiny_parts"])
    r["parts_ok"] = bool(r["parts_on_plate"] and not r["tiny_parts"])
    r["ok"] = not r["badges"]
    r["verdict"] = verdict(r)
    return r


def _first_perimeter(r: dict, v: np.ndarray, f: np.ndarray, up, closed: bool, layer: float,
                     nozzle: float) -> None:
    """Check, where the loops stand, that a slicer's first perimeter fits the first layer.

    If it does not, the part does not stand (``first_layer_laid_mm2``: NaN where it
    already falls over).
    """
    r["first_layer_laid_mm2"] = math.nan
    if r["stable"] and closed:
        height = min(layer / 2, float(np.ptp(v @ np.asarray(up, dtype=np.float64))) / 2)
        r["first_layer_laid_mm2"] = layers.first_layer_laid(
            v, f, up, height=height, inset=FOOT_INSET_NOZZLES * nozzle)
        if r["first_layer_laid_mm2"] <= 0:
            r["stable"] = False


def _laid_share(mesh: trimesh.Trimesh, s: float, f: np.ndarray, mf: MeshFacts, up,
                volume: float, closed: bool, nozzle: float, layer: float) -> float:
    """Return the supports a slicer lays standing ``up``, as a share of ``volume`` (mm³).

    The vertices (and the normals the contacts read) are those a binary STL and gielis's
    3MF store, float32, times ``s`` (mm per model unit): the raster and the contacts change
    by a cell where a coordinate moves by a micrometre, so a mesh and its files must be
    read alike to get one estimate (a candidate and a loaded STL already are float32).

    PrusaSlicer's own rules (:mod:`gielis.aesthetics.layers`) on a raster of the print's
    layers and :data:`gielis.aesthetics.layers.PITCH_MM` cells for a part of 60 mm; a
    smaller part gets smaller cells (60 across), a larger one coarser cells and layers
    once it would take more than :data:`~gielis.aesthetics.layers.MAX_LAYERS` of either.
    NaN for a mesh that is not closed or has no positive volume (the raster needs an
    inside).
    """
    if not (closed and volume > 0):
        return math.nan
    stored = np.asarray(mesh.vertices, dtype=np.float32).astype(np.float64)
    if not np.array_equal(stored, mesh.vertices):  # its normals too, for the contacts
        mf = facts(trimesh.Trimesh(stored, f, process=False))
    v = stored * s
    up = np.asarray(up, dtype=np.float64)
    ext = np.ptp(v, axis=0)
    height, side = float(ext @ np.abs(up)), float(ext.max())
    cap = layers.MAX_LAYERS
    pitch = side / 60.0 if side < 60.0 * layers.PITCH_MM else max(layers.PITCH_MM, side / cap)
    step = max(layer, height / cap)
    inside = layers.layer_raster(v, f, up, pitch=pitch, layer=step)
    contacts = layers.support_contacts(
        v, f, up, inside.shape, pitch=pitch, layer=step, normals=mf.normals,
        adjacency=mf.adjacency, shared=mf.shared, off=mf.off,
        slope=layers.REACH_NOZZLES * nozzle / layer)
    laid = layers.support_laid_mm3(inside, contacts, pitch=pitch, layer=step, nozzle=nozzle,
                                   print_layer=layer)
    return float(laid / volume)


def _bodies(r: dict, mesh, mf: MeshFacts, v: np.ndarray, nozzle: float) -> None:
    """Count the separate bodies (shells enclosing material) and the smallest one's size."""
    f = np.asarray(mesh.faces, dtype=np.int64)
    k, lab = _components(len(f), mf.adjacency)
    ext = _extent_per_label(v[f.reshape(-1)], np.repeat(lab, 3), k)
    # Signed volume per shell: an inner shell wound inward is a cavity, not a part.
    a, b, c = (v.take(f[:, i], axis=0) for i in range(3))
    bc = np.empty_like(b)  # b x c, component by component (np.cross's arithmetic, faster)
    bc[:, 0] = b[:, 1] * c[:, 2] - b[:, 2] * c[:, 1]
    bc[:, 1] = b[:, 2] * c[:, 0] - b[:, 0] * c[:, 2]
    bc[:, 2] = b[:, 0] * c[:, 1] - b[:, 1] * c[:, 0]
    tet = np.einsum("ij,ij->i", a, bc) / 6.0
    vol = np.bincount(lab, tet, minlength=k)
    # Centre of mass of a closed surface: the volume-weighted centroids of the tetrahedra
    # each face makes with the origin (trimesh's mass_properties also computes inertia).
    total = tet.sum()
    r["_com"] = ((a + b + c) * (tet / (4.0 * total))[:, None]).sum(axis=0) if total > 0 \
        else v.mean(axis=0)
    solid = vol >= 0 if not np.any(vol > 0) else vol > 0
    ids = np.flatnonzero(solid)
    groups = {i: [i] for i in ids}
    if len(ids) > 1 and mf.watertight:
        ids, ext, r["_buried"], groups = _union_overlapping(mesh, v, lab, ids, ext)
    r["parts"] = len(ids)
    r["smallest_part_mm"] = float(ext[ids].min()) if len(ids) else math.nan
    r["_part_lows"] = _lows(v, f, lab, groups) if len(ids) > 1 else None
    r["tiny_parts"] = int(np.count_nonzero(ext[ids] < nozzle))


def _union_overlapping(mesh, v: np.ndarray, lab: np.ndarray, ids: np.ndarray,
                       ext: np.ndarray):
    """Join the closed shells ``ids`` that overlap or nest, as a slicer's union does.

    Two shells overlap when an edge of one crosses the other's surface (two triangle
    surfaces meet exactly when an edge of one pierces the other) or one lies inside the
    other (a vertex of it is inside). Returns one label per union, ``ext`` with each
    union's longest side (``v``: the vertices at the print size), which faces lie inside
    another shell of their union (not its surface: no wall is measured there), and each
    union's shells (label -> labels).
    """
    subs = {i: mesh.submesh([np.flatnonzero(lab == i)], append=True) for i in ids}
    box = {i: subs[i].bounds for i in ids}
    parent = {i: i for i in ids}

    def root(i):
        while parent[i] != i:
            i = parent[i]
        return i

    for x, i in enumerate(ids):
        for j in ids[x + 1:]:
            a, b = box[i], box[j]
            if np.any(a[1] < b[0]) or np.any(b[1] < a[0]) or root(i) == root(j):
                continue
            if _overlap(subs[i], subs[j]):
                parent[root(j)] = root(i)
    ext = ext.copy()
    groups: dict[int, list[int]] = {}
    for i in ids:
        groups.setdefault(root(i), []).append(i)
    f = np.asarray(mesh.faces)
    inside = np.zeros(len(f), dtype=bool)
    for g, members in groups.items():
        if len(members) > 1:
            ext[g] = float(np.ptp(v[f[np.isin(lab, members)].ravel()], axis=0).max())
            inside |= _buried(mesh, lab, members, subs)
    return np.array(sorted(groups)), ext, inside, groups


def _lows(v: np.ndarray, f: np.ndarray, lab: np.ndarray, groups: dict) -> np.ndarray:
    """Per part (a union of shells) and orientation: its lowest point over the whole's, mm.

    ``(parts, 6)``: 0 where the part rests on the plate printed that way.
    """
    h = v @ _UP.T  # (vertices, 6)
    face_low = h[f].min(axis=1)  # (faces, 6)
    low = np.stack([face_low[np.isin(lab, members)].min(axis=0)
                    for _, members in sorted(groups.items())])
    return low - low.min(axis=0)


def _buried(mesh, lab: np.ndarray, members: list, subs: dict) -> np.ndarray:
    """Faces of one shell of a union that lie inside another of its shells."""
    out = np.zeros(len(mesh.faces), dtype=bool)
    centers = mesh.triangles_center
    for i in members:
        mine = np.flatnonzero(lab == i)
        for j in members:
            if i != j:
                out[mine] |= subs[j].contains(centers[mine])
    return out


def _overlap(a: trimesh.Trimesh, b: trimesh.Trimesh) -> bool:
    """Whether two closed shells share material: nested, or their surfaces cross."""
    if b.contains(a.vertices[:1])[0] or a.contains(b.vertices[:1])[0]:
        return True
    for p, q in ((a, b), (b, a)):
        e = p.edges_unique
        o, d = p.vertices[e[:, 0]], p.vertices[e[:, 1]] - p.vertices[e[:, 0]]
        length = np.linalg.norm(d, axis=1)
        ok = length > 0
        locs, ray, _ = q.ray.intersects_location(o[ok], d[ok] / length[ok, None],
                                                 multiple_hits=False)
        if len(ray) and np.any(np.linalg.norm(locs - o[ok][ray], axis=1) <= length[ok][ray]):
            return True
    return False


def _best_orientation(v, f, mf, com, shares, layer, supported, thin, foot, apart) -> dict:
    """Pick the orientation that fails fewest checks, then one that stands, then least support.

    The checks that depend on it: supports, standing, walls (``thin``: per orientation,
    some wall too thin in its layer plane or along its build axis) and bodies apart
    (``apart``: some body does not rest on the plate).

    Ties keep the earlier one (as modelled first).
    """
    feet = [_stability(v, f, mf, com, np.asarray(u, dtype=np.float64), layer, foot)
            for u, _ in ORIENTATIONS]
    margins = np.array([m for m, _ in feet])
    unstable = (margins < 0).astype(int)
    fails = supported.astype(int) + unstable + thin.astype(int) + apart.astype(int)
    # Shares within 0.1 % are a tie (a sphere's differ by tessellation only).
    best = int(np.lexsort((np.arange(len(shares)), np.round(shares, 3), unstable, fails))[0])
    if fails[0] == 0:  # as modelled (and as exported) is good enough: keep it
        best = 0
    return {"orientation": ORIENTATIONS[best][1], "support_share": float(shares[best]),
            "stable": bool(margins[best] >= 0), "stability_mm": float(margins[best]),
            "first_layer_mm2": float(feet[best][1]),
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
    thin = f"({_pct(r['thin_share'])} of the surface is too thin over more than {tip:g} mm)"
    for badge, reason in _lost(r, closed, layer, thin):
        fail(badge, reason)
    if closed and r["thickness_mm"] < layer * (1 - 1e-9):
        w = r["thickness_mm"]
        fail(f"{w:.2g} mm thick", f"{w:.2g} mm thick along the build axis printed "
             f"{r['orientation']}, below the {layer:g} mm layer {thin}")
    if not r["parts_on_plate"]:
        fail(f"{r['parts']} loose parts", f"{r['parts']} separate bodies, and printed "
             f"{r['orientation']} not every one rests on the plate: one would be laid in "
             "the air (join them, or place them so that each stands on the plate)")
    if r["tiny_parts"]:
        fail("part below nozzle", f"a part {r['smallest_part_mm']:.2g} mm across, smaller "
             f"than the {noz:g} mm nozzle")
    for badge, reason in _supports(r):
        fail(badge, reason)
    if not r["stable"]:
        fail("falls over", _falls_over(r))
    return badges, reasons


def _lost(r: dict, closed: bool, layer: float, thin: str) -> list[tuple[str, str]]:
    """Return the walls check's badge and reason if the slicer would lose too much of it."""
    lost, noz = r["lost_volume_share"], r["nozzle_mm"]
    if not (closed and lost > r["max_lost_volume"] + 1e-12):
        return []
    pct, limit = _pct(lost, r["max_lost_volume"]), _pct(r["max_lost_volume"])
    if r["dropped_share"] >= r["rounded_share"] and r["wall_mm"] < noz:
        w = r["wall_mm"]
        return [(f"{w:.2g} mm wall", f"{w:.2g} mm wall, below the {noz:g} mm nozzle, in the "
                 f"layer plane printed {r['orientation']} {thin}: the slicer drops such "
                 f"walls, {pct} of the part's volume with the rounded edges of its "
                 f"perimeters (at most {limit} passes)")]
    side = r["rounded_share"] * r["volume_mm3"] / (ROUNDED_EDGE * layer)
    across = 4.0 * r["volume_mm3"] / max(side, 1e-300)
    where = [f"{_pct(r['rounded_share'])} to the rounded edges of its perimeters, "
             f"for it is about {across:.2g} mm across"]
    if r["dropped_share"] > 0:
        where.insert(0, f"{_pct(r['dropped_share'])} in walls below the {noz:g} mm nozzle")
    return [(f"loses {pct} of its volume",
             f"the slicer would lay about {_pct(1 - lost)} of it: {', '.join(where)} "
             f"(at most {limit} passes; print it larger)")]


def _falls_over(r: dict) -> str:
    if r["first_layer_mm2"] <= 0 or r.get("first_layer_laid_mm2") == 0:
        return (f"printed {r['orientation']} it touches the plate only at points or edges "
                f"too narrow for a nozzle's line: its first layer lays nothing (a slicer "
                "refuses it)")
    return (f"printed {r['orientation']} its centre of mass is not over the area its first "
            "layer lays down: it falls over")


def _supports(r: dict) -> list[tuple[str, str]]:
    """Return the supports check's badge and reason if it fails (surface share, then volume)."""
    share = r["support_share"]
    if share > r["max_support_share"]:
        pct = _pct(share, r["max_support_share"])
        return [(f"needs supports on {pct}",
                 f"{pct} of the surface overhangs more than {r['overhang_deg']:g}° "
                 f"and needs supports even in the best orientation ({r['orientation']}); at "
                 f"most {_pct(r['max_support_share'])} passes")]
    if r["support_volume_share"] > r["max_support_volume"] + 1e-12:
        pct = _pct(r["support_volume_share"], r["max_support_volume"])
        return [(f"needs supports of {pct} its volume",
                 f"the supports a slicer lays under its overhangs and downward tips would "
                 f"take {pct} of the part's volume printed {r['orientation']}: at most "
                 f"{_pct(r['max_support_volume'])} passes")]
    return []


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

    A part that passes only in another orientation than as modelled says which, and bodies
    apart that each stand on the plate say how many pieces they print as.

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
        pieces = f" as {report['parts']} pieces" if report.get("parts", 1) > 1 else ""
        return f"passes{pieces}{turn}{where}"
    badges = report.get("badges") or ["does not pass"]
    return ", ".join(badges) + where


def as_printed(mesh: trimesh.Trimesh, report: dict) -> trimesh.Trimesh:
    """Return the mesh as the print checks would print it: mm, their orientation, on the plate.

    A copy of ``mesh`` scaled by the report's ``scale`` (mm per model unit), turned so the
    axis of its ``orientation`` points up (+z), and moved to stand on z = 0: what a slicer
    should be given to judge the same print.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        The mesh the report was made for.
    report : dict
        Its :func:`printability` report.

    Examples
    --------
    >>> import trimesh
    >>> plate = trimesh.creation.box(extents=(60, 0.2, 22))  # a standing 0.2 mm plate ...
    >>> lying = as_printed(plate, printability(plate, size_mm=None))
    >>> round(float(lying.extents[2]), 3), float(lying.bounds[0, 2])  # ... laid flat
    (0.2, 0.0)
    """
    names = [name for _, name in ORIENTATIONS]
    if report.get("orientation") not in names:
        raise ValueError(f"report orientation {report.get('orientation')!r} is not one of "
                         f"{names}")
    up = np.asarray(ORIENTATIONS[names.index(report["orientation"])][0], dtype=np.float64)
    out = mesh.copy()
    out.apply_scale(float(report["scale"]))
    if not np.allclose(up, (0, 0, 1)):
        out.apply_transform(trimesh.geometry.align_vectors(up, [0.0, 0.0, 1.0]))
    out.apply_translation([0.0, 0.0, -float(out.bounds[0, 2])])
    return out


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
    >>> sheet = trimesh.creation.box(extents=(60, 22, 0.09))
    >>> print_checks(sheet)["print_ok"] < print_checks(box)["print_ok"]
    True
    """
    return report_scores(printability(mesh, size_mm=size_mm, units=units, nozzle_mm=nozzle_mm,
                                      overhang_deg=overhang_deg,
                                      max_support_share=max_support_share, full=False))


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
