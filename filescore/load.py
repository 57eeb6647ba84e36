"""Loading a user's mesh file for scoring: the faults ``gielis.load_mesh`` leaves, and size.

``gielis.load_mesh`` already rejects missing, empty, truncated, garbage, hostile
(over a resource limit), face-less and non-finite files, and welds corners by position.
Two more kinds reach scoring otherwise: meshes whose triangles have no area (nothing to
render, every histogram empty; a mesh with only some is scored as it is, with a note) and
non-regular paths (a FIFO would block the reader forever). Meshes over the triangle limit
are simplified, because render and measure time grow with the triangle count while the
scores barely move (an 8k-triangle supershape differs from a 64k one in 0.6 % of
silhouette pixels, as measured when the renderer was chosen).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from gielis.shapes import MeshError, load_mesh

from .record import is_regular_file

__all__ = ["prepare_mesh", "simplify_to", "MAX_TRIANGLES"]

#: Default triangle limit: well above a resolution-256 supershape (130k), and a 200k-triangle
#: mesh still renders in a fraction of a second under llvmpipe.
MAX_TRIANGLES = 200_000

#: A face counts as zero-area below this fraction of the squared bounding-box diagonal:
#: relative, so the test does not depend on the file's units.
_AREA_EPS = 1e-14


def prepare_mesh(path: str | Path, *, max_triangles: int | None = MAX_TRIANGLES
                 ) -> tuple[trimesh.Trimesh, list[str], int | None]:
    """Load ``path`` and make it fit to score.

    Returns
    -------
    mesh : trimesh.Trimesh
    notes : list of str
        What was noticed or done (zero-area faces, simplification).
    simplified_from : int or None
        The original triangle count when the mesh was simplified.

    Raises
    ------
    gielis.MeshError
        With a one-line fault for every kind of file that cannot be scored.
    """
    path = Path(path)
    if path.exists() and not path.is_dir() and not is_regular_file(path):
        raise MeshError(path, "is not a regular file (a pipe, socket or device)")
    try:
        mesh = load_mesh(path)
    except MeshError as e:
        raise MeshError(path, _plainer(e.fault)) from None
    notes: list[str] = []
    ext = float(mesh.extents.max())
    if not ext > 0:
        raise MeshError(path, "has all its vertices at one point (zero size)")
    # Areas on coordinates scaled to the bounding box: 1e-9 and 1e30 files compare alike.
    tri = (np.asarray(mesh.vertices) / ext)[np.asarray(mesh.faces)]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    diag2 = float(np.sum((mesh.extents / ext) ** 2))
    degenerate = ~(area > _AREA_EPS * diag2)
    if degenerate.all():
        raise MeshError(path, f"all {len(area)} faces have zero area (degenerate triangles)")
    if degenerate.any():
        # Kept, not dropped: removing them can open a closed mesh (a supershape's pole fan
        # may hold zero-area slivers) and change what printability reports about the file.
        notes.append(f"{int(degenerate.sum())} of {len(area)} faces have zero area")
    simplified_from = None
    if max_triangles is not None and len(mesh.faces) > max_triangles:
        n = len(mesh.faces)
        mesh = simplify_to(mesh, max_triangles, path)
        simplified_from = n
        notes.append(f"simplified from {n} to {len(mesh.faces)} triangles")
    return mesh, notes, simplified_from


#: load_mesh names trimesh's class for files that hold something other than triangles;
#: users know these by what they lack.
_KINDS = {
    "PointCloud": "has no faces (only vertices: it reads as a point cloud)",
    "Path3D": "has no faces (only lines or curves)",
    "Path2D": "has no faces (a 2D drawing)",
}


def _plainer(fault: str) -> str:
    for kind, text in _KINDS.items():
        if f"holds a {kind}," in fault:
            return text
    return fault


def simplify_to(mesh: trimesh.Trimesh, max_triangles: int, path: str | Path = "mesh"
                ) -> trimesh.Trimesh:
    """Quadric-decimate ``mesh`` to at most ``max_triangles`` with ``fast_simplification``.

    Raises
    ------
    gielis.MeshError
        When the library fails or returns a mesh that is empty or still over the limit.
    """
    import fast_simplification  # optional heavy C++ extension, only for big meshes

    if max_triangles < 4:
        raise MeshError(path, f"cannot simplify to {max_triangles} triangles (need >= 4)")
    n = len(mesh.faces)
    # The library wants plain writable C arrays, not trimesh's tracked (cached) arrays.
    v = np.array(mesh.vertices, dtype=np.float64, order="C", copy=True)
    f = np.array(mesh.faces, dtype=np.int64, order="C", copy=True)
    # Ask for a little below the limit: decimation stops near, not exactly at, the target.
    reduction = 1.0 - 0.98 * max_triangles / n
    try:
        pts, faces = fast_simplification.simplify(v, f, target_reduction=reduction)
    except Exception as e:  # noqa: BLE001  (a C++ extension: its error is the reason)
        raise MeshError(path, f"has {n} triangles, over the limit {max_triangles}, and "
                        f"simplifying it failed ({type(e).__name__}: {e})") from None
    if len(faces) == 0 or len(faces) > max_triangles:
        raise MeshError(path, f"has {n} triangles, over the limit {max_triangles}, and "
                        f"simplification gave {len(faces)}; raise --max-triangles")
    out = trimesh.Trimesh(pts, faces, process=False)
    out.remove_unreferenced_vertices()
    return out
