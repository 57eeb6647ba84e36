"""Welding by position joins the parts of an assembly along their seams.

The class of file: an assembly (3DXML, STEP, a GLB scene) whose parts meet along a seam,
each part placed by its own transform, so the seam's corners coincide up to rounding.
Here a closed box made of two open halves, written as two OBJ objects, with the seam at
a weld-cell boundary and each half's copy of it a rounding error (1e-13 of the size)
off on either side: a grid alone would leave the seam open.
"""

from __future__ import annotations

import json

import numpy as np

from gielis.cli import main
from gielis.shapes import load_mesh
from gielis.shapes.readers import WELD_CELLS, weld

#: The box's longest side; the bottom half's depth puts the seam half-way across a cell.
SIDE = 1.0
DEPTH = (1000 + 0.5) / WELD_CELLS * SIDE


def _half(z0: float, z1: float, open_at: str):
    """An open box half between z0 and z1: four sides and the cap away from the seam."""
    v = np.array([[x, y, z] for z in (z0, z1) for y in (0, SIDE) for x in (0, SIDE)])
    sides = [(0, 1, 5), (0, 5, 4), (1, 3, 7), (1, 7, 5), (3, 2, 6), (3, 6, 7),
             (2, 0, 4), (2, 4, 6)]
    cap = [(0, 2, 3), (0, 3, 1)] if open_at == "top" else [(4, 5, 7), (4, 7, 6)]
    return v, sides + cap


def _write_assembly(path, gap: float) -> None:
    lines = []
    base = 0
    for name, (v, f) in (("bottom", _half(-DEPTH, -gap, "top")),
                         ("top", _half(gap, 0.3 * SIDE, "bottom"))):
        lines.append(f"o {name}")
        lines += [f"v {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in v]
        lines += [f"f {a + base + 1} {b + base + 1} {c + base + 1}" for a, b, c in f]
        base += len(v)
    path.write_text("\n".join(lines) + "\n")


def test_parts_meeting_at_a_seam_weld_closed_across_a_cell_boundary(tmp_path):
    path = tmp_path / "assembly.obj"
    _write_assembly(path, gap=1e-13 * SIDE)
    mesh = load_mesh(path)
    assert len(mesh.vertices) == 12  # 8 corners of the box + the 4 of the seam ring
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0
    assert abs(mesh.volume - SIDE * SIDE * (DEPTH + 0.3 * SIDE)) < 1e-9

    main(["score", str(path), "--measures", "print_checks", "--json",
          str(tmp_path / "s.json"), "-q"])
    rec = json.loads((tmp_path / "s.json").read_text())["files"][0]
    assert rec["printability"]["watertight"] is True


def test_a_real_gap_between_parts_stays_open(tmp_path):
    """Corners a cell or more apart are not one corner: the seam stays open."""
    path = tmp_path / "apart.obj"
    _write_assembly(path, gap=2.0 / WELD_CELLS * SIDE)
    mesh = load_mesh(path)
    assert len(mesh.vertices) == 16 and not mesh.is_watertight


def test_the_weld_joins_straddling_corners_and_keeps_far_ones():
    import trimesh

    step = 1.0 / WELD_CELLS  # one cell of a unit-size mesh
    v = np.array([[0, 0, 0], [1, 1, 1],  # the bounding box
                  [0.5, 0.5, (100.5 * step) - 1e-12], [0.5, 0.5, (100.5 * step) + 1e-12],
                  [0.25, 0.25, 10 * step], [0.25, 0.25, 11 * step]])
    faces = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4], [0, 1, 5]])
    w = weld(trimesh.Trimesh(v, faces, process=False))
    assert len(w.vertices) == 5  # the straddling pair is one; the cell-apart pair is two
    assert w.faces[0, 2] == w.faces[1, 2] and w.faces[2, 2] != w.faces[3, 2]
