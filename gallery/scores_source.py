"""The files of a scoring batch a gallery shows: the ranking and the failures.

Every scored file gets a page; the first ``turntables`` of the ranking also get the
multi-view strip and the draggable turntable. Files that could not be scored are listed
on the index with why, and get no page.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path

from gielis.shapes.errors import ParameterError

from .entries import Entry
from .names import slug

__all__ = ["load_scores"]


def _records(source) -> list:
    from gielis.filescore.outputs import read_results
    from gielis.filescore.record import FileResult

    if isinstance(source, str | Path):
        path = Path(source)
        if not path.is_file():
            raise ParameterError(f"{path}: no such scores file (write one with "
                                 "'gielis score PATH... --json FILE')")
        try:
            return read_results(path)
        except (ValueError, OSError, KeyError) as e:
            raise ParameterError(f"{path}: not a 'gielis score --json' file ({e})") from None
    return [r if isinstance(r, FileResult) else FileResult.from_dict(r) for r in source]


def _sort_key(direction: str, target: float | None):
    def key(e: Entry, name: str):
        v = e.measures.get(name, math.nan)
        if not math.isfinite(v):
            return (1, 0.0)
        if direction == "maximize":
            return (0, -v)
        if direction == "target":
            return (0, abs(v - (target or 0.0)))
        return (0, v)
    return key


def load_scores(source: str | Path | Iterable, *, sort: str | None = None,
                turntables: int = 30) -> tuple[list[Entry], list[dict], dict]:
    """Read scored-file records into entries (ranked) and failures ``{title, error}``.

    Parameters
    ----------
    source : path or iterable
        A ``gielis score --json`` file, or the records (``FileResult`` or their dicts).
    sort : str, optional
        The score that ranks the files, best first by its direction; default the first
        score of the batch.
    turntables : int
        How many of the top-ranked files get the strip and the turntable.
    """
    import gielis.aesthetics as aesthetics
    records = _records(source)
    entries, failed = [], []
    for r in records:
        if not r.ok:
            failed.append({"title": Path(r.file).name or r.file, "file": r.file,
                           "error": r.error})
            continue
        e = Entry(slug=slug(Path(r.file).stem, r.path or r.file), title=Path(r.file).name,
                  source=("file", r.path or r.file),
                  measures={k: float(v) for k, v in r.scores.items()},
                  reasons=dict(r.reasons), printability=r.printability,
                  notes=list(r.notes))
        entries.append(e)
    names = list(dict.fromkeys(k for e in entries for k in e.measures))
    if sort is not None and entries and sort not in names:
        raise ParameterError(f"--sort {sort!r} is not a score in this batch; use one of "
                             f"{', '.join(names)}")
    sort = sort or (names[0] if names else None)
    if sort is not None:
        direction, target = "maximize", None
        for m in aesthetics.measures().values():
            if sort in m.outputs:
                direction, target = m.direction_of(sort), m.target
        key = _sort_key(direction, target)
        entries.sort(key=lambda e: key(e, sort))
    for i, e in enumerate(entries):
        e.rank = i + 1
        e.featured = i < turntables
    info = {"files": len(records), "scored": len(entries), "failed": len(failed),
            "sort": sort, "featured": sum(e.featured for e in entries)}
    return entries, failed, info
