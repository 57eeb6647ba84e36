"""Loading meshes users bring, and writing meshes for printers and other tools."""

from __future__ import annotations

import hashlib
import io
import re
import uuid
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import trimesh

from .atomic import atomic_path
from .dxf import export_dxf, load_dxf
from .errors import MeshError, ParameterError

__all__ = ["load_mesh", "export_mesh", "scale_for_print", "EXPORTERS", "register_exporter"]

Exporter = Callable[[trimesh.Trimesh, Path], None]
#: Exporters keyed by file extension; add one with :func:`register_exporter`.
EXPORTERS: dict[str, Exporter] = {}


def register_exporter(*exts: str):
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
    return parts[0] + b"".join(b'UUID="' + u + b'"' + p for u, p in zip(ids, parts[1:], strict=True))


def _export_3mf(mesh: trimesh.Trimesh, path: Path) -> None:
    # Bytes that depend on the mesh only, so one shape always gives one file (a gallery's
    # download equals what its "make it yourself" command writes): trimesh stamps each zip
    # entry with the time and each object with a random UUID; both are replaced here, the
    # UUIDs by ones derived from the model's content (uuid5).
    src = zipfile.ZipFile(io.BytesIO(mesh.export(file_type="3mf")))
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


def scale_for_print(mesh: trimesh.Trimesh, size_mm: float) -> trimesh.Trimesh:
    """A copy scaled so its longest bounding-box side is ``size_mm``, centred in x and y
    and standing on z = 0 (the build plate).
    """
    if not (np.isfinite(size_mm) and size_mm > 0):
        raise ParameterError(f"--size-mm {size_mm} is out of range: give a positive length in mm")
    out = mesh.copy()
    ext = float(out.extents.max())
    if ext <= 0:
        raise ParameterError("cannot scale a mesh with zero extent")
    out.apply_scale(size_mm / ext)
    lo, hi = out.bounds
    out.apply_translation([-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]])
    return out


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

    Scenes are flattened into one mesh. Faults raise :class:`gielis.MeshError` whose
    message names the file and the fault: missing or unreadable, empty, truncated,
    garbage, no faces, or non-finite coordinates.
    """
    path = Path(path)
    if not path.exists():
        raise MeshError(path, "no such file")
    if path.is_dir():
        raise MeshError(path, "is a folder, not a mesh file")
    if not path.is_file():  # a pipe or device would block the reader forever
        raise MeshError(path, "is not a regular file (a pipe, socket or device)")
    try:
        size = path.stat().st_size
        with open(path, "rb"):
            pass
    except OSError as e:
        raise MeshError(path, f"cannot be read ({e.strerror})") from None
    if size == 0:
        raise MeshError(path, "is empty (0 bytes)")
    ext = path.suffix.lower().lstrip(".")
    if ext == "stl":
        _check_stl(path, size)
    try:
        if ext == "dxf":
            obj = load_dxf(path)
        else:
            obj = trimesh.load(str(path), force=None, process=False)
    except MeshError:
        raise
    except Exception as e:  # trimesh raises many kinds for garbage input
        msg = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise MeshError(path, f"could not be parsed as {ext.upper() or 'a mesh'} ({msg[:120]})") \
            from None
    mesh = _flatten(obj, path)
    if len(mesh.faces) == 0:
        raise MeshError(path, "has no faces")
    if not np.all(np.isfinite(mesh.vertices)):
        bad = int((~np.isfinite(mesh.vertices)).any(axis=1).sum())
        raise MeshError(path, f"has {bad} vertices with NaN or infinite coordinates")
    # STL stores each triangle's corners separately: weld them so the mesh is connected.
    mesh.merge_vertices()
    mesh.remove_unreferenced_vertices()
    return mesh


def _check_stl(path: Path, size: int) -> None:
    """Catch truncated binary STLs, which trimesh may otherwise read partly."""
    with open(path, "rb") as f:
        head = f.read(84)
    if head[:5].lower() == b"solid":
        # Could be ASCII; binary files sometimes start with "solid" too: check the count.
        if len(head) == 84:
            n = int.from_bytes(head[80:84], "little")
            if 84 + 50 * n == size:
                return
        return
    if size < 84:
        raise MeshError(path, f"is truncated: {size} bytes, a binary STL header alone is 84")
    n = int.from_bytes(head[80:84], "little")
    if n == 0:
        raise MeshError(path, "has no faces (binary STL with a triangle count of 0)")
    expected = 84 + 50 * n
    if 50 * n > 100 * size:  # not a cut-off file: the count itself is garbage
        raise MeshError(path, f"is not a valid STL: its header claims {n} triangles "
                        f"({expected} bytes) but the file has {size} bytes")
    if size < expected:
        raise MeshError(path, f"is truncated: header says {n} triangles ({expected} bytes), "
                        f"file has {size} bytes")
