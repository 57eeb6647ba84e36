"""Making a shape's pictures, its 3D view and its download, in spawned worker processes.

Each job builds one mesh and writes what its page lacks: the lit picture (the same
size, camera and palette as the run's ``best/NN.png``, which final-set shapes reuse), the
four-view strip (featured shapes: four tiles, at one and at two device pixels per CSS
pixel), the 3D view's compact mesh (``meshes/SLUG.js``), the
3MF download (final set only; copied from ``best/``) and the printability report.
Jobs run on a :mod:`gielis.parallel` executor: spawned workers (a process that used OSMesa
must never fork), each keeping one renderer per picture size through
:func:`gielis.render.get_renderer`; only short dicts travel back, and a shape whose job
kills its worker is retried alone, then reported as failed.
"""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import numpy as np

import gielis.shapes as shapes
from gielis.evolve.export import PICTURE_COLORS, PICTURE_ELEVATION, PICTURE_SIZE
from gielis.filescore import prepare_mesh
from gielis.parallel import make_executor
from gielis.shapes.atomic import atomic_path, atomic_write

from .viewmesh import encode, fingerprint, view_script

__all__ = ["make_assets", "run_jobs", "progress_line", "look_of", "tile_name", "CRASH_REASON",
           "THUMB_SIZE", "STRIP_SIZE", "STRIP_DENSITIES", "PRINT_SIZE_MM", "STRIP_VIEWS",
           "LOOK_SIZE"]

#: Longest side of the downloads and of the printability check (one constant for the project).
PRINT_SIZE_MM = shapes.PRINT_SIZE_MM
#: The lit picture: the run's own size (gielis.evolve.export), so it is never made twice.
THUMB_SIZE = PICTURE_SIZE
#: A strip tile's side in CSS pixels: at most the width a tile is shown at (four in a row
#: in the desktop page's 1175 px, two in a row on a phone), so it is never stretched.
STRIP_SIZE = 290
#: Pixel densities written for each tile (``-v0.webp`` and ``-v0-2x.webp``): the browser
#: takes the one its screen needs (srcset).
STRIP_DENSITIES = (1, 2)
#: The strip's views, (azimuth, elevation) in degrees, with their captions. No two are a
#: quarter or half turn apart, nor mirror images, so a shape with a 2-, 3-, 4- or 6-fold
#: symmetry (most supershapes) still shows four different pictures.
STRIP_VIEWS = (((0.0, 12.0), "front"), ((35.0, 28.0), "turned 35°"),
               ((20.0, 75.0), "from above"), ((62.0, -38.0), "from below"))
#: WebP quality of the strip's tiles (0-100).
TILE_QUALITY = 76
#: The side of the small grey copy of a picture that near-duplicates are found by.
LOOK_SIZE = 24


def _mesh(source: tuple):
    if source[0] == "genome":
        _, space_name, genome, resolution = source
        shape = shapes.space(space_name).shape(genome)
        # the genome's one mesh: pictured, shown in 3D, print-checked and downloaded, as
        # evolve and gielis.evolve.export make it (gielis shape --resolution 0 writes it too)
        return shapes.mesh_for(shape, resolution=resolution)
    mesh, _, _ = prepare_mesh(source[1], max_triangles=200_000)
    return mesh


def _directions(views) -> tuple[np.ndarray, np.ndarray]:
    az = np.radians([a for a, _ in views])
    el = np.radians([e for _, e in views])
    d = np.column_stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    # Up is +z tilted toward the camera's far side, never parallel to the view direction.
    up = np.column_stack([-np.sin(el) * np.cos(az), -np.sin(el) * np.sin(az), np.cos(el)])
    return d, up


def _renderer(size: int):
    # OpenGL is loaded in the workers only, when a picture is made.
    from gielis.render import PICTURE_MARGIN, get_renderer

    return get_renderer(size, "dodecahedron-20", margin=PICTURE_MARGIN)


def tile_name(stem: str, view: int, density: int = 1) -> str:
    """Return the file name of one strip tile: ``SLUG-v0.webp``, ``SLUG-v0-2x.webp``.

    Parameters
    ----------
    stem : str
        The shape's slug.
    view : int
        Which of :data:`STRIP_VIEWS`.
    density : int
        Device pixels per CSS pixel.
    """
    return f"{stem}-v{view}{'' if density == 1 else f'-{density}x'}.webp"


