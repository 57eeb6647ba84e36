"""Making a generation's shapes: mesh, measures and lit pictures, in spawned workers.

One job per shape builds its mesh once, scores it with the measures the taste model and
the objectives read, and writes its lit picture; the turntable sprite (24 frames) is a
second, later job, so a generation's page is ready as soon as the stills are. Workers
are started with the ``spawn`` context (a process that used OSMesa must never fork) and
keep one renderer per picture size; only short dicts travel back.
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import Future, ProcessPoolExecutor
from pathlib import Path

import gielis.aesthetics as aesthetics
import gielis.render as render
from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE
from gielis.shapes import GielisError, ParameterSpace
from gielis.shapes.atomic import atomic_path

__all__ = ["Workers", "shape_job", "turntable_job", "THUMB_SIZE", "TURNTABLE_SIZE",
           "TURNTABLE_FRAMES", "make_mesh"]

THUMB_SIZE = 256
TURNTABLE_SIZE = 200
TURNTABLE_FRAMES = 24
_SPACES: dict[str, ParameterSpace] = {}


def _space(space_json: str) -> ParameterSpace:
    sp = _SPACES.get(space_json)
    if sp is None:
        sp = _SPACES[space_json] = ParameterSpace.from_json(space_json)
    return sp


def make_mesh(space: ParameterSpace, genome: dict, resolution: int):
    """Mesh ``genome``: a donut on its own U x V grid, a supershape at ``resolution``.

    Parameters
    ----------
    space : ParameterSpace
        The genome's space.
    genome : dict
        Gene values.
    resolution : int
        Grid of a supershape's mesh.
    """
    shape = space.shape(genome)
    return shape.mesh() if space.kind == "donut" else shape.mesh(resolution)


def _picture_renderer(size: int):
    return render.get_renderer(size, "dodecahedron-20", margin=render.PICTURE_MARGIN)


def shape_job(job: dict) -> dict:
    """Mesh one shape, score it and write its lit picture; never raises for a bad shape.

    Parameters
    ----------
    job : dict
        ``space`` (JSON), ``genome``, ``measures`` (names), ``resolution``, ``thumb``
        (the PNG path to write).

    Returns
    -------
    dict
        ``valid``, ``reason`` (why not, or None), ``measures``, ``reasons``, ``seconds``.
    """
    t0 = time.perf_counter()
    out = {"valid": False, "reason": None, "measures": {}, "reasons": {}, "seconds": 0.0}
    try:
        mesh = make_mesh(_space(job["space"]), job["genome"], job["resolution"])
    except GielisError as e:
        out["reason"] = str(e)
        out["seconds"] = time.perf_counter() - t0
        return out
    try:
        views = render.get_renderer(VIEW_SIZE, VIEW_SET).render(
            mesh, channels=("silhouette", "depth"))
        scores = aesthetics.score(mesh, views=views, genome=job["genome"],
                                  measures=list(job["measures"]), explain=True)
        still, _ = render.turntable(mesh, frames=1, size=THUMB_SIZE, elevation=25.0,
                                    renderer=_picture_renderer(THUMB_SIZE))
        with atomic_path(job["thumb"]) as tmp:
            render.save_png(tmp, still)
    except Exception as e:  # noqa: BLE001  (one odd shape must not end a person's session)
        out["reason"] = f"could not be scored or drawn: {type(e).__name__}: {str(e)[:160]}"
        out["seconds"] = time.perf_counter() - t0
        return out
    out.update(valid=True, measures={k: float(v) for k, v in scores.items()},
               reasons=dict(scores.reasons), seconds=time.perf_counter() - t0)
    return out


def turntable_job(job: dict) -> dict:
    """Write one shape's turntable sprite (frames side by side); never raises.

    Parameters
    ----------
    job : dict
        ``space`` (JSON), ``genome``, ``resolution``, ``path`` (the PNG to write).

    Returns
    -------
    dict
        ``path`` and ``error`` (None, or one line).
    """
    try:
        mesh = make_mesh(_space(job["space"]), job["genome"], job["resolution"])
        sprite, fw = render.turntable(mesh, frames=TURNTABLE_FRAMES, size=TURNTABLE_SIZE,
                                      renderer=_picture_renderer(TURNTABLE_SIZE))
        with atomic_path(job["path"]) as tmp:
            render.save_png(tmp, sprite, {"frame_width": fw, "frames": TURNTABLE_FRAMES})
    except Exception as e:  # noqa: BLE001  (a missing turntable must not end a session)
        return {"path": job["path"], "error": f"{type(e).__name__}: {str(e)[:160]}"}
    return {"path": job["path"], "error": None}


def _warm_up(_: int) -> float:
    """Create the renderers a worker will use, so the first generation does not wait."""
    t0 = time.perf_counter()
    render.get_renderer(VIEW_SIZE, VIEW_SET)
    _picture_renderer(THUMB_SIZE)
    _picture_renderer(TURNTABLE_SIZE)
    time.sleep(0.2)  # hold this worker so the next warm-up lands on another one
    return time.perf_counter() - t0


class Workers:
    """The session's pool of spawned worker processes (or this process, ``workers=1``).

    One small class so the pool can be switched to ``gielis.parallel``'s shared pool
    without touching the session.

    Parameters
    ----------
    workers : int
        Processes; 1 runs every job in the calling process.
    """

    def __init__(self, workers: int = 2):
        self.workers = max(1, int(workers))
        self._pool: ProcessPoolExecutor | None = None

    def _get(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(self.workers,
                                             mp_context=multiprocessing.get_context("spawn"))
        return self._pool

    def warm_up(self) -> None:
        """Start the processes and their renderers now (returns at once)."""
        if self.workers > 1:
            for i in range(self.workers):
                self.submit(_warm_up, i)

    def submit(self, fn, job) -> Future:
        """Run ``fn(job)`` in a worker; a Future of its result."""
        if self.workers == 1:
            f: Future = Future()
            f.set_result(fn(job))
            return f
        with render.worker_environment():  # a spawned child reads its environment at start
            return self._get().submit(fn, job)

    def map(self, fn, jobs: list) -> list:
        """``fn`` over ``jobs`` in the workers, results in order."""
        return [f.result() for f in [self.submit(fn, j) for j in jobs]]

    def close(self) -> None:
        """Stop the processes (queued jobs are dropped)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


def thumb_path(run_dir: Path, generation: int, idx: int) -> Path:
    """Where a shape's lit picture lives in the run folder.

    Parameters
    ----------
    run_dir : Path
        The run folder.
    generation, idx : int
        The shape's generation and place in it.
    """
    return run_dir / "pictures" / f"g{generation:03d}" / f"{idx:02d}.png"


def turntable_path(run_dir: Path, generation: int, idx: int) -> Path:
    """Where a shape's turntable sprite lives in the run folder.

    Parameters
    ----------
    run_dir : Path
        The run folder.
    generation, idx : int
        The shape's generation and place in it.
    """
    return run_dir / "pictures" / f"g{generation:03d}" / f"{idx:02d}-turntable.png"
