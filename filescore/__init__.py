"""gielis.filescore: scoring mesh files users bring, one file or a folder of thousands.

It sits above :mod:`gielis.aesthetics` (which only computes) and below the CLI and the
gallery, which use this public API:

- :func:`score_file`, :func:`score_files`, :func:`find_mesh_files` — load, check and score;
  a bad file gives a :class:`FileResult` with a one-line ``error``, never an exception;
- :func:`read_results`, :func:`write_json`, :func:`write_csv` — the batch's outputs;
- :func:`format_table`, :func:`sort_results` — the terminal table;
- :func:`prepare_mesh` — a user's file loaded and welded as the measures see it.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

from gielis.parallel import WorkersFailing

from .batch import (
    CRASH_REASON,
    MAX_TRIANGLES,
    file_measures,
    find_mesh_files,
    output_names,
    score_file,
    score_files,
)
from .load import prepare_mesh
from .outputs import read_results, write_csv, write_json
from .record import FileResult, file_key
from .scorer import RENDER_SIZE, RENDER_VIEWS
from .table import format_table, sort_results

__all__ = [
    "CRASH_REASON", "FileResult", "MAX_TRIANGLES", "RENDER_SIZE",
    "RENDER_VIEWS", "WorkersFailing", "file_key", "file_measures", "find_mesh_files",
    "format_table", "output_names", "prepare_mesh", "read_results", "score_file",
    "score_files", "sort_results", "write_csv", "write_json",
]
