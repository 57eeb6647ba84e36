"""Writing a run's final set for people and printers: pictures for all, files for the best."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

from gielis.parallel import make_executor
from gielis.shapes.atomic import atomic_write
from gielis.shapes.io import export_mesh
from gielis.shapes.jsonfile import write_json
from gielis.shapes.printsize import PRINT_SIZE_MM
from gielis.shapes.sampling import mesh_for

__all__ = ["export_front", "export_shape", "shape_command", "PRINT_SIZE_MM",
           "PICTURE_SIZE", "PICTURE_ELEVATION", "PICTURE_COLORS", "BEST_FILES"]

#: The lit view of each shape (best/NN.png, and every gallery thumbnail): pixels, and the
#: camera's height above the equator in degrees. The gallery reuses these pictures, so
#: both must draw them alike.
PICTURE_SIZE = 256
PICTURE_ELEVATION = 25.0
#: Palette of the pictures (gielis.render.save_png): a lit view of one material loses
#: nothing visible in 256 colours, at half the bytes of full colour.
PICTURE_COLORS = 256
#: How many of the final set, best first, get STL and 3MF files in best/. A three-objective
#: final set can hold dozens of shapes; the others are one command away (front.json).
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


@dataclass(frozen=True)
class _Export:
    """What every export task of one final set shares (sent once to each worker)."""

    space: object
    out: str
    resolution: int
    picture_size: int


def export_shape(ctx: _Export, job: tuple[int, dict, bool]) -> dict:
    """Write one final-set shape's picture (and print files): a worker task.

    The genome is meshed once (:func:`gielis.shapes.mesh_for`, the mesh it was scored on)
    and that one mesh is pictured and written to STL and 3MF.

    Parameters
    ----------
    ctx : _Export
        The space, the ``best/`` folder, the grid and the picture size.
    job : (int, dict, bool)
        Rank, genome, and whether to write STL and 3MF.

    Returns
    -------
    dict
        ``files`` (extension -> file name).
    """
    # OpenGL is loaded only when the final set is exported (not to read a run).
    from gielis.render import save_png, turntable

    rank, genome, printed = job
    out = Path(ctx.out)
    stem = f"{rank:02d}"
    mesh = mesh_for(ctx.space.shape(genome), resolution=ctx.resolution)
    made = {"png": f"{stem}.png"}
    if printed:
        for ext in ("stl", "3mf"):
            export_mesh(mesh, out / f"{stem}.{ext}", size_mm=PRINT_SIZE_MM)
            made[ext] = f"{stem}.{ext}"
    hero, _ = turntable(mesh, frames=1, size=ctx.picture_size, elevation=PICTURE_ELEVATION)
    save_png(out / made["png"], hero, colors=PICTURE_COLORS)
    return {"files": made}


def _export_crashed(job, how: str) -> dict:
    return {"files": {}, "error": f"the worker process crashed while exporting ({how})"}


def export_front(run_dir: Path, space, front: list[dict], *, resolution: int = 0,
                 files: int = BEST_FILES, picture_size: int = PICTURE_SIZE,
                 progress=None, workers: int = 1, executor=None) -> Path:
    """Write a run's final set as files for people and printers.

    For every shape of the final set ``best/NN.png`` (a lit view); for the first ``files``
    (best first, the order the gallery lists them) also ``best/NN.stl`` and ``best/NN.3mf``
    (60 mm). Picture and print files are made from the same mesh, the one each genome was
    scored on. ``best/front.json`` holds each shape's rank, genome, objectives, measures,
    files and the ``gielis shape`` command that writes its 3MF (the same bytes);
    ``best/front.csv`` the same numbers as a table. The shapes are exported by a worker
    pool, in parallel.

    Parameters
    ----------
    run_dir : Path
        The run folder; files go to its ``best/``.
    space : gielis.ParameterSpace
        The run's space, to mesh each genome.
    front : list of dict
        The final set (``genome``, ``objectives``, ``measures``), best first.
    resolution : int
        0 meshes each genome as its one mesh (:func:`gielis.shapes.mesh_for`, within
        ``gielis.shapes.sampling.EXPORT_TOLERANCE_MM`` of the formula at the print size);
        N > 0 on a fixed N x N grid, as the run was scored.
    files : int
        How many shapes, best first, get STL and 3MF files (0: pictures only).
    picture_size : int
        Pixels of the pictures.
    progress : callable(done, total), optional
        Called after each shape.
    workers : int
        Processes to export with when no ``executor`` is given (1: this process).
    executor : gielis.parallel.Executor, optional
        A pool to export with (the run's evaluation workers, which already hold a renderer).
    """
    out = Path(run_dir) / "best"
    out.mkdir(parents=True, exist_ok=True)
    ctx = _Export(space, str(out), int(resolution), int(picture_size))
    jobs = [(i, m["genome"], i < files) for i, m in enumerate(front)]
    own = None
    if executor is None:
        own = executor = make_executor(max(1, min(int(workers), len(jobs) or 1)))
    try:
        results = list(executor.map(export_shape, jobs, context=ctx, on_crash=_export_crashed,
                                    progress=progress))
    finally:
        if own is not None:
            own.close()
    rows, doc = [], []
    for i, (member, res) in enumerate(zip(front, results, strict=True)):
        rows.append({"rank": i, **member["genome"],
                     **{f"objective:{k}": v for k, v in member["objectives"].items()},
                     **member["measures"]})
        doc.append({"rank": i, "genome": member["genome"],
                    "objectives": member["objectives"],
                    "measures": member["measures"],
                    "reasons": member.get("reasons") or {}, "files": res["files"],
                    "command": shape_command(member["genome"], f"{i:02d}.3mf", kind=space.kind,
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
