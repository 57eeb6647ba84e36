"""Loading meshes users bring, and writing meshes for printers and other tools."""

from __future__ import annotations

import errno
import hashlib
import io
import os
import re
import stat
import uuid
import zipfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from .atomic import atomic_path
from .dxf import export_dxf, load_dxf
from .errors import MeshError, OptionError, ParameterError, escaped
from .readers import check_glb, check_off, check_ply, check_zip, read_stl, weld

__all__ = ["load_mesh", "export_mesh", "scale_for_print", "EXPORTERS", "register_exporter",
           "READERS", "Reader", "register_reader", "reader_extensions"]

#: The largest coordinate magnitude read: products of two coordinates (areas, the cross
#: products of edges) pass the largest double (1.8e308) from about 1.3e154.
MAX_COORDINATE = 1e150

Exporter = Callable[[trimesh.Trimesh, Path], None]
#: Exporters keyed by file extension; add one with :func:`register_exporter`.
EXPORTERS: dict[str, Exporter] = {}


def register_exporter(*exts: str):
    """Register the decorated ``fn(mesh, path)`` as the exporter for ``exts``.

    Parameters
    ----------
    *exts : str
        File extensions, with or without the dot.
    """
    def deco(fn: Exporter) -> Exporter:
        for e in exts:
            EXPORTERS[e.lower().lstrip(".")] = fn
        return fn
    return deco


def _trimesh_exporter(file_type: str) -> Exporter:
    def export(mesh: trimesh.Trimesh, path: Path) -> None:
        data = mesh.export(file_type=file_type)
        path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return export


def _content_uuids(model: bytes) -> bytes:
    parts = re.split(rb'UUID="[^"]*"', model)
    seed = hashlib.sha256(b'UUID=""'.join(parts)).hexdigest()
    ids = [str(uuid.uuid5(uuid.NAMESPACE_OID, f"{seed}-{i}")).encode()
           for i in range(len(parts) - 1)]
    return parts[0] + b"".join(b'UUID="' + u + b'"' + p
                               for u, p in zip(ids, parts[1:], strict=True))


#: Significant digits of a 3MF's coordinates: the float32 values a binary STL stores, in
#: the 9 digits that read back as exactly those, so a shape's 3MF and STL hold one mesh
#: (and the print checks, which read coordinates as float32, give both one verdict; at 7
#: digits the 3MF moved vertices by up to 6 µm and a part at the supports' limit passed as
#: STL and failed as 3MF). trimesh writes the shortest text that reads back as the
#: float64, up to 17 digits; the digits past a float32's are noise.
MODEL_DIGITS = 9


def _significant(values: np.ndarray, digits: int) -> np.ndarray:
    """Round each value to ``digits`` significant digits (the float nearest that decimal)."""
    v = np.asarray(values, dtype=np.float64)
    mag = np.abs(v)
    exp = np.floor(np.log10(np.where(mag > 0, mag, 1.0))).astype(np.int64)
    places = np.clip(digits - 1 - exp, -22, 22)  # powers of ten exact as floats
    out = np.empty_like(v)
    # Dividing the integer by an exact power of ten gives the float nearest the decimal,
    # whose shortest text is that decimal (multiplying by 10**-places would not).
    up = places >= 0
    out[up] = np.round(v[up] * 10.0 ** places[up]) / 10.0 ** places[up]
    out[~up] = np.round(v[~up] / 10.0 ** -places[~up]) * 10.0 ** -places[~up]
    return out


def _export_3mf(mesh: trimesh.Trimesh, path: Path) -> None:
    # Bytes that depend on the mesh only, so one shape always gives one file (a gallery's
    # download equals what its "make it yourself" command writes): trimesh stamps each zip
    # entry with the time and each object with a random UUID; both are replaced here, the
    # UUIDs by ones derived from the model's content (uuid5).
    stored = np.asarray(mesh.vertices, dtype=np.float32).astype(np.float64)  # as the STL
    short = trimesh.Trimesh(_significant(stored, MODEL_DIGITS), mesh.faces, process=False)
    src = zipfile.ZipFile(io.BytesIO(short.export(file_type="3mf")))
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as out:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename.endswith(".model"):
                data = _content_uuids(data)
            fixed = zipfile.ZipInfo(info.filename, date_time=(1980, 1, 1, 0, 0, 0))
            fixed.compress_type, fixed.external_attr = info.compress_type, info.external_attr
            out.writestr(fixed, data)
    path.write_bytes(buf.getvalue())


EXPORTERS.update({
    "stl": _trimesh_exporter("stl"),  # binary STL
    "3mf": _export_3mf,
    "obj": _trimesh_exporter("obj"),
    "ply": _trimesh_exporter("ply"),
})
register_exporter("dxf")(lambda mesh, path: export_dxf(mesh, path))


