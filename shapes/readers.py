"""What :func:`gielis.shapes.load_mesh` checks before and after a parser runs.

- STL is read here, not by trimesh: binary or ASCII is decided by size arithmetic
  (``84 + 50 * n == size`` means binary whatever the header says, as slicers do); an ASCII
  file may have a UTF-8 BOM or blank lines before ``solid``; a binary file may have trailing
  bytes or a count field of 0 over a body of whole triangles.
- Resource caps: a zip container (3MF, ZAE) may not unpack to more than
  :data:`MAX_UNPACKED_BYTES`, nor any large member inflate more than
  :data:`MAX_ZIP_RATIO` times; PLY, OFF and GLB headers may not declare more data than the
  file can hold. A bomb is refused before anything is allocated.
- Welding by position (:func:`weld`): corners at one place become one vertex whatever
  their UV or normal seams, with a tolerance relative to the mesh's size, so 1e30 and
  1e-9 coordinates weld as 1 does.
"""

from __future__ import annotations

import json
import re
import struct
import zipfile
from pathlib import Path

import numpy as np
import trimesh

from .errors import MeshError

__all__ = ["MAX_UNPACKED_BYTES", "MAX_ZIP_RATIO", "WELD_CELLS", "WELD_TOLERANCE",
           "check_glb", "check_off", "check_ply", "check_zip", "read_stl", "weld"]

#: The most a zip-packed mesh (3MF, ZAE) may unpack to, bytes: a 3MF of 1.5 million
#: triangles is about 150 MB of XML.
MAX_UNPACKED_BYTES = 256 * 2**20

#: The largest inflation a zip member over 1 MiB may have. Mesh XML compresses about 5-20
#: times; zeros (what bombs hold) about 1000 times.
MAX_ZIP_RATIO = 200

#: Grid cells per axis of the weld, across the longest bounding-box side: 2**21 - 1, so the
#: three cell indices pack into one int64 (sorting one int64 key is ~6x faster than rows).
#: A cell is 4.8e-7 of the size: 0.05 um on a 100 mm part, far below any printer.
WELD_CELLS = 2**21 - 1

#: Weld tolerance as a fraction of the mesh's longest bounding-box side.
WELD_TOLERANCE = 1.0 / WELD_CELLS

_STL_RECORD = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
_BOM = b"\xef\xbb\xbf"


def read_stl(path: Path, data: bytes) -> trimesh.Trimesh:
    """Parse a binary or ASCII STL (see the module text for how it is told apart).

    Raises
    ------
    MeshError
        Truncated, garbage, or holding no triangle, in plain words.
    """
    size = len(data)
    if size >= 84:
        n = int.from_bytes(data[80:84], "little")
        if 84 + 50 * n == size and n > 0:
            return _binary(data, n)
    text = data[len(_BOM):] if data.startswith(_BOM) else data
    head = text[:4096]
    # ASCII never holds a NUL byte; binary records nearly always do (the attribute bytes).
    if head.lstrip()[:5].lower() == b"solid" and b"facet" in head.lower() \
            and b"\0" not in head:
        return _ascii(path, text)
    if text.lstrip()[:5].lower() == b"solid" and size < 134:
        raise MeshError(path, "has no faces (an ASCII STL with no facet)")
    return _binary_loose(path, data)


def _binary(data: bytes, n: int) -> trimesh.Trimesh:
    rec = np.frombuffer(data, dtype=_STL_RECORD, count=n, offset=84)
    corners = rec["corners"].astype(np.float64).reshape(-1, 3)
    return trimesh.Trimesh(corners, np.arange(3 * n).reshape(-1, 3), process=False)


def _binary_loose(path: Path, data: bytes) -> trimesh.Trimesh:
    size = len(data)
    if size < 84:
        raise MeshError(path, f"is truncated: {size} bytes, a binary STL header alone is 84")
    n = int.from_bytes(data[80:84], "little")
    whole = (size - 84) // 50
    if n == 0:
        if whole == 0:
            raise MeshError(path, "has no faces (binary STL with a triangle count of 0)")
        # Some exporters never fill the count in: the body itself says how many there are.
        return _binary(data, whole)
    if _is_text(data):  # a text file named .stl: neither kind of STL
        raise MeshError(path, "is not an STL: it is a text file that does not begin with "
                        "'solid' (as an ASCII STL does) and is not a binary STL")
    if 50 * n > 100 * size:  # not a cut-off file: the count itself is garbage
        raise MeshError(path, f"is not a valid STL: its header claims {n} triangles "
                        f"({84 + 50 * n} bytes) but the file has {size} bytes")
    if n > whole:
        raise MeshError(path, f"is truncated: header says {n} triangles ({84 + 50 * n} "
                        f"bytes), file has {size} bytes")
    return _binary(data, n)  # trailing bytes after the last triangle are ignored


