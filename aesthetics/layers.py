"""The part as a slicer sees it: a raster of its layers, and the supports laid under them.

:func:`layer_raster` cuts a closed mesh (in mm, standing on the plate along an axis) into
layers and each layer's section into square cells, as a slicer cuts it into polygons.
:func:`support_contacts` finds, on the mesh itself, where PrusaSlicer 2.5's automatic
supports start, and :func:`support_laid_mm3` grows from them, on the raster, the supports
it lays, with gielis's profile (``filescore/profiles/gielis-pla-0.4.ini``) and the
slicer's defaults for everything the profile leaves alone:

- **Contacts.** A layer needs support where it stands out over the layer below by more
  than half the external perimeter's width (the slicer's automatic threshold,
  ``support_material_threshold = 0``): 0.225 mm a 0.2 mm layer, 48.4° from vertical.
  That is a face sloped further than that, a ridge whose outward run per layer is further
  (the slicer's offset reaches that far past a corner too, so a sharp rib on a 45° flank
  needs support though its faces do not), and a lowest point in the air (a downward
  tip's first layer has nothing under it). Found on the faces, edges and vertices, not on
  the raster, so a 45° flank is not cut into steps that stand out.
- **Columns.** Each contact is stretched over the blocks of the support grid it touches
  (line spacing plus one line: 2.86 mm squares, the grid style) and carried straight down
  until the part is under it or the plate; a column stands off the part by one layer
  above and below (the contact distance).
- **What is laid.** Under each contact, three solid interface layers over the blocks it
  touches, and three more where a column stands on the part; elsewhere the base, lines
  2.5 mm apart (12.5 % of the area) and a sheath (one line around each island); on the
  plate the first layer of the base widened by 3 mm, without crossing the part, at 90 %.

Every number is the profile's or the slicer's; nothing is fitted. On gielis's calibration
corpus (``benchmarks/bench_slicer_calibration.py``, 300 shapes both sliced) the estimate
over the slicer's own support volume has a median of 0.97 and 80 % of the shapes between
0.85 and 1.06, and "over 10 % of the part" agrees with the slicer on 296 of the 300.
The raster's layer is the profile's; a part taller than :data:`MAX_LAYERS` layers gets
thicker raster layers, and the gap and the interface are then rounded to whole ones.

:func:`first_layer_laid` rasters the first layer's section finely and takes off the rim
where a slicer's first perimeter runs: what is left is what the first layer lays.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

__all__ = ["PITCH_MM", "LAYER_MM", "MAX_LAYERS", "NOZZLE_MM", "REACH_NOZZLES",
           "SUPPORT_SPACING_MM", "INTERFACE_LAYERS", "CONTACT_GAP_MM", "FLANGE_MM",
           "FLANGE_DENSITY", "layer_raster", "support_contacts", "support_laid_mm3",
           "first_layer_laid"]

#: Raster cell, mm, for a part of 60 mm (a smaller one gets 60 cells across).
PITCH_MM = 1.0
#: Raster layer, mm: the profile's layer height, where the slicer cuts.
LAYER_MM = 0.2
#: At most this many raster layers and cells a side (a larger part gets coarser ones).
MAX_LAYERS = 300
#: The profile's nozzle, mm; the support lines are as wide (the slicer's default).
NOZZLE_MM = 0.4
#: How far a layer may stand out over the one below, in nozzle widths: half the external
#: perimeter's width, 1.125 nozzle widths (PrusaSlicer's automatic overhang threshold).
REACH_NOZZLES = 0.5625
#: The gap between the base's lines (``support_material_spacing``), mm.
SUPPORT_SPACING_MM = 2.5
#: Solid interface layers under each contact and over the part a column stands on.
INTERFACE_LAYERS = 3
#: The vertical gap between a column and the part over or under it, mm.
CONTACT_GAP_MM = 0.2
#: The first layer of the base is widened this far (``raft_first_layer_expansion``), mm,
FLANGE_MM = 3.0
#: and laid this dense (``raft_first_layer_density``).
FLANGE_DENSITY = 0.9


def layer_raster(vertices: np.ndarray, faces: np.ndarray, up, *, pitch: float = PITCH_MM,
                 layer: float = LAYER_MM) -> np.ndarray:
    """Return which cells of each layer lie inside the part: ``(layers, ny, nx)`` bools.

    A cell of a layer is inside when its centre, on the layer's mid-plane, lies inside
    some closed shell: along the vertical line through each cell centre every face it
    crosses is an entry (facing down) or an exit (facing up), and a layer is inside where
    more entries than exits lie below it. Overlapping shells are one union, as a slicer
    unions them.

    Parameters
    ----------
    vertices : (n, 3) float
        In mm.
    faces : (m, 3) int
        Outward wound, closed.
    up : (3,) float
        The build axis, one of ±x, ±y, ±z.
    pitch, layer : float
        Cell and layer size, mm.
    """
    z, x, y, f, facing = _frame(vertices, faces, up)
    nx, ny = int(x.max() // pitch) + 1, int(y.max() // pitch) + 1
    nl = max(int(math.ceil(z.max() / layer)), 1)
    ci, cj, zc, step = _crossings(x, y, z, f, facing, pitch)
    first = np.clip(np.ceil(zc / layer - 0.5).astype(np.int64), 0, nl)  # first layer above
    cell = (first * ny + cj) * nx + ci
    depth = np.bincount(cell, weights=step, minlength=(nl + 1) * ny * nx)
    depth = np.rint(depth).astype(np.int32).reshape(nl + 1, ny * nx)
    for k in range(1, nl):  # a running sum up each column (10x np.cumsum's axis 0 here)
        depth[k] += depth[k - 1]
    return (depth[:nl] > 0).reshape(nl, ny, nx)


def first_layer_laid(vertices: np.ndarray, faces: np.ndarray, up, *, height: float,
                     inset: float, pitch: float = 0.05, cells: int = 400) -> float:
    """Return the area (mm²) a slicer's first layer lays: its section, less a rim.

    The section of the part ``height`` over the plate (where a slicer cuts its first
    layer), on a raster of ``pitch`` cells over the part of the plate it covers (coarser
    where that is more than ``cells`` across), eroded by ``inset``: a slicer draws a
    perimeter half an extrusion inside the outline, so a region narrower than twice that
    lays nothing, however long (a knife edge, a sliver, the point of a cone).

    Parameters
    ----------
    vertices, faces, up
        As for :func:`layer_raster`.
    height, inset, pitch : float
        mm.
    cells : int
        The raster's most cells a side.
    """
    z, x, y, f, facing = _frame(vertices, faces, up)
    low = z[f].min(axis=1) < height
    if not low.any():
        return 0.0
    used = f[low].ravel()
    x0, y0 = x[used].min(), y[used].min()
    span = max(float(x[used].max() - x0), float(y[used].max() - y0), pitch)
    pitch = max(pitch, span / cells)
    x, y = x - x0, y - y0
    ci, cj, zc, step = _crossings(x, y, z, f[low], facing[low], pitch)
    below = zc < height
    nx, ny = int(span // pitch) + 2, int(span // pitch) + 2
    ok = below & (ci >= 0) & (cj >= 0) & (ci < nx) & (cj < ny)
    count = np.bincount(cj[ok] * nx + ci[ok], weights=step[ok], minlength=nx * ny)
    section = count.reshape(ny, nx) > 0.5
    laid = ndimage.binary_erosion(np.pad(section, 1), _disk(inset / pitch))
    return float(laid.sum() * pitch * pitch)


def _frame(vertices, faces, up):
    """Return heights over the plate, plate coordinates, the faces and each one's facing.

    Heights and coordinates are from their minimum; a face's facing is its normal's part
    along ``up`` times twice its area (< 0: it faces down).
    """
    up = np.asarray(up, dtype=np.float64)
    axis = int(np.flatnonzero(up)[0])
    a, b = (i for i in range(3) if i != axis)
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    z = v @ up
    tv = v[f]
    facing = np.cross(tv[:, 1] - tv[:, 0], tv[:, 2] - tv[:, 0]) @ up
    return z - z.min(), v[:, a] - v[:, a].min(), v[:, b] - v[:, b].min(), f, facing


def _crossings(x, y, z, f, facing, pitch):
    """Where the vertical lines through the cell centres cross the faces.

    Returns the cells' column and row, the crossing's height, and +1 where the line enters
    the material going up (a face facing down), -1 where it leaves.
    """
    tx, ty, tz = x[f], y[f], z[f]
    area2 = ((tx[:, 1] - tx[:, 0]) * (ty[:, 2] - ty[:, 0])
             - (tx[:, 2] - tx[:, 0]) * (ty[:, 1] - ty[:, 0]))
    keep = np.abs(area2) > 1e-12 * pitch * pitch  # faces standing on edge cross no line
    tx, ty, tz, area2, facing = tx[keep], ty[keep], tz[keep], area2[keep], facing[keep]
    # Cell centres, nudged off the cell grid so that no centre lies on a shared edge.
    ox, oy = 0.5 + 1.234567e-4, 0.5 + 2.345678e-4
    # Scan each face row by row: the rows of cell centres it spans, where each row's line
    # crosses it, and the cells between.
    j0 = np.ceil(ty.min(axis=1) / pitch - oy).astype(np.int64)
    j1 = np.floor(ty.max(axis=1) / pitch - oy).astype(np.int64)
    rows = np.clip(j1 - j0 + 1, 0, None)
    tri = np.repeat(np.arange(len(rows)), rows)
    cj = j0[tri] + np.arange(len(tri)) - np.repeat(np.cumsum(rows) - rows, rows)
    py = (cj + oy) * pitch
    X, Y = tx[tri], ty[tri]
    lo, hi = np.full(len(tri), np.inf), np.full(len(tri), -np.inf)
    for e0, e1 in ((0, 1), (1, 2), (2, 0)):
        ya, yb, xa, xb = Y[:, e0], Y[:, e1], X[:, e0], X[:, e1]
        cross = ((ya - py) * (yb - py) <= 0) & (ya != yb)
        with np.errstate(invalid="ignore", divide="ignore"):
            xc = np.where(cross, xa + (py - ya) * (xb - xa) / (yb - ya), np.nan)
        lo = np.where(cross, np.minimum(lo, xc), lo)
        hi = np.where(cross, np.maximum(hi, xc), hi)
    i0 = np.ceil(lo / pitch - ox)
    i1 = np.floor(hi / pitch - ox)
    ok = np.isfinite(i0) & np.isfinite(i1) & (i1 >= i0)
    tri, cj, i0 = tri[ok], cj[ok], i0[ok].astype(np.int64)
    width = (i1[ok].astype(np.int64) - i0 + 1)
    pick = np.repeat(np.arange(len(tri)), width)
    ci = i0[pick] + np.arange(len(pick)) - np.repeat(np.cumsum(width) - width, width)
    tri, cj = tri[pick], cj[pick]
    # The height of each face's plane over the cell centre.
    px, py = (ci + ox) * pitch, (cj + oy) * pitch
    X, Y, Z, d = tx[tri], ty[tri], tz[tri], area2[tri]
    w0 = ((X[:, 1] - px) * (Y[:, 2] - py) - (X[:, 2] - px) * (Y[:, 1] - py)) / d
    w1 = ((X[:, 2] - px) * (Y[:, 0] - py) - (X[:, 0] - px) * (Y[:, 2] - py)) / d
    zc = w0 * Z[:, 0] + w1 * Z[:, 1] + (1.0 - w0 - w1) * Z[:, 2]
    return ci, cj, zc, np.where(facing[tri] < 0, 1, -1)


def _disk(radius: float) -> np.ndarray:
    n = int(math.floor(radius))
    yy, xx = np.mgrid[-n:n + 1, -n:n + 1]
    return (xx * xx + yy * yy) <= radius * radius + 1e-9


def _line_spacing(nozzle: float, layer: float) -> float:
    """Return the distance between the centres of two touching lines ``nozzle`` wide, mm."""
    return nozzle - layer * (1.0 - math.pi / 4.0)


def support_contacts(vertices: np.ndarray, faces: np.ndarray, up, shape, *, pitch: float,
                     layer: float, normals: np.ndarray, adjacency: np.ndarray,
                     shared: np.ndarray, off: np.ndarray,
                     slope: float = REACH_NOZZLES * NOZZLE_MM / LAYER_MM) -> np.ndarray:
    """Return where supports start: ``(layers, ny, nx)`` bools on :func:`layer_raster`'s grid.

    A cell of a layer is a contact where a face crosses its vertical line there facing
    down more steeply than ``slope`` (run per rise: the surface's tangent from vertical),
    where a convex edge between two faces facing down runs outward (along the corner's
    bisector) further than ``slope`` per rise, or where a vertex lies lower than all its
    neighbours. Nothing within half a layer of the plate: the first layer holds it.

    Parameters
    ----------
    vertices, faces, up
        As for :func:`layer_raster`.
    shape : (layers, ny, nx)
        The raster's.
    pitch, layer : float
        The raster's cell and layer, mm.
    normals : (m, 3) float
        Unit face normals.
    adjacency, shared, off
        The faces across each interior edge, its two vertices, and the second face's
        vertex off it (:class:`gielis.aesthetics.meshfacts.MeshFacts`).
    slope : float
        How far a layer may stand out per unit of height (default the slicer's 0.225 mm
        per 0.2 mm layer).
    """
    nl, ny, nx = shape
    up = np.asarray(up, dtype=np.float64)
    z, x, y, f, facing = _frame(vertices, faces, up)
    v = np.asarray(vertices, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    out = np.zeros(shape, dtype=bool)

    def mark(k, px, py, ok):  # (nudged, as the cell centres are: a point on a cell's
        k = np.clip(k, 0, nl - 1)  # edge falls in the same cell at any scale)
        i = np.clip(np.floor(px / pitch + 1.234567e-4).astype(np.int64), 0, nx - 1)
        j = np.clip(np.floor(py / pitch + 2.345678e-4).astype(np.int64), 0, ny - 1)
        out[k[ok], j[ok], i[ok]] = True

    down = -(n @ up)  # how much each face faces the plate (the sine of its slope)
    steep = down > math.sin(math.atan(slope))
    if steep.any():
        ci, cj, zc, step = _crossings(x, y, z, f[steep], facing[steep], pitch)
        k = np.ceil(zc / layer - 0.5).astype(np.int64)  # the first layer over the surface
        ok = (step > 0) & (zc > layer / 2) & (ci >= 0) & (cj >= 0) & (ci < nx) & (cj < ny)
        out[np.clip(k[ok], 0, nl - 1), cj[ok], ci[ok]] = True
    if len(adjacency):
        _ridges(mark, v, z, x, y, n, up, adjacency, shared, off, layer, slope)
        # lowest points in the air: every neighbour over them, or none under them and a
        # face by them facing down (a keel's vertices lie level with those along it)
        lowest = np.full(len(z), np.inf)
        np.minimum.at(lowest, shared[:, 0], z[shared[:, 1]])
        np.minimum.at(lowest, shared[:, 1], z[shared[:, 0]])
        facing_down = np.zeros(len(z), dtype=bool)
        facing_down[f[down > 0.5].ravel()] = True
        eps = 1e-9 * max(float(z.max()), 1.0)  # level within rounding, at any scale
        m = np.flatnonzero(((z < lowest - eps) | ((z <= lowest + eps) & facing_down))
                           & (z > layer / 2))
        mark(np.ceil(z[m] / layer - 0.5).astype(np.int64), x[m], y[m], np.ones(len(m), bool))
    return out


def _ridges(mark, v, z, x, y, n, up, adjacency, shared, off, layer, slope) -> None:
    """Mark the layers a convex edge crosses where its corner runs out too far per layer."""
    # (within rounding: a vertical face is not facing down, coplanar faces meet flat)
    n0, n1 = n[adjacency[:, 0]], n[adjacency[:, 1]]
    down = (n0 @ up < -1e-6) & (n1 @ up < -1e-6)
    a, b = shared[:, 0], shared[:, 1]
    t = v[b] - v[a]
    convex = np.einsum("ij,ij->i", n0, v[off] - v[a]) < -1e-6 * np.linalg.norm(t, axis=1)
    rise = t @ up
    t = np.where((rise < 0)[:, None], -t, t)  # pointing up
    rise = np.abs(rise)
    h0, h1 = n0 - np.outer(n0 @ up, up), n1 - np.outer(n1 @ up, up)
    with np.errstate(invalid="ignore", divide="ignore"):
        bis = h0 / np.linalg.norm(h0, axis=1, keepdims=True) + \
            h1 / np.linalg.norm(h1, axis=1, keepdims=True)
        bis /= np.linalg.norm(bis, axis=1, keepdims=True)
        run = np.einsum("ij,ij->i", t, bis)
    sel = np.flatnonzero(down & convex & (rise > 1e-3 * np.linalg.norm(t, axis=1))
                         & (run > slope * rise))
    if not len(sel):
        return
    za, zb = z[a[sel]], z[b[sel]]
    lo, hi = np.minimum(za, zb), np.maximum(za, zb)
    k0 = np.ceil(lo / layer - 0.5).astype(np.int64)
    k1 = np.maximum(np.floor(hi / layer - 0.5).astype(np.int64), k0)
    count = k1 - k0 + 1
    e = np.repeat(np.arange(len(sel)), count)
    k = k0[e] + np.arange(len(e)) - np.repeat(np.cumsum(count) - count, count)
    zm = np.clip((k + 0.5) * layer, lo[e], hi[e])  # where the layer's mid-plane cuts it
    w = np.clip((zm - za[e]) / (zb[e] - za[e]), 0.0, 1.0)  # (no level edge is selected)
    ia, ib = a[sel][e], b[sel][e]
    px = x[ia] + w * (x[ib] - x[ia])
    py = y[ia] + w * (y[ib] - y[ia])
    mark(k, px, py, zm > layer / 2)


def support_laid_mm3(inside: np.ndarray, contacts: np.ndarray, *, pitch: float = PITCH_MM,
                     layer: float = LAYER_MM, nozzle: float = NOZZLE_MM,
                     print_layer: float = LAYER_MM) -> float:
    """Return the volume (mm³) of the supports laid under a raster from :func:`layer_raster`.

    Going down from the top layer, each layer's contacts (:func:`support_contacts`) add
    the blocks of the support grid they touch to the columns, which go on down until the
    part is under them or the plate. A column stops one contact gap short of the part over
    and under it; the interface layers under a contact's blocks, and over the part a
    column stands on, are solid; the rest is the base (its lines' share of the area, and a
    sheath around each island); on the plate the base is widened by the flange, around
    the part, at the flange's density. See the module's docstring.

    Parameters
    ----------
    inside, contacts : (layers, ny, nx) bool
    pitch, layer : float
        The raster's cell and layer, mm.
    nozzle, print_layer : float
        The printer's nozzle and layer, mm: the support lines' width and spacing.
    """
    nl = inside.shape[0]
    if nl < 2 or not contacts.any():
        return 0.0
    spacing = _line_spacing(nozzle, print_layer)
    grid = SUPPORT_SPACING_MM + spacing
    base = spacing / grid
    gap = int(round(CONTACT_GAP_MM / layer))
    solid = max(1, int(round(INTERFACE_LAYERS * print_layer / layer)))
    pad = int(math.ceil(max(grid, FLANGE_MM) / pitch)) + 1
    # where the contacts are (flat indices: np.nonzero of a 3-d array is 20x slower)
    kk, rest = np.divmod(np.flatnonzero(contacts.ravel()), contacts.shape[1] * contacts.shape[2])
    jj, ii = np.divmod(rest, contacts.shape[2])
    inside = np.pad(inside, ((0, 0), (pad, pad), (pad, pad)))
    ny, nx = inside.shape[1:]
    # each cell's block of the support grid (its own, for cells coarser than the grid)
    step = min(pitch / grid, 1.0)
    bi = np.floor(np.arange(nx) * step + 1e-9).astype(np.int64)
    bj = np.floor(np.arange(ny) * step + 1e-9).astype(np.int64)
    # The blocks each layer's contacts touch, spread over their cells.
    touched = np.zeros((nl, bj[-1] + 1, bi[-1] + 1), dtype=bool)
    touched[kk, bj[jj + pad], bi[ii + pad]] = True
    blocks = np.repeat(np.repeat(touched, np.bincount(bj), axis=1), np.bincount(bi), axis=2)
    has = touched.any(axis=(1, 2))
    # Per layer, flat: row operations on (layers, cells) are the fast way down a column.
    outside = ~inside.reshape(nl, -1)
    flat_blocks = blocks.reshape(nl, -1)
    support = np.zeros(outside.shape, dtype=bool)
    column = np.zeros(outside.shape[1], dtype=bool)
    for k in range(nl - 1, 0, -1):
        if has[k]:
            column |= flat_blocks[k]
        column &= outside[k - 1]  # carried down until the part is under it
        support[k - 1] = column
    # From here on only the box the columns fill.
    support = support.reshape(nl, ny, nx)
    plan = support.any(axis=0)
    if not plan.any():
        return 0.0
    rows, cols = np.flatnonzero(plan.any(axis=1)), np.flatnonzero(plan.any(axis=0))
    y0, y1, x0, x1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    top = int(np.flatnonzero(support.any(axis=(1, 2)))[-1]) + 1
    sup = support[:top, y0:y1, x0:x1].reshape(top, -1)
    # Layers of support over each support cell in its column (itself counted), and under.
    over = np.zeros(sup.shape, dtype=np.int16)
    over[top - 1] = sup[top - 1]
    for k in range(top - 2, -1, -1):
        np.add(over[k + 1], 1, out=over[k])
        over[k] *= sup[k]
    under = np.zeros(sup.shape, dtype=np.int16)
    under[0] = sup[0] * min(top + 1, 32767)  # on the plate: no gap, no interface
    for k in range(1, top):
        np.add(under[k - 1], 1, out=under[k])
        under[k] *= sup[k]
    laid = sup & (over > gap) & (under > gap)
    dense = laid & ((over <= gap + solid) | (under <= gap + solid))
    blk = blocks[:, y0:y1, x0:x1].reshape(nl, -1)
    for j in range(gap + 1, gap + solid + 1):  # the interface under each contact's blocks
        dense[:min(top, nl - j)] |= laid[:min(top, nl - j)] & blk[j:j + top]
    h, w = y1 - y0, x1 - x0
    sparse = (laid & ~dense).reshape(top, h, w)
    # The sheath: one line around each island of the base, as long as its outline.
    edged = np.pad(sparse[1:], ((0, 0), (1, 1), (1, 1)))
    outline = (np.count_nonzero(edged[:, :, 1:] != edged[:, :, :-1])
               + np.count_nonzero(edged[:, 1:, :] != edged[:, :-1, :])) * pitch
    cell = pitch * pitch * layer
    volume = (np.count_nonzero(dense) + base * np.count_nonzero(sparse[1:])) * cell \
        + min(outline * spacing * layer, (1 - base) * np.count_nonzero(sparse[1:]) * cell)
    # The flange: the first layer's base widened around the part, not through it.
    flange = np.zeros((ny, nx), dtype=bool)
    flange[y0:y1, x0:x1] = sparse[0]
    dense_first = np.zeros((ny, nx), dtype=bool)
    dense_first[y0:y1, x0:x1] = dense[0].reshape(h, w)
    free = outside[0].reshape(ny, nx)
    for _ in range(int(round(FLANGE_MM / pitch))):
        flange = ndimage.binary_dilation(flange) & free
    return float(volume + FLANGE_DENSITY * np.count_nonzero(flange & ~dense_first) * cell)