def look_of(picture) -> list[float]:
    """Return a small grey copy of a picture (``LOOK_SIZE`` squared, 0-1) to compare by.

    Two shapes whose lit pictures (same camera, same light) differ by little on this
    copy look alike on a card: the gallery folds one behind the other.

    Parameters
    ----------
    picture : path
        A PNG file.
    """
    # Pillow is loaded only in the processes that read pictures.
    from PIL import Image

    with Image.open(picture) as im:
        small = im.convert("L").resize((LOOK_SIZE, LOOK_SIZE), Image.Resampling.BOX)
        return [round(x / 255.0, 4) for x in small.getdata()]


def make_assets(job: dict) -> dict:
    """Write one shape's missing pictures and files; never raises for a bad shape.

    Parameters
    ----------
    job : dict
        ``slug``, ``source`` (see :class:`gallery.entries.Entry`), ``out`` (the gallery
        folder), ``featured`` (bool: make the strip), ``reuse`` (name -> existing file to
        copy: ``thumb``, ``3mf``), ``printability`` (bool: compute the report),
        ``downloads`` (bool: write the 3MF when not reused), ``size_mm`` (the download's
        longest side; None keeps the mesh's own size; missing: the print size).

    Returns
    -------
    dict
        ``slug``, ``error`` (None or one line), ``printability`` (dict or None),
        ``fingerprint`` (see :func:`gallery.viewmesh.fingerprint`), ``look`` (see
        :func:`look_of`), ``seconds``.
    """
    t0 = time.perf_counter()
    out = Path(job["out"])
    stem = job["slug"]
    res = {"slug": stem, "error": None, "printability": None, "fingerprint": None,
           "look": None}
    paths = {"thumb": out / "img" / f"{stem}.png",
             "strip": out / "img" / tile_name(stem, len(STRIP_VIEWS) - 1, STRIP_DENSITIES[-1]),
             "view": out / "meshes" / f"{stem}.js",
             "3mf": out / "files" / f"{stem}.3mf"}
    try:
        for name, src in job.get("reuse", {}).items():
            if name in paths:
                paths[name].parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(src, paths[name])
        wanted = ["thumb", "view"] + (["strip"] if job["featured"] else [])
        if job.get("downloads"):
            wanted.append("3mf")
        todo = [n for n in wanted if not paths[n].is_file()]
        mesh = _mesh(job["source"])
        res["fingerprint"] = fingerprint(mesh.vertices)
        res.update(_make(mesh, todo, paths, job.get("printability"),
                         generated=job["source"][0] == "genome",
                         size_mm=job.get("size_mm", PRINT_SIZE_MM)))
        res["look"] = look_of(paths["thumb"])
    except Exception as e:  # noqa: BLE001 one odd shape must not stop a gallery of hundreds
        text = str(e).strip().splitlines()[0][:200] if str(e).strip() else type(e).__name__
        res["error"] = text
    res["seconds"] = time.perf_counter() - t0
    return res


def _make(mesh, todo: list[str], paths: dict, want_report: bool,
          generated: bool = True, size_mm: float | None = PRINT_SIZE_MM) -> dict:
    # The renderer and the exporters are loaded in the workers only.
    from gielis.render import save_png, turntable
    from gielis.shapes import export_mesh  # trimesh's exporters, in the workers only

    res = {}
    if "thumb" in todo:  # drawn exactly as gielis.evolve.export draws best/NN.png
        hero, _ = turntable(mesh, frames=1, size=THUMB_SIZE, elevation=PICTURE_ELEVATION)
        save_png(paths["thumb"], hero, colors=PICTURE_COLORS)
    if "strip" in todo:
        _strip(mesh, paths["strip"].parent, paths["thumb"].stem)
    if "view" in todo:
        paths["view"].parent.mkdir(parents=True, exist_ok=True)
        atomic_write(paths["view"], view_script(encode(mesh.vertices, mesh.faces)))
    if "3mf" in todo:
        export_mesh(mesh, paths["3mf"], size_mm=size_mm)
    if want_report:
        # Only jobs that want the report pay for the measures (scipy, the ray engine).
        from gielis.aesthetics import POLICY_CANDIDATE, POLICY_FILE
        from gielis.aesthetics.printability import printability  # (the same)

        # The report holds plain Python values only (bools, floats, text, lists, dicts),
        # at the size the scoring policy checks the shape at (a file: its own, or the
        # size its download is made at).
        policy = POLICY_CANDIDATE if generated else POLICY_FILE.replace(size_mm=size_mm)
        res["printability"] = printability(mesh, **policy.print_options)
    return res