def _is_text(data: bytes) -> bool:
    """Return True when the first 4 KiB are text: UTF-8 without NUL or control bytes.

    Binary STL records hold NUL bytes (attribute words, small floats) nearly always.
    """
    head = data[:4096]
    if b"\0" in head:
        return False
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError as e:  # a character cut at the 4 KiB mark is still text
        if e.start < len(head) - 4:
            return False
        text = head[:e.start].decode("utf-8")
    return all(c.isprintable() or c in "\t\n\r\f" for c in text)


_FLOAT = rb"([-+0-9.eEinfINFaA]+)"
_VERTEX = re.compile(rb"vertex\s+" + _FLOAT + rb"\s+" + _FLOAT + rb"\s+" + _FLOAT,
                     re.IGNORECASE)


def _ascii(path: Path, text: bytes) -> trimesh.Trimesh:
    low = text.lower()
    facets = low.count(b"endfacet")
    found = _VERTEX.findall(text)
    if facets == 0 or len(found) < 3:
        raise MeshError(path, "has no faces (an ASCII STL with no complete facet)")
    if b"endsolid" not in low or len(found) != 3 * facets:
        raise MeshError(path, f"is truncated: an ASCII STL cut off after {facets} complete "
                        "facets (no 'endsolid' line)" if b"endsolid" not in low else
                        f"is not a valid ASCII STL: {len(found)} vertex lines for "
                        f"{facets} facets (each facet needs 3)")
    try:
        corners = np.array(found, dtype=np.float64).reshape(-1, 3)
    except ValueError:
        raise MeshError(path, "is not a valid ASCII STL: a vertex line holds something "
                        "that is not a number") from None
    return trimesh.Trimesh(corners, np.arange(len(corners)).reshape(-1, 3), process=False)


def check_zip(path: Path, size: int) -> None:
    """Refuse a zip container (3MF, ZAE) that is not one or would unpack too far."""
    try:
        with zipfile.ZipFile(path) as z:
            members = z.infolist()
    except (zipfile.BadZipFile, OSError, ValueError, EOFError):
        raise MeshError(path, "is not a valid zip container (3MF and ZAE files are zip "
                        "archives); it may be truncated or not a mesh") from None
    total = sum(m.file_size for m in members)
    if total > MAX_UNPACKED_BYTES:
        raise MeshError(path, f"would unpack to {total / 2**20:.0f} MiB, over the "
                        f"{MAX_UNPACKED_BYTES // 2**20} MiB limit for a zip-packed mesh "
                        "(refused as a possible zip bomb)")
    for m in members:
        if m.file_size > 2**20 and m.file_size > MAX_ZIP_RATIO * max(m.compress_size, 1):
            raise MeshError(path, f"member {m.filename!r} inflates "
                            f"{m.file_size / max(m.compress_size, 1):.0f} times "
                            f"(limit {MAX_ZIP_RATIO}): refused as a possible zip bomb")


def _header_lines(path: Path, limit: int = 65536) -> list[bytes]:
    with open(path, "rb") as f:
        return f.read(limit).splitlines()


_PLY_SIZES = {"char": 1, "uchar": 1, "int8": 1, "uint8": 1, "short": 2, "ushort": 2,
              "int16": 2, "uint16": 2, "int": 4, "uint": 4, "int32": 4, "uint32": 4,
              "float": 4, "float32": 4, "double": 8, "float64": 8}


def check_ply(path: Path, size: int) -> None:
    """Refuse a PLY whose header declares more data than ``size`` bytes hold."""
    lines = _header_lines(path)
    if not lines or lines[0].strip() != b"ply":
        return  # the parser reports it
    binary, elements, need = False, [], 0
    for raw in lines[1:]:
        words = raw.decode("latin-1").split()
        if not words:
            continue
        if words[0] == "format":
            binary = len(words) > 1 and words[1].startswith("binary")
        elif words[0] == "element" and len(words) >= 3:
            count = int(words[2]) if words[2].isdigit() else 0
            elements.append([words[1], count, 0])
        elif words[0] == "property" and elements:
            # Minimal bytes per row: a scalar's size (binary) or "0 " (ASCII); a list needs
            # at least its count.
            width = _PLY_SIZES.get(words[2 if words[1] == "list" else 1], 1) if \
                len(words) > 2 else 1
            elements[-1][2] += width if binary else 2
        elif words[0] == "end_header":
            break
    names = [e[0] for e in elements]
    if any(n in ("tristrips", "tristrip") for n in names) and "face" not in names:
        raise MeshError(path, "holds triangle strips (a 'tristrips' element), which gielis "
                        "does not read; export it with plain triangle faces")
    for name, count, row in elements:
        need += count * max(row, 1)
        if need > size:
            raise MeshError(path, f"declares {count} {name} records in its header, more "
                            f"than its {size} bytes can hold (a corrupt or hostile header)")


