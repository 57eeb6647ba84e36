"""DXF as paper 000 used it (AutoCAD, later converted to STL), through ezdxf."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import trimesh

from .errors import MeshError, escaped

__all__ = ["export_dxf", "load_dxf"]


def export_dxf(mesh: trimesh.Trimesh, path: str | Path) -> None:
    """Write ``mesh`` as one DXF polyface mesh (readable by AutoCAD and most CAD tools)."""
    # ezdxf takes ~0.2 s to import and only DXF files need it
    import ezdxf
    from ezdxf.render import MeshVertexMerger  # (the same)

    doc = ezdxf.new("R2000")
    builder = MeshVertexMerger()
    builder.vertices = [tuple(v) for v in np.asarray(mesh.vertices, dtype=np.float64)]
    builder.faces = [tuple(int(i) for i in f) for f in mesh.faces]
    builder.render_polyface(doc.modelspace())
    doc.saveas(str(path))


def load_dxf(path: str | Path) -> trimesh.Trimesh:
    """Read the polyface meshes, MESH entities and 3DFACEs of a DXF file as one mesh."""
    # ezdxf takes ~0.2 s to import and only DXF files need it
    import ezdxf
    from ezdxf.render import MeshBuilder  # (the same)

    try:
        doc = ezdxf.readfile(str(path))
    except ezdxf.DXFStructureError as e:
        bad = re.match(r'Invalid group code "(.*?)\s*"(?: at line (\d+))?', str(e), re.DOTALL)
        if bad is None:
            raise
        # The bytes it choked on, escaped: they may hold terminal escapes and NULs.
        shown = escaped(bad.group(1))[:60]
        where = f" at line {bad.group(2)}" if bad.group(2) else ""
        raise MeshError(path, f'is not a readable DXF: it holds "{shown}"{where} where a '
                        "group code (a whole number) belongs") from None
    verts: list = []
    faces: list = []
    for e in doc.modelspace():
        kind = e.dxftype()
        if kind == "POLYLINE" and e.is_poly_face_mesh:
            b = MeshBuilder.from_polyface(e)
        elif kind == "MESH":
            b = MeshBuilder.from_mesh(e)
        elif kind == "3DFACE":
            pts = [tuple(e.dxf.get(f"vtx{i}")) for i in range(4)]
            if pts[3] == pts[2]:
                pts = pts[:3]
            b = MeshBuilder()
            b.add_face(pts)
        else:
            continue
        base = len(verts)
        verts.extend(tuple(v) for v in b.vertices)
        for f in b.faces:
            f = [base + i for i in f]
            faces.extend([f[0], f[k], f[k + 1]] for k in range(1, len(f) - 1))
    return trimesh.Trimesh(np.array(verts, dtype=np.float64).reshape(-1, 3),
                           np.array(faces, dtype=np.int64).reshape(-1, 3), process=True)