@dataclass(frozen=True)
class Reader:
    """How :func:`load_mesh` reads one format.

    Attributes
    ----------
    read : callable
        ``read(path) -> trimesh.Trimesh | trimesh.Scene``; may raise :class:`MeshError`
        (passed on as it is) or anything else (reported as "could not be parsed").
    check : callable or None
        ``check(path, size)``, run first: refuses, with a :class:`MeshError`, a file whose
        header declares more than its ``size`` bytes hold (or a zip bomb).
    scan : bool
        Whether a folder scan (``gielis score FOLDER``) takes files with this extension.
    """

    read: Callable[[Path], object]
    check: Callable[[Path, int], None] | None = None
    scan: bool = True


#: Readers keyed by file extension; add one with :func:`register_reader`. An extension
#: with no reader is tried with trimesh, which names what it cannot read.
READERS: dict[str, Reader] = {}


def register_reader(*exts: str, check: Callable[[Path, int], None] | None = None,
                    scan: bool = True):
    """Register the decorated ``fn(path)`` as the reader for ``exts`` (see :class:`Reader`).

    Parameters
    ----------
    *exts : str
        File extensions, with or without the dot.
    check : callable, optional
        ``check(path, size)`` run before the reader.
    scan : bool
        Whether folder scans take files with these extensions (default True).
    """
    def deco(fn: Callable[[Path], object]) -> Callable[[Path], object]:
        for e in exts:
            READERS[e.lower().lstrip(".")] = Reader(fn, check, scan)
        return fn
    return deco


def reader_extensions() -> frozenset[str]:
    """Return the extensions a folder scan takes: every reader's with ``scan`` on."""
    return frozenset(e for e, r in READERS.items() if r.scan)


def _read_trimesh(path: Path):
    return trimesh.load(str(path), force=None, process=False)


# The formats trimesh loads as meshes or scenes (its point-cloud and 2-D formats are
# not meshes to score), with the header checks that refuse a bomb before it is allocated.
register_reader("stla", "stlb", "obj", "gltf", "dae", "xaml", "3dxml", "step",
                "stp")(_read_trimesh)
register_reader("3mf", "zae", check=check_zip)(_read_trimesh)
register_reader("zip", check=check_zip, scan=False)(_read_trimesh)  # any archive: named only
register_reader("ply", check=check_ply)(_read_trimesh)
register_reader("off", check=check_off)(_read_trimesh)
register_reader("glb", check=check_glb)(_read_trimesh)
register_reader("stl")(lambda path: read_stl(path, path.read_bytes()))
register_reader("dxf")(load_dxf)


def scale_for_print(mesh: trimesh.Trimesh, size_mm: float) -> trimesh.Trimesh:
    """Return a copy scaled so its longest bounding-box side is ``size_mm``.

    The copy is centred in x and y and stands on z = 0 (the build plate).

    Parameters
    ----------
    mesh : trimesh.Trimesh
    size_mm : float
        Length of the longest side, millimetres.
    """
    if not (np.isfinite(size_mm) and size_mm > 0):
        raise OptionError("size_mm", f"{size_mm} is out of range: give a positive length in mm")
    # on the vertex array, not mesh.copy() + apply_scale: 70 ms of cache copies and
    # transforms for a 4k-vertex mesh against well under 1 ms (every candidate is scaled)
    v = np.asarray(mesh.vertices, dtype=np.float64)
    ext = float((v.max(axis=0) - v.min(axis=0)).max()) if len(v) else 0.0
    if ext <= 0:
        raise ParameterError("cannot scale a mesh with zero extent")
    v = v * (size_mm / ext)
    lo, hi = v.min(axis=0), v.max(axis=0)
    v -= [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]]
    # centring leaves rounding noise (1e-17 mm) where a coordinate is 0: make it 0, so
    # files write it as such (a 3MF's text would hold it with fewer digits)
    v[np.abs(v) < size_mm * 1e-12] = 0.0
    return trimesh.Trimesh(v, np.array(mesh.faces), process=False)


def export_mesh(mesh: trimesh.Trimesh, path: str | Path, *, size_mm: float | None = None) -> Path:
    """Write ``mesh`` in the format its extension names (stl, 3mf, obj, ply, dxf).

    STL is binary. The file is written to a temporary name beside it and renamed, so an
    interrupted export never leaves a half-written file. ``size_mm`` scales the longest
    side for printing (see :func:`scale_for_print`).
    """
    path = Path(path)
    ext = path.suffix.lower().lstrip(".")
    if ext not in EXPORTERS:
        raise ParameterError(f"{path}: unknown output format {ext!r}; use one of "
                             f"{', '.join(sorted(EXPORTERS))}")
    if size_mm is not None:
        mesh = scale_for_print(mesh, size_mm)
    with atomic_path(path) as tmp:
        EXPORTERS[ext](mesh, tmp)
    return path


