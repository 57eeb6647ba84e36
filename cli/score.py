"""``gielis score``: score mesh files users bring, one or a folder of thousands."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import time
from pathlib import Path

from gielis.shapes.errors import GielisError, ParameterError
from gielis.shapes.jsonfile import read_json
from gielis.shapes.locks import lock_file

from .options import add_dask_option

__all__ = ["add_parser", "run"]

_EXAMPLES = """examples:
  gielis score model.stl
  gielis score prints/ --recursive --sort view_complexity --json scores.json --csv scores.csv
  gielis score a.stl b.obj c.ply --measures view_complexity,axis_symmetry
  gielis score big-folder/ --workers 2 --json scores.json --resume
  gielis score prints/ --json scores.json --gallery prints-gallery/ --sort mirror_symmetry
  gielis score scan.stl --max-triangles 50000
  gielis score part.stl --units in          # a file drawn in inches
  gielis score shape.stl --size-mm 60       # checked for printing at 60 mm
  gielis score prints/ --slicer --json s.json  # PrusaSlicer's verdict, time and filament

A folder gives its files with a mesh extension (stl, obj, ply, off, 3mf, glb, gltf, dae,
zae, step, stp, dxf, ...); --recursive also searches its subfolders. Broken or hostile
files (empty, truncated, not a mesh, NaN coordinates, no faces, zero-area faces, symlink
loops, zip bombs, headers declaring more than the file holds) are reported with a
one-line reason and the rest are scored. Meshes over --max-triangles are simplified.
--json/--csv may not name an input or each other. JSON and CSV are written atomically
and saved every --save-every files, so an interrupted batch keeps what it scored;
--resume then keeps files already scored whose path, size and modification time are
unchanged, tries failed files again, and keeps the earlier output's score columns.

exit status:
  0  every file was scored
  1  some files could not be scored (see the note column / the "error" field)
  2  bad arguments: no paths, unknown measure, bad --sort, no mesh files found, an
     output that is an input, an earlier output --resume cannot read, ...
