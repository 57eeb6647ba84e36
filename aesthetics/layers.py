"""The part as a slicer sees it: a raster of its layers, and the supports laid under them.

:func:`layer_raster` cuts a closed mesh (in mm, standing on the plate along an axis) into
layers and each layer's section into square cells, as a slicer cuts it into polygons;
:func:`support_laid_mm3` grows, from that raster, the supports a PrusaSlicer-style grid
support lays: a layer's part that stands out further than ``overhang_deg`` allows over the
layers below is a contact area; every contact area is widened by a margin and carried
straight down until it meets the part or the plate; the top of each column is a dense
interface, the rest a sparse base. Unlike columns under each overhanging face, this sees
what a slicer sees: a downward tip is an island in the air that gets its own widened
column however steep its faces are.

What is ours: the raster (cells of :data:`PITCH_MM`, layers of :data:`LAYER_MM`), and the
two numbers fitted to PrusaSlicer 2.5 on gielis's calibration corpus (308 shapes,
``benchmarks/bench_slicer_calibration.py``): the margin :data:`MARGIN_MM` and the base's
density :data:`BASE_DENSITY`. With them the estimate's median over the slicer's own
support volume is 1.0, and "over 10 % of the part" agrees with the slicer on 288 of the
300 shapes it sliced (per-face columns: 88 %). The interface is the profile's three 0.2 mm
layers, rounded down to whole raster layers (one). The fit holds for these layers: at
0.2 mm raster layers the estimate nearly doubles, so change :data:`LAYER_MM` only with a
new fit.

:func:`first_layer_laid` rasters the first layer's section finely and takes off the rim
where a slicer's first perimeter runs: what is left is what the first layer lays.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

__all__ = ["PITCH_MM", "LAYER_MM", "MARGIN_MM", "BASE_DENSITY", "INTERFACE_MM", "MAX_LAYERS",
           "layer_raster", "support_laid_mm3", "first_layer_laid"]

#: Raster cell, mm: the supports' margin and columns are millimetres wide.
PITCH_MM = 1.0
#: Raster layer, mm (two 0.2 mm print layers).
LAYER_MM = 0.4
#: Each contact area is widened by this much, mm (fitted; PrusaSlicer widens its contact
#: areas by a margin and closes gaps between them).
MARGIN_MM = 2.5
#: The share of a support column's volume the base lays below the interface (fitted).
BASE_DENSITY = 0.3
#: The dense interface at the top of each column, mm (the profile: 3 layers of 0.2 mm).
INTERFACE_MM = 0.6
#: At most this many raster layers and cells a side (a larger part gets coarser cells).
MAX_LAYERS = 300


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
    return np.cumsum(depth.reshape(nl + 1, ny, nx), axis=0)[:nl] > 0.5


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


def support_laid_mm3(inside: np.ndarray, *, pitch: float = PITCH_MM, layer: float = LAYER_MM,
                     overhang_deg: float = 45.0, margin: float = MARGIN_MM,
                     base_density: float = BASE_DENSITY,
                     interface: float = INTERFACE_MM) -> float:
    """Return the volume (mm³) of the supports laid under a raster from :func:`layer_raster`.

    Going down from the top layer: the cells of a layer outside the one below it and
    further out than ``overhang_deg`` (from vertical) allows over the layers below are a
    contact area; it is widened by ``margin`` and joins the support, which is carried down
    each layer until the part is under it (there it ends) or the plate. The top
    ``interface`` mm of each column (in whole raster layers, at least one) is laid solid,
    the rest at ``base_density``.

    Parameters
    ----------
    inside : (layers, ny, nx) bool
    pitch, layer : float
        The raster's cell and layer, mm.
    overhang_deg : float
        Steeper than this from vertical needs support.
    margin, base_density, interface : float
        See the module's constants.
    """
    nl = inside.shape[0]
    if nl < 2:
        return 0.0
    pad = int(math.ceil(margin / pitch))  # a widened contact area may stand out of the part
    inside = np.pad(inside, ((0, 0), (pad, pad), (pad, pad)))
    reach = layer * math.tan(math.radians(overhang_deg))  # out, per layer, unsupported
    look = max(1, int(math.ceil(pitch / reach)))  # layers down to compare with
    near = _disk(look * reach / pitch)
    widen = _disk(margin / pitch)
    support = np.zeros(inside.shape, dtype=bool)
    column = np.zeros(inside.shape[1:], dtype=bool)
    for k in range(nl - 1, 0, -1):
        over = inside[k] & ~inside[k - 1]
        if k >= look and over.any():  # held by the layers below, out to ``reach`` a layer
            over &= ~ndimage.binary_dilation(inside[k - look], near)
        if over.any():
            column |= ndimage.binary_dilation(over, widen)
        column &= ~inside[k - 1]  # carried down until the part is under it
        support[k - 1] = column
    # How many layers of support lie over each support cell in its column, itself counted.
    from_top = np.zeros(inside.shape, dtype=np.int32)
    from_top[nl - 1] = support[nl - 1]
    for k in range(nl - 2, -1, -1):
        from_top[k] = np.where(support[k], from_top[k + 1] + 1, 0)
    solid = max(1, int(math.floor(interface / layer + 1e-9)))  # whole raster layers
    dense = (support & (from_top <= solid)).sum()
    sparse = (support & (from_top > solid)).sum()
    return float((dense + base_density * sparse) * pitch * pitch * layer)
