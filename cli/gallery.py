"""``gielis gallery``: a static HTML gallery of a run folder or of scored files."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gielis.shapes.errors import GielisError, ParameterError

from .options import add_dask_option

__all__ = ["add_parser", "run"]

_EXAMPLES = """examples:
  gielis gallery runs/nsga2-demo -o site/
  gielis gallery scores.json -o site/ --sort view_complexity
  gielis gallery runs/big -o site/ --max-shapes 200 --turntables 30 --workers 2

SOURCE is a run folder (written by 'gielis evolve') or a JSON file written by
'gielis score ... --json FILE'. The gallery opens from disk (file://) with no server:
open DIR/index.html. For a run, pages are made for the final set, the best
--per-objective shapes of each objective, then the newest shapes, up to --max-shapes;
the first --turntables of those also get a four-view strip. Every page has a 3D view
(drag to turn) that works offline. The final set's pictures are reused from the run's
best/ folder (nothing is drawn twice), and so are the 3MF downloads of its first shapes,
best first: at most --downloads of them, while they fit in --downloads-mb megabytes
(the defaults keep a 200-evaluation run's gallery near 25 MB). Every other shape is made
by the command on its page, which writes the same file. An existing gallery folder is
replaced only with --force.
"""


#: The download defaults (gielis.gallery.run_source's MAX_DOWNLOADS and DOWNLOAD_MB; a test
#: keeps them equal, and the parser does not import the gallery).
_DOWNLOADS, _DOWNLOADS_MB = 24, 8.0


def add_parser(sub) -> None:
    """Add ``gallery`` to the ``gielis`` subcommands.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``gielis`` command's subparsers.
    """
    p = sub.add_parser(
        "gallery", help="write a static HTML gallery of a run or of scored files",
        description="Write a static HTML gallery (cards and table, charts, a page per "
        "shape with a 3D view, 3MF downloads) of a run folder or a 'gielis score --json' "
        "file.",
        epilog=_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("source", metavar="SOURCE", help="a run folder or a scores JSON file")
    p.add_argument("-o", "--output", metavar="DIR", required=True,
                   help="the gallery folder to write (created if missing)")
    p.add_argument("--force", action="store_true",
                   help="replace the gallery already in DIR (else a non-empty DIR is refused)")
    add_dask_option(p)
    p.add_argument("-j", "--workers", type=int, default=2, metavar="N",
                   help="worker processes rendering pictures (default 2; 1: in-process)")
    p.add_argument("--max-shapes", type=int, default=500, metavar="N",
                   help="runs: most shapes to give pages (default 500)")
    p.add_argument("--per-objective", type=int, default=10, metavar="N",
                   help="runs: best shapes per objective always included (default 10)")
    p.add_argument("--turntables", type=int, default=30, metavar="N",
                   help="shapes that get the four-view strip, best first (default 30)")
    p.add_argument("--sort", metavar="SCORE",
                   help="scored files: the score that ranks them (default: the first)")
    p.add_argument("--downloads", type=int, default=_DOWNLOADS, metavar="N",
                   help="runs: 3MF downloads for at most the first N of the final set, best "
                   f"first (default {_DOWNLOADS})...")
    p.add_argument("--downloads-mb", type=float, default=_DOWNLOADS_MB, metavar="MB",
                   help="...while their files together fit in MB megabytes (default "
                   f"{_DOWNLOADS_MB:g}; "
                   "the others keep the command on their page, which writes the same file)")
    p.add_argument("--no-downloads", action="store_true",
                   help="no 3MF downloads (the pages still give the command)")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress line")
    p.set_defaults(func=run)


def run(args) -> int:
    """Build the gallery; print the path of its index. Returns the exit status."""
    # The gallery pulls in rendering and the measures: only when the command runs.
    from gielis.gallery import GalleryExists

    for name in ("workers", "max_shapes", "turntables"):
        if getattr(args, name) < (1 if name == "workers" else 0):
            raise ParameterError(f"--{name.replace('_', '-')} {getattr(args, name)} "
                                 "is too small")
    if args.per_objective < 0:
        raise ParameterError(f"--per-objective {args.per_objective} must be >= 0")
    if args.downloads < 0 or not args.downloads_mb >= 0:
        raise ParameterError(f"--downloads {args.downloads} / --downloads-mb "
                             f"{args.downloads_mb} must be 0 or more")
    try:
        return _build(args)
    except GalleryExists as e:
        raise GielisError(
            f"-o {e.path} already exists and holds a gallery: pass --force to replace it, "
            "or choose another folder" if e.is_gallery else
            f"-o {e.path} already exists and holds other files: choose another folder "
            "(--force replaces only a gallery, a folder with its index.html)") from None


def _build(args) -> int:
    # The gallery pulls in rendering and the measures: only when the command runs.
    from gielis.gallery import build_run_gallery, build_scores_gallery

    src = Path(args.source)
    common = {"workers": args.workers, "turntables": args.turntables,
              "downloads": not args.no_downloads, "progress": not args.quiet,
              "force": args.force}
    if src.is_dir():
        if args.sort:
            raise ParameterError("--sort is for scored files; a run's table sorts in the page")
        report = build_run_gallery(src, args.output, max_shapes=args.max_shapes,
                                   per_objective=args.per_objective,
                                   max_downloads=args.downloads,
                                   download_mb=args.downloads_mb, **common)
    elif src.is_file():
        report = build_scores_gallery(src, args.output, sort=args.sort, **common)
    else:
        raise ParameterError(f"{src}: no such run folder or scores file")
    for line in report["failed"]:
        print(f"gielis gallery: could not render {line}", file=sys.stderr)
    print(report["index"])
    return 0