"""

#: Save partial outputs at least this often during a batch, seconds.
_SAVE_SECONDS = 30.0


def add_parser(sub) -> None:
    """Add the ``score`` sub-parser.

    Parameters
    ----------
    sub : argparse subparsers
        From ``ArgumentParser.add_subparsers``.
    """
    p = sub.add_parser(
        "score", help="score mesh files (STL, OBJ, PLY, ...) with the aesthetic measures",
        description="Score mesh files, or folders of them, with the aesthetic measures; "
        "print a table and optionally write JSON, CSV and a gallery.",
        epilog=_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("paths", nargs="+", metavar="PATH", help="mesh files and folders")
    p.add_argument("-r", "--recursive", action="store_true",
                   help="search folders' subfolders too")
    p.add_argument("--measures", metavar="A,B,C",
                   help="registry measures to run (default: the default set, less those "
                   "that need formula genes; an unknown name lists the usable ones)")
    p.add_argument("--sort", metavar="SCORE", help="sort the table best first by this score")
    p.add_argument("--json", metavar="FILE", help="write every record as JSON")
    p.add_argument("--csv", metavar="FILE", help="write one row per file as CSV")
    p.add_argument("--gallery", metavar="DIR",
                   help="write a static HTML gallery of the scored files (ranked by --sort)")
    add_dask_option(p)
    p.add_argument("-j", "--workers", type=int, default=1, metavar="N",
                   help="worker processes, each with its own renderer (default 1: in-process)")
    p.add_argument("--resume", action="store_true",
                   help="skip files already scored in the existing --json/--csv output")
    p.add_argument("--max-triangles", type=int, metavar="N", default=None,
                   help="simplify meshes with more triangles to N (default 200000; 0: never)")
    p.add_argument("--units", choices=("mm", "cm", "m", "in"), default="mm",
                   help="the unit of the files' coordinates: each file is checked for "
                   "printing at its own size (default mm)")
    p.add_argument("--size-mm", type=float, default=None, metavar="MM",
                   help="check printing with each file's longest side at MM millimetres "
                   "instead of its own size")
    p.add_argument("--slicer", action="store_true",
                   help="also slice each file with PrusaSlicer (Debian's prusa-slicer) as the "
                   "print checks would print it: its verdict, print time and filament")
    p.add_argument("--slicer-profile", metavar="INI", default=None,
                   help="a PrusaSlicer .ini loaded over gielis's profile (0.4 mm nozzle, "
                   "0.2 mm layers, PLA); implies --slicer")
    p.add_argument("--slicer-supports", action="store_true",
                   help="slice with automatic supports and report their volume; implies "
                   "--slicer")
    p.add_argument("--slicer-timeout", type=float, default=None, metavar="S",
                   help="stop a slice after S seconds (default 300); implies --slicer")
    # Kept so older command lines still run: the wall is now measured at every face.
    p.add_argument("--wall-rays", type=int, default=0, help=argparse.SUPPRESS)
    p.add_argument("--save-every", type=int, default=20, metavar="N",
                   help="save partial JSON/CSV every N files (and every 30 s; default 20)")
    p.add_argument("-q", "--quiet", action="store_true",
                   help="no table and no progress bar (outputs and exit status only)")
    p.set_defaults(func=run)


def _check_args(args):
    """Validate everything that can be checked before reading any file."""
    # lazy: the measures' heavy imports (see _resumable)
    from gielis.filescore.batch import MAX_TRIANGLES, file_measures, output_names

    if args.gallery:
        _check_gallery_folder(args)
    names = None
    if args.measures is not None:
        names = [s.strip() for s in args.measures.split(",") if s.strip()]
        if not names:
            raise ParameterError("--measures is empty: give measure names, e.g. "
                                 "--measures view_complexity,axis_symmetry")
    try:
        measures = file_measures(names)
    except ValueError as e:
        raise ParameterError(f"--measures: {e}") from None
    scores = output_names(measures)
    if args.sort is not None and args.sort not in scores:
        raise ParameterError(f"--sort {args.sort!r} is not a score of the chosen measures; "
                             f"use one of {', '.join(scores)}")
    if args.workers < 1:
        raise ParameterError(f"--workers {args.workers} must be at least 1")
    if args.save_every < 1:
        raise ParameterError(f"--save-every {args.save_every} must be at least 1")
    if args.size_mm is not None and not (args.size_mm > 0 and args.size_mm < float("inf")):
        raise ParameterError(f"--size-mm {args.size_mm} must be a positive length in mm")
    limit = MAX_TRIANGLES if args.max_triangles is None else args.max_triangles
    if limit != 0 and limit < 4:
        raise ParameterError(f"--max-triangles {limit} is too small: give at least 4, or 0 "
                             "for no limit")
    if args.resume and not (args.json or args.csv):
        raise ParameterError("--resume needs --json or --csv: the output to resume from")
    args.slicer_options = _slicer_options(args)
    return measures, scores, (limit or None)


def _slicer_options(args) -> dict | None:
    """Return the options to slice with, or None; a missing slicer stops here (exit 1)."""
    if not (args.slicer or args.slicer_profile or args.slicer_supports
            or args.slicer_timeout is not None):
        return None
    from gielis.filescore.slicer import find_slicer  # lazy, as every filescore import here

    opts: dict = {"supports": bool(args.slicer_supports)}
    if args.slicer_profile is not None:
        if not Path(args.slicer_profile).is_file():
            raise ParameterError(f"--slicer-profile {args.slicer_profile} is not a file: give "
                                 "a PrusaSlicer .ini")
        opts["profile"] = str(Path(args.slicer_profile).resolve())
    if args.slicer_timeout is not None:
        if not args.slicer_timeout > 0:
            raise ParameterError(f"--slicer-timeout {args.slicer_timeout} must be a positive "
                                 "number of seconds")
        opts["timeout"] = float(args.slicer_timeout)
    find_slicer()
    return opts


def _check_gallery_folder(args) -> None:
    """Refuse a --gallery folder that is not empty before any file is scored (exit 2)."""
    out = Path(args.gallery)
    if out.exists() and not out.is_dir():
        raise ParameterError(f"--gallery {out} is a file; give a folder for the gallery")
    if out.is_dir() and any(out.iterdir()):
        again = (f"; or score into --json and rebuild it with: gielis gallery JSON -o {out} "
                 "--force" if (out / "index.html").is_file() else "")
        raise ParameterError(f"--gallery {out} already exists and is not empty: choose "
                             f"another folder or remove it{again}")


def _check_outputs(args, paths) -> None:
    """Refuse an output that is an input, or two outputs that are one file (exit 2)."""
    outs = [(flag, out) for flag, out in (("--json", args.json), ("--csv", args.csv)) if out]
    seen: dict[object, str] = {}
    for flag, out in outs:
        if Path(out).is_dir():
            raise ParameterError(f"{flag} {out} is a folder; give a file name for the output")
        key = _same_file_key(out)
        if key in seen:
            raise ParameterError(f"{flag} {out} and {seen[key]} are the same file; give "
                                 "each output its own name")
        seen[key] = f"{flag} {out}"
    if not seen:
        return
    for p in paths:
        key = _same_file_key(p)
        if key in seen:
            raise ParameterError(f"{seen[key]} is also an input mesh ({p}); writing it would "
                                 "overwrite the mesh: give the output another name")


def _same_file_key(path) -> object:
    """Return what makes two paths one file: (device, inode) if it exists, else the real path."""
    try:
        st = os.stat(path)
        return (st.st_dev, st.st_ino)
    except OSError:
        return os.path.realpath(path)


def _resumable(args, paths, scores):
    """Earlier records still valid for these paths, and the score names they hold.

    A record is kept when its file's path, size and mtime are unchanged, it was scored (a
    failed file is tried again) and it holds every score asked for now. The names are
    those of the earlier output, so a smaller ``--measures`` keeps its other columns.
    """
    # Lazy, as every filescore import here: gielis.filescore pulls in the measures
    # (OpenCV, scikit-image), and `gielis --help` must not wait for them.
    from gielis.filescore.outputs import read_results
    from gielis.filescore.record import file_key  # lazy, as above

    old, old_names = [], []
    for out in (args.json, args.csv):  # the JSON first: it keeps the reasons and notes
        if out and Path(out).exists():
            try:
                old = read_results(out)
                old_names = _score_names(out, old)
            except (ValueError, OSError, UnicodeDecodeError) as e:
                raise ParameterError(f"--resume: {e}; move it away or drop --resume") \
                    from None
            break
    by_key = {r.key: r for r in old}
    kept = {}
    for i, p in enumerate(paths):
        r = by_key.get(file_key(p))
        if r is not None and r.ok and all(s in r.scores for s in scores):
            r.file = str(p)
            kept[i] = r
    return kept, old_names


def _score_names(out, records) -> list[str]:
    """Score columns of an earlier output: the JSON's list, else those the records hold."""
    if str(out).lower().endswith(".json"):
        names = read_json(out).get("scores") or []
        return [str(n) for n in names]
    return list(dict.fromkeys(k for r in records for k in r.scores))


