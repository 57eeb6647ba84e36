"""Writing a run's final set for people and printers: pictures for all, files for the best."""

from __future__ import annotations

import csv
import io
from pathlib import Path

from gielis.shapes.atomic import atomic_write
from gielis.shapes.io import export_mesh
from gielis.shapes.jsonfile import write_json
from gielis.shapes.printsize import PRINT_SIZE_MM
from gielis.shapes.sampling import mesh_for

__all__ = ["export_front", "shape_command", "PRINT_SIZE_MM", "PRINT_RESOLUTION",
           "PICTURE_SIZE", "PICTURE_ELEVATION", "PICTURE_COLORS", "BEST_FILES"]

#: Grid of the exported meshes of a run with a fixed grid (its own where finer); a run
#: with resolution 0 exports each shape on its own grid (gielis.shapes.mesh_for).
PRINT_RESOLUTION = 96
#: The lit view of each shape (best/NN.png, and every gallery thumbnail): pixels, and the
#: camera's height above the equator in degrees. The gallery reuses these pictures, so
#: both must draw them alike.
PICTURE_SIZE = 256
PICTURE_ELEVATION = 25.0
#: Palette of the pictures (gielis.render.save_png): a lit view of one material loses
#: nothing visible in 256 colours, at half the bytes of full colour.
PICTURE_COLORS = 256
#: How many of the final set, best first, get STL and 3MF files in best/. A per-genome
#: print grid makes each up to 6.5 MB (STL) and 1.5 MB (3MF), and a three-objective final
#: set can hold dozens of shapes; the others are one command away (front.json).
BEST_FILES = 10


def shape_command(genome: dict, name: str, *, kind: str = "supershape",
                  resolution: int | None = 0) -> str:
    """Return the ``gielis shape`` command that writes this genome's print file.

    It names the grid and the print size, so running it writes the same file as the
    run's ``best/`` and the gallery's download (3MF export is reproducible). The genes are
    written with ``repr`` precision: a rounded gene would make a different mesh.

    Parameters
    ----------
    genome : dict
        The genes.
    name : str
        The file to write (``12.3mf``; end it in .stl for STL).
    kind : str
        ``"supershape"`` or ``"donut"`` (a donut has its own grid).
    resolution : int
        The grid, as the run exported it (0: the genome's own print grid).

    Examples
    --------
    >>> shape_command({"m1": 3, "t1": 0.5}, "d.3mf", kind="donut")
    'gielis shape --genome donut --params "m1=3.0,t1=0.5" --size-mm 60 -o d.3mf'
    """
    params = ",".join(f"{k}={float(v)!r}" for k, v in genome.items())
    cmd = "gielis shape"
    if kind == "donut":
        cmd += " --genome donut"
    else:
        cmd += f" --resolution {resolution}"
    size = int(PRINT_SIZE_MM) if float(PRINT_SIZE_MM).is_integer() else PRINT_SIZE_MM
    return f'{cmd} --params "{params}" --size-mm {size} -o {name}'


def export_front(run_dir: Path, space, front: list[dict], *, resolution: int = 0,
                 files: int = BEST_FILES, picture_size: int = PICTURE_SIZE,
                 progress=None) -> Path:
    """Write a run's final set as files for people and printers.

    For every shape of the final set ``best/NN.png`` (a lit view); for the first ``files``
    (best first, the order the gallery lists them) also ``best/NN.stl`` and ``best/NN.3mf``
    (60 mm). ``best/front.json`` holds each shape's rank, genome, objectives, measures,
    files and the ``gielis shape`` command that writes its 3MF (the same bytes);
    ``best/front.csv`` the same numbers as a table.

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
    files : int
        How many shapes, best first, get STL and 3MF files (0: pictures only).
    picture_size : int
        Pixels of the pictures.
    progress : callable(done, total), optional
        Called after each shape.
    """
    # OpenGL is loaded only when the final set is exported (not to read a run).
    from gielis.render import save_png, turntable

    out = Path(run_dir) / "best"
    out.mkdir(parents=True, exist_ok=True)
    rows, doc = [], []
    for i, member in enumerate(front):
        shape = space.shape(member["genome"])
        stem = f"{i:02d}"
        made = {"png": f"{stem}.png"}
        if i < files:
            printed = mesh_for(shape, "export", resolution=resolution,
                               print_size_mm=PRINT_SIZE_MM)
            for ext in ("stl", "3mf"):
                export_mesh(printed, out / f"{stem}.{ext}", size_mm=PRINT_SIZE_MM)
                made[ext] = f"{stem}.{ext}"
        mesh = mesh_for(shape, "render", resolution=resolution)  # as evolve and gallery do
        hero, _ = turntable(mesh, frames=1, size=picture_size, elevation=PICTURE_ELEVATION)
        save_png(out / made["png"], hero, colors=PICTURE_COLORS)
        if progress:
            progress(i + 1, len(front))
        rows.append({"rank": i, **member["genome"],
                     **{f"objective:{k}": v for k, v in member["objectives"].items()},
                     **member["measures"]})
        doc.append({"rank": i, "genome": member["genome"],
                    "objectives": member["objectives"],
                    "measures": member["measures"],
                    "reasons": member.get("reasons") or {}, "files": made,
                    "command": shape_command(member["genome"], f"{stem}.3mf", kind=space.kind,
                                             resolution=resolution)})
    if rows:
        fields = list(dict.fromkeys(k for r in rows for k in r))
        text = io.StringIO(newline="")
        w = csv.DictWriter(text, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
        atomic_write(out / "front.csv", text.getvalue())
    write_json(out / "front.json", doc, indent=1)
    return out
