"""Writing a run's final set for people and printers: STL, PNG, a turntable, a CSV."""

from __future__ import annotations

import csv
import io
from pathlib import Path

from gielis.shapes.atomic import atomic_write
from gielis.shapes.io import export_mesh
from gielis.shapes.printsize import PRINT_SIZE_MM
from gielis.shapes.sampling import mesh_for

__all__ = ["export_front", "PRINT_SIZE_MM", "PRINT_RESOLUTION", "PICTURE_SIZE",
           "PICTURE_ELEVATION"]

#: Grid of the exported meshes of a run with a fixed grid (its own where finer); a run
#: with resolution 0 exports each shape on its own grid (gielis.shapes.mesh_for).
PRINT_RESOLUTION = 96
#: The lit view of each shape (best/NN.png, and every gallery thumbnail): pixels, and the
#: camera's height above the equator in degrees. The gallery reuses these pictures, so
#: both must draw them alike.
PICTURE_SIZE = 256
PICTURE_ELEVATION = 25.0


def export_front(run_dir: Path, space, front: list[dict], *,
                 resolution: int = 0, picture_size: int = PICTURE_SIZE,
                 turntable_frames: int = 24,
                 turntable_size: int = 160, progress=None) -> Path:
    """Write a run's final set as files for people and printers.

    ``best/NN.stl`` and ``best/NN.3mf`` (60 mm), ``best/NN.png`` (a lit view),
    ``best/NN-turntable.png`` (a sprite of frames around the vertical axis) and
    ``best/front.csv``.

    Parameters
    ----------
    run_dir : Path
        The run folder; files go to its ``best/``.
    space : gielis.ParameterSpace
        The run's space, to mesh each genome.
    front : list of dict
        The final set (``genome``, ``objectives``, ``measures``), best first.
    resolution : int
        0 meshes each printed file on the grid whose chords stay within
        ``gielis.shapes.sampling.EXPORT_TOLERANCE_MM`` of the formula at the print size, and
        each picture on the render grid (:func:`gielis.shapes.mesh_for`); N > 0 uses N x N
        for both.
    picture_size, turntable_frames, turntable_size : int
        Sizes of the pictures.
    progress : callable(done, total), optional
        Called after each shape.
    """
    # OpenGL is loaded only when the final set is exported (not to read a run).
    from gielis.render import save_png, turntable

    out = Path(run_dir) / "best"
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for i, member in enumerate(front):
        shape = space.shape(member["genome"])
        printed = mesh_for(shape, "export", resolution=resolution, print_size_mm=PRINT_SIZE_MM)
        mesh = mesh_for(shape, "render", resolution=resolution)  # as evolve and gallery do
        stem = f"{i:02d}"
        export_mesh(printed, out / f"{stem}.stl", size_mm=PRINT_SIZE_MM)
        export_mesh(printed, out / f"{stem}.3mf", size_mm=PRINT_SIZE_MM)
        hero, _ = turntable(mesh, frames=1, size=picture_size, elevation=PICTURE_ELEVATION)
        save_png(out / f"{stem}.png", hero)
        sprite, fw = turntable(mesh, frames=turntable_frames, size=turntable_size)
        save_png(out / f"{stem}-turntable.png", sprite, {"frame_width": fw,
                                                         "frames": turntable_frames})
        if progress:
            progress(i + 1, len(front))
        rows.append({"rank": i, **member["genome"],
                     **{f"objective:{k}": v for k, v in member["objectives"].items()},
                     **member["measures"]})
    if rows:
        fields = list(dict.fromkeys(k for r in rows for k in r))
        text = io.StringIO(newline="")
        w = csv.DictWriter(text, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
        atomic_write(out / "front.csv", text.getvalue())
    return out