def _flatten(obj, path) -> trimesh.Trimesh:
    if isinstance(obj, trimesh.Scene):
        geoms = [g for g in obj.dump() if isinstance(g, trimesh.Trimesh)]
        if not geoms:
            raise MeshError(path, "holds no triangle mesh (a scene with no mesh geometry)")
        obj = trimesh.util.concatenate(geoms) if len(geoms) > 1 else geoms[0]
    if isinstance(obj, trimesh.PointCloud):
        raise MeshError(path, "has no faces (only points)")
    if not isinstance(obj, trimesh.Trimesh):
        raise MeshError(path, f"has no faces (holds a {type(obj).__name__}, not a triangle "
                        "mesh)")
    return obj


def load_mesh(path: str | Path) -> trimesh.Trimesh:
    """Load any mesh file trimesh reads (and DXF) as one ``trimesh.Trimesh``.

    Scenes are flattened into one mesh, and corners at one position are welded into one
    vertex (:func:`gielis.shapes.readers.weld`: UV and normal seams do not split it, and the
    tolerance is relative to the mesh's size). Faults raise :class:`gielis.MeshError` whose
    message names the file and the fault in plain words: missing, a symlink loop,
    unreadable, empty, truncated, garbage, over a resource limit (zip bombs, headers that
    declare more than the file holds), no faces, face indices past the vertex count, or
    non-finite coordinates.

    Parameters
    ----------
    path : str or Path
        The mesh file; its extension names the format.
    """
    path = Path(path)
    size = _check_path(path)
    ext = path.suffix.lower().lstrip(".")
    reader = READERS.get(ext, Reader(_read_trimesh))
    if reader.check is not None:
        reader.check(path, size)
    obj = _parse(path, ext, reader.read)
    mesh = _flatten(obj, path)
    if len(mesh.faces) == 0:
        raise MeshError(path, "has no faces")
    faces = np.asarray(mesh.faces)
    if faces.min() < 0 or faces.max() >= len(mesh.vertices):
        bad = int(faces.max()) if faces.max() >= len(mesh.vertices) else int(faces.min())
        raise MeshError(path, f"has a face that refers to vertex index {bad}, but the file "
                        f"holds only {len(mesh.vertices)} vertices (a corrupt face list)")
    if not np.all(np.isfinite(mesh.vertices)):
        bad = int((~np.isfinite(mesh.vertices)).any(axis=1).sum())
        raise MeshError(path, f"has {bad} vertices with NaN or infinite coordinates")
    big = float(np.abs(mesh.vertices).max())
    if big > MAX_COORDINATE:
        raise MeshError(path, f"has coordinates as large as {big:.3g}: its size overflows "
                        "(areas and volumes pass the largest double, about 1.8e308); "
                        "rescale the file")
    mesh = weld(mesh)
    mesh.remove_unreferenced_vertices()
    return mesh


def _check_path(path: Path) -> int:
    """Return the file's size; raise every path problem as a MeshError."""
    try:
        st = os.stat(path)
    except OSError as e:
        if e.errno == errno.ELOOP:
            raise MeshError(path, "is a symlink loop (a link that leads back to itself)") \
                from None
        if e.errno in (errno.ENOENT, errno.ENOTDIR):
            raise MeshError(path, "no such file") from None
        raise MeshError(path, f"cannot be read ({e.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        if not os.access(path, os.R_OK | os.X_OK):
            raise MeshError(path, "is a folder that cannot be read (permission denied)")
        raise MeshError(path, "is a folder, not a mesh file")
    if not stat.S_ISREG(st.st_mode):  # a pipe or device would block the reader forever
        raise MeshError(path, "is not a regular file (a pipe, socket or device)")
    try:
        with open(path, "rb"):
            pass
    except OSError as e:
        raise MeshError(path, f"cannot be read ({e.strerror})") from None
    if st.st_size == 0:
        raise MeshError(path, "is empty (0 bytes)")
    return int(st.st_size)


def _parse(path: Path, ext: str, read: Callable[[Path], object]):
    try:
        return read(path)
    except MeshError:
        raise
    except MemoryError:
        raise MeshError(path, "needs more memory than is free to read") from None
    except Exception as e:  # noqa: BLE001  (trimesh raises many kinds for garbage input)
        raise MeshError(path, f"could not be parsed as {ext.upper() or 'a mesh'} "
                        f"({_parser_message(e)})") from None


def _parser_message(e: BaseException) -> str:
    text = str(e).strip()
    if isinstance(e, ModuleNotFoundError):
        return f"reading it needs the Python package {e.name!r}, which is not installed"
    if isinstance(e, IndexError) or "outside the range" in text:
        return "a face refers to a vertex index past the vertex count"
    # A parser quotes the bytes it choked on: escaped, they cannot break a line or a
    # terminal, and the reason says what they are.
    return escaped((text.splitlines()[0] if text else type(e).__name__)[:120])