def check_off(path: Path, size: int) -> None:
    """Refuse an OFF whose counts need more than ``size`` bytes."""
    lines = [x for x in _header_lines(path, 4096) if x.strip() and not x.startswith(b"#")]
    if not lines or not lines[0].strip().upper().endswith(b"OFF"):
        return
    words = lines[0].split()[1:] or (lines[1].split() if len(lines) > 1 else [])
    try:
        nv, nf = int(words[0]), int(words[1])
    except (IndexError, ValueError):
        return
    # A vertex line is at least "0 0 0\n", a triangle line at least "3 0 1 2\n".
    if nv < 0 or nf < 0 or 6 * nv + 8 * nf > size:
        raise MeshError(path, f"declares {nv} vertices and {nf} faces in its header, more "
                        f"than its {size} bytes can hold (a corrupt or hostile header)")


def check_glb(path: Path, size: int) -> None:
    """Refuse a GLB whose chunks or accessors claim more than ``size`` bytes."""
    with open(path, "rb") as f:
        head = f.read(20)
    if len(head) < 20 or head[:4] != b"glTF":
        raise MeshError(path, "is not a GLB file (no 'glTF' header); it may be truncated")
    _, _, length, json_len = struct.unpack("<4sIII", head[:16])
    if length > size or json_len > size - 20:
        raise MeshError(path, f"is truncated or corrupt: its header declares {length} bytes "
                        f"but the file has {size}")
    with open(path, "rb") as f:
        f.seek(20)
        try:
            doc = json.loads(f.read(json_len))
        except (ValueError, UnicodeDecodeError):
            raise MeshError(path, "is corrupt: its JSON chunk does not parse") from None
    if not isinstance(doc, dict):
        raise MeshError(path, "is corrupt: its JSON chunk is not an object")
    for acc in doc.get("accessors") or []:
        count = acc.get("count", 0) if isinstance(acc, dict) else 0
        if not isinstance(count, int) or count < 0 or count > size:
            raise MeshError(path, f"declares an accessor of {count} items, more than its "
                            f"{size} bytes can hold (a corrupt or hostile file)")


def weld(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Merge corners closer than :data:`WELD_TOLERANCE` × the mesh's size into one vertex.

    Positions alone decide (UV and normal seams are ignored), on coordinates normalised to
    the bounding box, so the result does not depend on the file's units. First every
    vertex goes to its cell of a grid of :data:`WELD_CELLS` across the longest side; then
    kept vertices within :data:`_STRADDLE` of a cell boundary are merged with those just
    across it, so two corners that coincide up to rounding are joined even when they fall
    on either side of a boundary (the seams between the parts of an assembly, each part
    placed by its own transform, do).
    The kept vertex keeps its original coordinates. Faces are kept as they are.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    """
    v = np.asarray(mesh.vertices, dtype=np.float64)
    lo, hi = v.min(axis=0), v.max(axis=0)
    ext = float((hi - lo).max())
    if not ext > 0:
        return mesh
    grid = np.rint((v - lo) * (WELD_CELLS / ext)).astype(np.int64)
    np.clip(grid, 0, WELD_CELLS, out=grid)
    key = (grid[:, 0] << 42) | (grid[:, 1] << 21) | grid[:, 2]
    _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    kept = v[first]
    label = _near_groups(grid[first], WELD_CELLS / ext * (kept - lo))
    if label is not None:  # corners in neighbouring cells, closer than a cell: one vertex
        _, first2, inverse2 = np.unique(label, return_index=True, return_inverse=True)
        kept, inverse = kept[first2], inverse2.reshape(-1)[inverse]
    faces = inverse[np.asarray(mesh.faces)]
    return trimesh.Trimesh(kept, faces, process=False)


#: How near a cell boundary (in cells) a corner must be for the weld to look across it,
#: and so the largest gap it closes there: far above rounding, far below a cell.
_STRADDLE = 0.05


def _near_groups(cells: np.ndarray, scaled: np.ndarray) -> np.ndarray | None:
    """Labels joining points (in cell units) that straddle a cell boundary; None if none do.

    Only points within :data:`_STRADDLE` of a face of their cell can have such a
    neighbour: the few of them are paired with a k-d tree (SciPy, a trimesh dependency).
    """
    near = np.flatnonzero((np.abs(scaled - cells) > 0.5 - _STRADDLE).any(axis=1))
    if len(near) < 2:
        return None
    from scipy.sparse import coo_matrix  # lazy: only meshes with near-duplicate corners
    from scipy.sparse.csgraph import connected_components  # (the same)
    from scipy.spatial import cKDTree  # (the same)

    pairs = cKDTree(scaled[near]).query_pairs(r=2 * _STRADDLE, output_type="ndarray")
    if len(pairs) == 0:
        return None
    n = len(scaled)
    i, j = near[pairs[:, 0]], near[pairs[:, 1]]
    graph = coo_matrix((np.ones(len(i), dtype=np.int8), (i, j)), shape=(n, n))
    return connected_components(graph, directed=False)[1]
