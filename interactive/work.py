"""Making a generation's shapes: mesh, measures and lit pictures, in spawned workers.

One job per shape builds its mesh once, scores it with the measures the taste model and
the objectives read (as evolution scores its candidates), and writes its lit picture; the
turntable sprite (24 frames) is a second, later job, so a generation's page is ready as
soon as the stills are. Jobs are submitted to the one pool (:mod:`gielis.parallel`:
spawned processes or a Dask cluster), whose workers keep one renderer per picture size;
only short dicts travel back.
"""

from __future__ import annotations

import time
from pathlib import Path

import gielis.aesthetics as aesthetics
import gielis.render as render
from gielis.aesthetics import POLICY_CANDIDATE
from gielis.evolve import mesh_and_score
from gielis.parallel import Executor
from gielis.shapes import ParameterSpace
from gielis.shapes.atomic import atomic_path

__all__ = ["warm_up", "shape_job", "turntable_job", "THUMB_SIZE", "TURNTABLE_SIZE",
           "TURNTABLE_FRAMES"]

THUMB_SIZE = 256
TURNTABLE_SIZE = 200
TURNTABLE_FRAMES = 24
_SPACES: dict[str, ParameterSpace] = {}


def _space(space_json: str) -> ParameterSpace:
    sp = _SPACES.get(space_json)
    if sp is None:
        sp = _SPACES[space_json] = ParameterSpace.from_json(space_json)
    return sp


def _picture_renderer(size: int):
    return render.get_renderer(size, "dodecahedron-20", margin=render.PICTURE_MARGIN)


def shape_job(job: dict) -> dict:
    """Mesh one shape, score it and write its lit picture; never raises for a bad shape.

    The shape is meshed and scored as evolution's candidates are
    (:func:`gielis.evolve.mesh_and_score`, under :data:`gielis.aesthetics.POLICY_CANDIDATE`);
    the picture is drawn from the same mesh.

    Parameters
    ----------
    job : dict
        ``space`` (JSON), ``genome``, ``measures`` (names), ``resolution``, ``thumb``
        (the PNG path to write).

    Returns
    -------
    dict
        ``valid``, ``reason`` (why not, or None), ``measures``, ``reasons``, ``seconds``
        (:meth:`gielis.evolve.Evaluation.to_dict` less the genome).
    """
    ev, mesh = mesh_and_score(_space(job["space"]), job["genome"], tuple(job["measures"]),
                              job["resolution"], keep_mesh=True)
    if ev.valid:
        t0 = time.perf_counter()
        try:
            still, _ = render.turntable(mesh, frames=1, size=THUMB_SIZE, elevation=25.0,
                                        renderer=_picture_renderer(THUMB_SIZE))
            with atomic_path(job["thumb"]) as tmp:
                render.save_png(tmp, still)
        except Exception as e:  # noqa: BLE001  (one odd shape must not end a person's session)
            ev.valid = False
            ev.reason = f"could not be drawn: {type(e).__name__}: {str(e)[:160]}"
        ev.seconds += time.perf_counter() - t0
    out = ev.to_dict()
    del out["genome"]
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
        # meshed as it was scored (and as its file prints)
        mesh = aesthetics.shape_mesh(_space(job["space"]).shape(job["genome"]),
                                     POLICY_CANDIDATE, job["resolution"])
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
    render.get_renderer(POLICY_CANDIDATE.view_size, POLICY_CANDIDATE.view_set)
    _picture_renderer(THUMB_SIZE)
    _picture_renderer(TURNTABLE_SIZE)
    time.sleep(0.2)  # hold this worker so the next warm-up lands on another one
    return time.perf_counter() - t0


def warm_up(pool: Executor) -> None:
    """Start ``pool``'s workers and their renderers now (returns at once).

    Parameters
    ----------
    pool : gielis.parallel.Executor
        The session's pool; nothing is done for one that runs in this process.
    """
    if pool.workers > 1:
        for i in range(pool.workers):
            pool.submit(_warm_up, i)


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