class _Saver:
    """Writes the outputs with what is done so far, every few files or seconds."""

    def __init__(self, args, scores):
        self.args, self.scores = args, scores
        self.since, self.last = 0, time.monotonic()

    def write(self, records, *, complete: bool) -> None:
        # lazy: the measures' heavy imports (see _resumable)
        from gielis.filescore.outputs import write_csv, write_json

        if self.args.json:
            write_json(self.args.json, records, score_names=self.scores, complete=complete)
        if self.args.csv:
            write_csv(self.args.csv, records, score_names=self.scores)
        self.since, self.last = 0, time.monotonic()

    def tick(self, slots) -> None:
        self.since += 1
        due = self.since >= self.args.save_every or \
            time.monotonic() - self.last >= _SAVE_SECONDS
        if due and (self.args.json or self.args.csv):
            self.write([r for r in slots if r is not None], complete=False)


def run(args) -> int:
    """Score the files; print the table; write the outputs. Returns the exit status."""
    # lazy: the measures' heavy imports (see _resumable)
    from gielis.filescore.batch import find_mesh_files  # lazy, as above

    measures, scores, limit = _check_args(args)
    paths = find_mesh_files(args.paths, recursive=args.recursive)
    if not paths:
        raise ParameterError(f"no mesh files found in {', '.join(args.paths)}"
                             + ("" if args.recursive else " (try --recursive)"))
    _check_outputs(args, paths)
    # One writer per output: a second batch on the same --json/--csv stops here (exit 2).
    with contextlib.ExitStack() as locks:
        for out in (args.json, args.csv):
            if out:
                locks.enter_context(lock_file(out))
        return _score(args, paths, measures, scores, limit)


