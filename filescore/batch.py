"""Scoring mesh files users bring: one file, or a folder of thousands.

:func:`score_file` loads, checks and scores one file and never raises for a bad file: the
returned :class:`FileResult` carries a one-line ``error`` instead. :func:`score_files` runs
it over many files, in-process for ``workers=1`` or in spawned worker processes, each with
its own renderer (one GL context per process; only numbers come back), through
:mod:`gielis.parallel`.
"""

from __future__ import annotations

import functools
import math
import time
import warnings
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import numpy as np

from gielis.aesthetics import POLICY_FILE, ScoringPolicy
from gielis.parallel import make_executor
from gielis.shapes import MeshError, reader_extensions

from .load import MAX_TRIANGLES, prepare_mesh
from .record import FileResult, file_key
from .scorer import (
    BLANK_VIEWS,
    RENDER_SIZE,
    RENDER_VIEWS,
    file_measures,
    output_names,
    registry_scorer,
)
from .slicer import card_fields, slice_for_print

__all__ = ["score_file", "score_files", "find_mesh_files", "FileResult",
           "MAX_TRIANGLES", "file_measures", "output_names", "CRASH_REASON"]

#: The error of a file whose scoring killed its worker process twice (a crash in a C
#: library); how the worker died follows in brackets.
CRASH_REASON = "the worker process crashed while scoring this file"

Scorer = Callable[..., tuple[dict[str, float], dict[str, str]]]


def find_mesh_files(paths: Iterable[str | Path], *, recursive: bool = False) -> list[Path]:
    """Return the files to score for the paths a user gave, in a stable order.

    A file is kept whatever its extension (the user named it; a bad one is reported when
    scored); a path that does not exist is kept too, so it is reported rather than lost. A
    folder gives its files with an extension a reader is registered for
    (:func:`gielis.shapes.reader_extensions`), sorted by name,
    and with ``recursive`` those of its subfolders. Each file is listed once.
    """
    out: list[Path] = []
    seen: set[str] = set()

    def add(p: Path) -> None:
        k = file_key(p)[0]
        if k not in seen:
            seen.add(k)
            out.append(p)

    for raw in paths:
        p = Path(raw)
        if not p.is_dir():
            add(p)
            continue
        try:
            found = sorted(p.rglob("*") if recursive else p.iterdir(), key=str)
        except OSError:  # an unreadable folder is reported as an entry, not a crash
            add(p)
            continue
        exts = reader_extensions()
        for f in found:
            if f.suffix.lower().lstrip(".") in exts and not f.is_dir() \
                    and not f.name.startswith("."):
                add(f)
    return out


def score_file(path: str | Path, measures: Iterable[str] | None = None, *,
               max_triangles: int | None = MAX_TRIANGLES,
               size: int = RENDER_SIZE, views: str = RENDER_VIEWS,
               scorer: Scorer | None = None, units: str = "mm",
               size_mm: float | None = None, slicer: dict | None = None) -> FileResult:
    """Load and score one mesh file; a bad file gives a result with ``error`` set.

    Parameters
    ----------
    path : str or Path
    measures : iterable of str, optional
        Registry measure names; default: the default set less the genome measures (see
        :func:`file_measures`).
    max_triangles : int or None
        Meshes with more triangles are simplified to this many (None: never).
    size, views : int, str
        Render settings for the view-based measures (the file policy's by default,
        :data:`gielis.aesthetics.POLICY_FILE`).
    scorer : callable, optional
        Stand-in for the registry scorer, ``scorer(mesh, names, policy=)`` ->
        ``(scores, reasons)``; must be picklable when used with workers.
    units : str
        The unit of the file's coordinates (``mm``, ``cm``, ``m``, ``in``): the file is
        checked for printing at its own size (the file policy's reading).
    size_mm : float, optional
        Check printing with the longest side at this many mm instead.
    slicer : dict, optional
        Also slice the mesh with PrusaSlicer as the print checks would print it, with
        these options of :func:`gielis.filescore.slicer.slice_mesh` (``{}``: its
        defaults); the record's ``slicer`` holds the ``slicer_*`` fields.

    Returns
    -------
    FileResult
        Scores are NaN with a reason where a measure does not apply (an open mesh has no
        volume, say); the printability report says whether the mesh is watertight.

    Examples
    --------
    >>> score_file("no/such/file.stl").error
    'no such file'
    """
    names = file_measures(None if measures is None else tuple(measures))
    return _score_one(Path(path), names=names, max_triangles=max_triangles,
                      scorer=scorer or registry_scorer,
                      policy=_policy(size, views, size_mm, units), slicer=slicer)


def _policy(size: int, views: str, size_mm: float | None, units: str) -> ScoringPolicy:
    """Return the file policy with a call's render settings and print size."""
    return POLICY_FILE.replace(view_size=size, view_set=views, size_mm=size_mm, units=units)