def _strip(mesh, folder: Path, stem: str) -> None:
    """Write the strip's tiles at each density: rendered once at the finest, then reduced.

    Tiles are WebP (quality :data:`TILE_QUALITY`): at 580 px a lit render holds too many
    shades for a small PNG (about 100 kB a tile against 5-10 kB), and the demo gallery's
    30 strips must stay within its budget.
    """
    # The renderer and Pillow are loaded in the workers only.
    from PIL import Image

    top = max(STRIP_DENSITIES)
    d, up = _directions([v for v, _ in STRIP_VIEWS])
    vs = _renderer(STRIP_SIZE * top).render(mesh, ("color",), directions=d, up=up)
    folder.mkdir(parents=True, exist_ok=True)
    for i, picture in enumerate(vs.color):
        big = Image.fromarray(np.ascontiguousarray(picture))
        for k in STRIP_DENSITIES:
            im = big if k == top else big.resize((STRIP_SIZE * k, STRIP_SIZE * k),
                                                 Image.Resampling.LANCZOS)
            with atomic_path(folder / tile_name(stem, i, k)) as tmp:
                im.save(tmp, "WEBP", quality=TILE_QUALITY, method=6)


#: The error of a shape whose job killed its worker process twice; how it died follows.
CRASH_REASON = "the worker process crashed while making this shape's pictures and files"


def _crashed(job: dict, how: str) -> dict:
    return {"slug": job["slug"], "error": f"{CRASH_REASON} ({how})", "printability": None,
            "fingerprint": None, "look": None, "seconds": 0.0}


def run_jobs(jobs: Iterable[dict], *, workers: int = 2,
             progress: Callable[[int, int], None] | None = None,
             task: Callable[[dict], dict] = make_assets) -> Iterator[dict]:
    """Run :func:`make_assets` over ``jobs``; yields their results in job order.

    Parameters
    ----------
    jobs : iterable of dict
        See :func:`make_assets`.
    workers : int
        1 runs in this process; more start that many spawned workers (no more than there
        are jobs). A job that kills its worker is run again alone; if it kills it again its
        result carries :data:`CRASH_REASON` as its error and the other jobs go on.
    progress : callable, optional
        ``progress(done, total)``, called as each result is yielded.
    task : callable
        Stand-in for :func:`make_assets` (module-level, so workers can unpickle it).
    """
    jobs = list(jobs)
    if not jobs:
        return
    with make_executor(max(1, min(int(workers), len(jobs)))) as ex:
        yield from ex.map(task, jobs, on_crash=_crashed, progress=progress)


def progress_line(stream=sys.stderr) -> Callable[[int, int], None]:
    """Return a progress callback that rewrites one line: ``gallery: 12/500 shapes, ETA 1m05s``.

    Parameters
    ----------
    stream : text stream
        Where to write (a terminal gets one rewritten line, a file a line per 50).
    """
    live = stream.isatty() if hasattr(stream, "isatty") else False
    t0 = time.perf_counter()

    def show(done: int, total: int) -> None:
        spent = time.perf_counter() - t0
        left = spent / done * (total - done) if done else 0.0
        eta = f", about {int(left // 60)}m{int(left % 60):02d}s left" if done < total else ""
        line = f"gallery: {done}/{total} shapes drawn{eta}"
        if live:
            stream.write(f"\r{line}\033[K")
            if done == total:
                stream.write("\n")
        elif done == total or done % 50 == 0:
            stream.write(line + "\n")
        stream.flush()
    return show