def _score(args, paths, measures, scores, limit) -> int:
    # lazy: the measures' heavy imports (see _resumable)
    from gielis.aesthetics.registry import output_index
    from gielis.filescore import WorkersFailing  # lazy, as above
    from gielis.filescore.batch import score_files  # lazy, as above
    from gielis.filescore.table import format_table, sort_results  # lazy, as above

    slots = [None] * len(paths)
    if args.resume:
        kept, old_names = _resumable(args, paths, scores)
        for i, r in kept.items():
            slots[i] = r
        # Columns of the earlier output stay, after the ones asked for now.
        scores = (*scores, *(n for n in old_names if n not in scores))
    todo = [i for i, r in enumerate(slots) if r is None]
    saver = _Saver(args, scores)
    t0 = time.perf_counter()
    bar = _progress(len(todo), quiet=args.quiet, resumed=len(paths) - len(todo))
    try:
        results = score_files([paths[i] for i in todo], measures, workers=args.workers,
                              max_triangles=limit, units=args.units,
                              size_mm=args.size_mm, slicer=args.slicer_options)
        for i, rec in zip(todo, results, strict=True):
            slots[i] = rec
            bar.update(1)
            saver.tick(slots)
    except WorkersFailing as e:
        bar.close()
        raise GielisError(str(e)) from None
    except KeyboardInterrupt:
        bar.close()
        done = [r for r in slots if r is not None]
        if args.json or args.csv:
            saver.write(done, complete=False)
            print(f"gielis score: saved {len(done)} of {len(paths)} files; run the same "
                  "command with --resume to score the rest", file=sys.stderr)
        raise
    bar.close()
    records = [r for r in slots if r is not None]
    if args.sort:
        m = output_index()[args.sort]
        records = sort_results(records, args.sort, m.direction_of(args.sort), m.target)
    if args.json or args.csv:
        saver.write(records, complete=True)
    if args.gallery:
        from gielis.gallery import build_scores_gallery  # lazy: Jinja2 and the renderer

        # The pictures render in their own spawned workers; only the records are passed.
        build_scores_gallery(records, args.gallery, workers=args.workers, sort=args.sort,
                             progress=not args.quiet)
    failed = sum(not r.ok for r in records)
    if not args.quiet:
        print(format_table(records, scores))
        _print_unit_hints(records)
        wrote = [o for o in (args.json, args.csv, args.gallery) if o]
        print(f"scored {len(records) - failed} of {len(records)} files"
              + (f" ({failed} failed)" if failed else "")
              + (f", {len(paths) - len(todo)} from the earlier output" if args.resume else "")
              + f" in {time.perf_counter() - t0:.1f} s"
              + (f"; wrote {', '.join(wrote)}" if wrote else ""), file=sys.stderr)
    return 1 if failed else 0


def _print_unit_hints(records) -> None:
    """Print a line for each file whose size suggests another unit than the one it was read in."""
    from gielis.shapes import UNITS, format_size  # lazy, as every import here

    out = []
    for r in records:
        pr = r.printability or {}
        unit = pr.get("likely_units")
        if unit and pr.get("size_mm"):
            factor = UNITS[unit] / UNITS[pr.get("units", "mm")]
            out.append(f"hint: {r.file} is {pr['checked_at']} read in {pr.get('units', 'mm')}; "
                       f"if it is drawn in {unit} it is "
                       f"{format_size([x * factor for x in pr['size_mm']])}: try --units {unit}")
    for line in out:
        print(line, file=sys.stderr)


def _progress(total: int, *, quiet: bool, resumed: int):
    from tqdm import tqdm  # lazy: only a batch shows progress

    # disable=None: tqdm draws only on a terminal, so piped or captured stderr stays clean.
    return tqdm(total=total, unit="file", file=sys.stderr, desc="scoring",
                disable=True if quiet or total < 2 else None, leave=False,
                postfix={"resumed": resumed} if resumed else None)
