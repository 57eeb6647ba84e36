"""The 3D view's mesh: a compact, decimated copy of a shape, embedded in a script.

Browsers refuse ``fetch`` and XHR of ``file://`` URLs, so the gallery cannot load a mesh
file beside its pages. Each shape's view mesh is written instead as ``meshes/SLUG.js``, one
call ``gielisMesh("<base64>")`` that a ``<script>`` tag loads from disk. The payload is
little-endian: a 36-byte header (magic ``GLM1``, vertex and triangle counts as uint32,
the bounding box as six float32), vertex positions quantised to uint16
per axis within the box (a 60 mm print: under 1 µm steps), and the triangles as uint16
indices (uint32 when there are 65536 vertices or more). The view recomputes normals.
"""

from __future__ import annotations

import base64
import hashlib
import struct

import numpy as np

__all__ = ["VIEW_TRIANGLES", "TRIANGLES_SLACK", "encode", "decode", "view_script", "fingerprint"]

#: Most triangles in a view mesh; finer meshes are decimated (fast-simplification).
VIEW_TRIANGLES = 2500
#: A decimated mesh may end this much over the target (quadric decimation stops near it).
TRIANGLES_SLACK = 1.1
_MAGIC = b"GLM1"
#: Cells across the box of the first vertex clustering, when decimation alone stalls.
_FIRST_CELLS = 256


def _decimate(vertices: np.ndarray, faces: np.ndarray, target: int):
    # fast-simplification (quadric decimation) is only needed for meshes above the target.
    import fast_simplification

    reduction = 1.0 - target / len(faces)
    v, f = fast_simplification.simplify(vertices.astype(np.float32), faces.astype(np.int32),
                                        target_reduction=reduction)
    return np.asarray(v, dtype=np.float64), np.asarray(f, dtype=np.int64)


def _cluster(vertices: np.ndarray, faces: np.ndarray, cells: int):
    """Merge the vertices in each of ``cells``³ cells of the box into their mean.

    Faces that lose a corner (two in one cell) are dropped, and so are repeated faces.
    """
    lo = vertices.min(axis=0)
    scale = float((vertices.max(axis=0) - lo).max()) or 1.0
    q = np.minimum(np.floor((vertices - lo) / scale * cells), cells - 1).astype(np.int64)
    cell, inv = np.unique((q[:, 0] * cells + q[:, 1]) * cells + q[:, 2], return_inverse=True)
    inv = inv.ravel()
    v = np.zeros((len(cell), 3))
    np.add.at(v, inv, vertices)
    v /= np.bincount(inv, minlength=len(cell))[:, None]
    f = inv[faces]
    f = f[(f[:, 0] != f[:, 1]) & (f[:, 1] != f[:, 2]) & (f[:, 0] != f[:, 2])]
    _, first = np.unique(np.sort(f, axis=1), axis=0, return_index=True)
    return v, f[np.sort(first)]


def _reduce(vertices: np.ndarray, faces: np.ndarray, target: int):
    """Bring a mesh to about ``target`` triangles (at most ``target * TRIANGLES_SLACK``).

    The vertices are first clustered on a grid of 256 cells across the box (a quarter
    millimetre at the print size: nothing a 3D view shows), which removes the needle-thin
    triangles of spiky genomes and pinched poles; quadric decimation, which keeps the shape
    best, stalls on those (every collapse left would flip a neighbour) with up to 15 times
    the target. Decimation follows; where it still stalls, the grid is made coarser.
    """
    v, f = vertices, faces
    cells = _FIRST_CELLS
    while len(f) > target * TRIANGLES_SLACK and cells >= 8:
        v, f = _cluster(v, f, cells)
        if len(f) > target:
            v, f = _decimate(v, f, target)
        cells //= 2
    return v, f


def encode(vertices, faces, *, max_triangles: int = VIEW_TRIANGLES) -> bytes:
    """Pack a triangle mesh into the view format (decimated to ``max_triangles``).

    Parameters
    ----------
    vertices : (n, 3) array of float
    faces : (m, 3) array of int
    max_triangles : int
        Meshes with more triangles are reduced to about this many (at most
        ``max_triangles * TRIANGLES_SLACK``).

    Returns
    -------
    bytes
        The header, the quantised positions and the indices (see the module docstring).
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if len(f) > max_triangles:
        v, f = _reduce(v, f, max_triangles)
    lo, hi = v.min(axis=0), v.max(axis=0)
    span = np.where(hi - lo > 0, hi - lo, 1.0)
    q = np.rint((v - lo) / span * 65535).astype("<u2")
    idx = f.astype("<u2" if len(v) < 65536 else "<u4")
    header = _MAGIC + struct.pack("<II", len(v), len(f)) + struct.pack("<6f", *lo, *hi)
    return header + q.tobytes() + idx.tobytes()


def decode(data: bytes) -> tuple[np.ndarray, np.ndarray]:
    """Unpack :func:`encode`'s bytes into ``(vertices, faces)`` (positions dequantised).

    Parameters
    ----------
    data : bytes
        What :func:`encode` returned.
    """
    if data[:4] != _MAGIC:
        raise ValueError("not a gielis view mesh (no GLM1 header)")
    nv, nf = struct.unpack_from("<II", data, 4)
    box = np.array(struct.unpack_from("<6f", data, 12))
    lo, hi = box[:3], box[3:]
    q = np.frombuffer(data, dtype="<u2", count=nv * 3, offset=36).reshape(nv, 3)
    width = "<u2" if nv < 65536 else "<u4"
    f = np.frombuffer(data, dtype=width, count=nf * 3, offset=36 + nv * 6).reshape(nf, 3)
    return lo + q / 65535.0 * (hi - lo), f.astype(np.int64)


def view_script(data: bytes) -> str:
    """Return the ``meshes/SLUG.js`` text: one ``gielisMesh("<base64>");`` call.

    Parameters
    ----------
    data : bytes
        :func:`encode`'s output.
    """
    return f'gielisMesh("{base64.b64encode(data).decode("ascii")}");\n'


def fingerprint(vertices) -> str:
    """Return a short hash of a mesh's shape, equal for genomes that draw the same surface.

    The vertices are scaled into the unit box and rounded to 1e-4, so genes that change
    nothing (n11-n13 when m1 = 0, say) give the same fingerprint, whatever their values.

    Parameters
    ----------
    vertices : (n, 3) array of float
        The mesh vertices, in the order the shape's grid makes them.
    """
    v = np.asarray(vertices, dtype=np.float64)
    lo, hi = v.min(axis=0), v.max(axis=0)
    scale = float((hi - lo).max()) or 1.0
    r = np.rint((v - lo) / scale * 1e4).astype(np.int64)
    return hashlib.sha1(r.tobytes()).hexdigest()[:16]
