"""Making a shape's pictures and downloads, in spawned worker processes.

Each job builds one mesh and writes what its page lacks: the lit thumbnail, the
multi-view strip and the turntable sprite (featured shapes only), STL and 3MF files at
print size, and the printability report. Workers are started with the ``spawn`` context
(a process that used OSMesa must never fork) and each keeps one renderer per picture
size through :func:`render.get_renderer`; only short dicts travel back.
"""

from __future__ import annotations

import multiprocessing
import shutil
import sys
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import gielis.shapes as shapes
import numpy as np
from gielis.filescore import prepare_mesh

__all__ = ["make_assets", "run_jobs", "THUMB_SIZE", "STRIP_SIZE", "TURNTABLE_SIZE",
           "TURNTABLE_FRAMES", "PRINT_SIZE_MM"]

THUMB_SIZE = 160
STRIP_SIZE = 160
TURNTABLE_SIZE = 144
TURNTABLE_FRAMES = 18
#: Longest side of the downloads and of the printability check (one constant for the project).
PRINT_SIZE_MM = shapes.PRINT_SIZE_MM
#: The strip's views: (azimuth, elevation) in degrees: front, side, top, from below.
STRIP_VIEWS = ((0.0, 15.0), (90.0, 15.0), (30.0, 80.0), (45.0, -35.0))


def _mesh(source: tuple):
    if source[0] == "genome":
        _, space_name, genome, resolution = source
        shape = shapes.space(space_name).shape(genome)
        return shape.mesh(resolution)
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
    from gielis.render import PICTURE_MARGIN, get_renderer

    return get_renderer(size, "dodecahedron-20", margin=PICTURE_MARGIN)


def make_assets(job: dict) -> dict:
    """Write one shape's missing pictures and files; never raises for a bad shape.

    Parameters
    ----------
    job : dict
        ``slug``, ``source`` (see :class:`gallery.entries.Entry`), ``out`` (the gallery
        folder), ``featured`` (bool), ``reuse`` (name -> existing file to copy),
        ``printability`` (bool: compute the report), ``downloads`` (bool).

    Returns
    -------
    dict
        ``slug``, ``error`` (None or one line), ``printability`` (dict or None),
        ``frame_width`` and ``frames`` of the turntable (0 when none), ``seconds``.
    """
    t0 = time.perf_counter()
    out = Path(job["out"])
    stem = job["slug"]
    res = {"slug": stem, "error": None, "printability": None, "frame_width": 0, "frames": 0}
    paths = {"thumb": out / "img" / f"{stem}-thumb.png",
             "strip": out / "img" / f"{stem}-strip.png",
             "turntable": out / "img" / f"{stem}-turntable.png",
             "stl": out / "files" / f"{stem}.stl", "3mf": out / "files" / f"{stem}.3mf"}
    try:
        for name, src in job.get("reuse", {}).items():
            paths[name].parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, paths[name])
        wanted = ["thumb"] + (["strip", "turntable"] if job["featured"] else [])
        if job.get("downloads", True):
            wanted += ["stl", "3mf"]
        todo = [n for n in wanted if not paths[n].is_file()]
        if todo or job.get("printability"):
            res.update(_make(_mesh(job["source"]), todo, paths, job.get("printability")))
        if job["featured"] and not res["frame_width"]:
            res["frame_width"], res["frames"] = _sprite_info(paths["turntable"])
    except Exception as e:  # one odd shape must not stop a gallery of hundreds
        text = str(e).strip().splitlines()[0][:200] if str(e).strip() else type(e).__name__
        res["error"] = text
    res["seconds"] = time.perf_counter() - t0
    return res


def _make(mesh, todo: list[str], paths: dict, want_report: bool) -> dict:
    from gielis.render import save_png, turntable
    from gielis.shapes import export_mesh

    res = {}
    if "thumb" in todo:
        hero, _ = turntable(mesh, frames=1, size=THUMB_SIZE, elevation=25.0,
                            renderer=_renderer(THUMB_SIZE))
        save_png(paths["thumb"], hero)
    if "strip" in todo:
        d, up = _directions(STRIP_VIEWS)
        vs = _renderer(STRIP_SIZE).render(mesh, ("color",), directions=d, up=up)
        save_png(paths["strip"], np.concatenate(list(vs.color), axis=1))
    if "turntable" in todo:
        sprite, fw = turntable(mesh, frames=TURNTABLE_FRAMES, size=TURNTABLE_SIZE,
                               renderer=_renderer(TURNTABLE_SIZE))
        save_png(paths["turntable"], sprite, {"frame_width": fw, "frames": TURNTABLE_FRAMES})
        res["frame_width"], res["frames"] = fw, TURNTABLE_FRAMES
    for fmt in ("stl", "3mf"):
        if fmt in todo:
            export_mesh(mesh, paths[fmt], size_mm=PRINT_SIZE_MM)
    if want_report:
        # Only jobs that want the report pay for the measures (scipy, the ray engine).
        from gielis.aesthetics.printability import printability

        # The report holds plain Python values only (bools, floats, text, lists, dicts).
        res["printability"] = printability(mesh, size_mm=PRINT_SIZE_MM)
    return res


def _sprite_info(path: Path) -> tuple[int, int]:
    """Frame width and count of a sprite, from its PNG text (or its square frames)."""
    from PIL import Image

    with Image.open(path) as im:
        w, h = im.size
        fw = int(im.info.get("frame_width", h) or h)
    return fw, max(1, w // fw)


def run_jobs(jobs: Iterable[dict], *, workers: int = 2,
             progress: Callable[[int, int], None] | None = None) -> Iterator[dict]:
    """Run :func:`make_assets` over ``jobs``; yields results as they finish.

    ``workers=1`` runs in this process; more start that many spawned processes.
    """
    jobs = list(jobs)
    if not jobs:
        return
    if workers <= 1:
        for i, job in enumerate(jobs):
            yield make_assets(job)
            if progress:
                progress(i + 1, len(jobs))
        return
    from gielis.render import worker_environment

    ctx = multiprocessing.get_context("spawn")  # ctx.Pool starts its processes here
    with worker_environment(), ctx.Pool(min(workers, len(jobs))) as pool:
        for i, res in enumerate(pool.imap_unordered(make_assets, jobs, chunksize=1)):
            yield res
            if progress:
                progress(i + 1, len(jobs))


def progress_line(stream=sys.stderr) -> Callable[[int, int], None]:
    """A progress callback that rewrites one line: ``gallery: rendered 12/500``."""
    live = stream.isatty() if hasattr(stream, "isatty") else False

    def show(done: int, total: int) -> None:
        if live:
            stream.write(f"\rgallery: rendered {done}/{total}")
            if done == total:
                stream.write("\n")
        elif done == total or done % 50 == 0:
            stream.write(f"gallery: rendered {done}/{total}\n")
        stream.flush()
    return show
