"""The files of a scoring batch a gallery shows: the ranking and the failures.

Every scored file gets a page; the first ``turntables`` of the ranking also get the
multi-view strip and the draggable turntable. Files that could not be scored are listed
on the index with why, and get no page.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from pathlib import Path

import gielis.aesthetics as aesthetics
from gielis.filescore.outputs import read_results
from gielis.filescore.record import FileResult, escape_controls
from gielis.shapes.errors import OptionError, ParameterError

from .entries import Entry
from .names import slug

__all__ = ["load_scores"]


def _records(source) -> list:
    if isinstance(source, str | Path):
        path = Path(source)
        if not path.is_file():
            raise ParameterError(f"{path}: no such scores file (the JSON of a scored "
                                 "batch, as gielis.filescore.write_json writes it)")
        if path.suffix.lower() != ".json":
            # The CSV drops the reasons and the printability details pages show.
            raise ParameterError(f"{path}: a gallery is built from a scored batch's JSON "
                                 "(gielis.filescore.write_json), not from "
                                 f"{path.suffix or 'this file'}")
        try:
            return read_results(path)
        except (ValueError, OSError, KeyError, UnicodeDecodeError) as e:
            raise ParameterError(f"{path}: not a scored batch's JSON ({e})") from None
    return [r if isinstance(r, FileResult) else FileResult.from_dict(r) for r in source]


def _titles(records) -> dict[int, str]:
    """Each record's title: its path relative to the folder all the batch's files share.

    Two files named ``part.stl`` in different folders then read ``a/part.stl`` and
    ``b/part.stl``; a batch from one folder shows plain file names.
    """
    paths = [os.path.abspath(r.path or r.file) for r in records]
    try:
        root = os.path.commonpath([os.path.dirname(p) for p in paths]) if paths else ""
    except ValueError:  # different drives (Windows)
        root = ""
    return {id(r): escape_controls(os.path.relpath(p, root) if root else p)
            for r, p in zip(records, paths, strict=True)}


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
    records = _records(source)
    titles = _titles(records)
    entries, failed = [], []
    for r in records:
        title = titles[id(r)]
        if r.ok and not os.path.isfile(r.path or r.file):
            # Nothing to render from: list it with why rather than show broken pictures.
            failed.append({"title": title, "file": r.file,
                           "error": "source file is gone (deleted or moved since it was "
                           "scored), so it has no pictures"})
            continue
        if not r.ok:
            failed.append({"title": title, "file": r.file, "error": r.error})
            continue
        e = Entry(slug=slug(Path(r.file).stem, r.path or r.file), title=title,
                  slicer=r.slicer,
                  source=("file", r.path or r.file),
                  measures={k: float(v) for k, v in r.scores.items()},
                  reasons=dict(r.reasons), printability=r.printability,
                  notes=list(r.notes))
        entries.append(e)
    names = list(dict.fromkeys(k for e in entries for k in e.measures))
    if sort is not None and entries and sort not in names:
        raise OptionError("sort", f"{sort!r} is not a score in this batch; use one of "
                             f"{', '.join(names)}")
    sort = sort or (names[0] if names else None)
    if sort is not None:
        m = aesthetics.output_index().get(sort)
        direction, target = (m.direction_of(sort), m.target) if m else ("maximize", None)
        key = _sort_key(direction, target)
        entries.sort(key=lambda e: key(e, sort))
    for i, e in enumerate(entries):
        e.rank = i + 1
        e.position = f"rank {e.rank}"
        e.featured = i < turntables
    info = {"files": len(records), "scored": len(entries), "failed": len(failed),
            "sort": sort, "featured": sum(e.featured for e in entries)}
    return entries, failed, info