def _score_one(path: Path, *, names: tuple[str, ...], max_triangles: int | None,
               scorer: Scorer, policy: ScoringPolicy = POLICY_FILE,
               slicer: dict | None = None) -> FileResult:
    # Heavy (the measures and the ray engine): imported in the worker that scores.
    from gielis.aesthetics.printability import printability, report_scores

    # The print checks run once, at the file's own size (the scorer would use the size
    # generated shapes are exported at); their scores come from that report.
    measured = tuple(n for n in names if n != "print_checks")

    t0 = time.perf_counter()
    resolved, nbytes, mtime = file_key(path)
    rec = FileResult(file=str(path), path=resolved, size=nbytes, mtime_ns=mtime)
    try:
        # Broken files make numpy and trimesh warn on the way to the error we report.
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            mesh, rec.notes, rec.simplified_from = prepare_mesh(path,
                                                                max_triangles=max_triangles)
            rec.triangles = int(len(mesh.faces))
            rec.scores, rec.reasons = scorer(mesh, measured, policy=policy)
            rec.notes += _blank_note(rec.reasons)
            report = printability(mesh, **policy.print_options)
            rec.printability = _plain(report)
            if measured != names:
                checks = report_scores(report)
                rec.scores.update(checks)
                why = "; ".join(report.get("reasons") or ()) or "undefined for this input"
                rec.reasons.update({k: f"print_checks: {why}" for k, v in checks.items()
                                    if math.isnan(v)})
            if slicer is not None:
                rec.slicer = card_fields(slice_for_print(mesh, report, **slicer))
    except MeshError as e:
        rec.error = e.fault
    except MemoryError:
        rec.error = "ran out of memory while scoring (try a lower --max-triangles)"
    except Exception as e:  # noqa: BLE001  (one odd file must not stop a batch of thousands)
        text = str(e).strip().splitlines()[0][:200] if str(e).strip() else ""
        rec.error = f"scoring failed ({type(e).__name__}{': ' + text if text else ''})"
    rec.seconds = time.perf_counter() - t0
    return rec


def _blank_note(reasons: dict[str, str]) -> list[str]:
    # Nearly blank views make view scores NaN: say so where people look (table, gallery).
    blank = next((r for r in reasons.values() if r.startswith(BLANK_VIEWS)), None)
    return [] if blank is None else [blank.split(" - ")[0]]


def _plain(report: dict) -> dict:
    """Return the printability report with plain Python values (for JSON, pickling)."""
    out = {}
    for k, v in report.items():
        if isinstance(v, bool | str) or v is None:
            out[k] = v
        elif isinstance(v, dict):
            out[k] = _plain(v)
        elif isinstance(v, list | tuple):
            out[k] = [x if isinstance(x, str) else float(x) for x in v]
        else:
            out[k] = bool(v) if type(v).__name__ == "bool_" else float(v)
            if isinstance(out[k], float) and not math.isfinite(out[k]):
                out[k] = None  # JSON has no NaN; an open mesh has no wall
    return out


def _crashed(path: Path, how: str) -> FileResult:
    resolved, nbytes, mtime = file_key(path)
    return FileResult(file=str(path), path=resolved, size=nbytes, mtime_ns=mtime,
                      error=f"{CRASH_REASON} ({how})")


def score_files(paths: Iterable[str | Path], measures: Iterable[str] | None = None, *,
                workers: int = 1, progress: Callable[[FileResult], None] | None = None,
                max_triangles: int | None = MAX_TRIANGLES,
                size: int = RENDER_SIZE, views: str = RENDER_VIEWS,
                scorer: Scorer | None = None, units: str = "mm",
                size_mm: float | None = None, slicer: dict | None = None
                ) -> Iterator[FileResult]:
    """Score many files; yields one :class:`FileResult` per path, in input order.

    ``workers=1`` scores in this process (its renderer is reused across files); more
    spawn that many worker processes, each keeping one renderer, and only the numbers come
    back (:func:`gielis.parallel.make_executor`). A file whose scoring kills its worker
    is scored again alone; if it kills it again it gets :data:`CRASH_REASON` as its error
    and the batch goes on. ``progress(result)`` is called as each result is yielded. Other
    parameters are those of :func:`score_file`; measures are checked before any file is
    read.

    Raises
    ------
    ValueError
        For an unknown measure or ``workers < 1``.
    gielis.parallel.WorkersFailing
        While iterating, when workers keep dying whatever file they score.
    """
    names = file_measures(None if measures is None else tuple(measures))
    if int(workers) < 1:
        raise ValueError(f"workers={workers} must be >= 1")
    paths = [Path(p) for p in paths]
    job = functools.partial(_score_one, names=names, max_triangles=max_triangles,
                            scorer=scorer or registry_scorer,
                            policy=_policy(size, views, size_mm, units), slicer=slicer)
    return _scoring(job, paths, 1 if len(paths) <= 1 else int(workers), progress)


def _scoring(job, paths: list[Path], workers: int, progress) -> Iterator[FileResult]:
    # A separate generator so that score_files checks its arguments when called, not
    # when first iterated; the workers end with it (finished, interrupted or dropped).
    with make_executor(workers) as ex:
        if hasattr(ex, "check_readable"):
            # a cluster's workers read the files themselves, on their own machines
            paths = [p.absolute() for p in paths]
            ex.check_readable([p for p in paths[:8] if p.is_file()])
        for rec in ex.map(job, paths, on_crash=_crashed):
            if progress is not None:
                progress(rec)
            yield rec
