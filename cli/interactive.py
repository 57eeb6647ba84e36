"""``gielis interactive``: rate shapes in the browser or the terminal (paper 000, Experiment 3)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from gielis.shapes.errors import ParameterError

from .options import add_dask_option, flag_for

if TYPE_CHECKING:
    from gielis.interactive import SessionConfig

__all__ = ["add_parser", "run_interactive"]

_EXAMPLES = """examples:
  gielis interactive                              # paper 000: donut, 10 generations of 9
  gielis interactive --genome supershape --pop 12 --generations 6
  gielis interactive --terminal                   # a contact sheet per generation, keyed ratings
  gielis interactive --resume runs/interactive-20261215-081500-s1
  gielis interactive --assist                     # the learned taste rates what it is sure of
  gielis interactive --rater view_complexity --run runs/sim   # a measure plays the person
  gielis interactive --dask local:2               # shapes and pictures on a Dask cluster
  gielis evolve --objectives taste:runs/sim,faces:min         # evolve against that taste

The page is at http://127.0.0.1:PORT/TOKEN/ (printed); only this computer can open it and
only with the token. Every rating is stored in RUN/run.sqlite the moment it is given:
close the page or press Ctrl-C at any time and continue with --resume RUN. Exit codes:
0 finished, 1 failed, 2 bad arguments, 130 stopped (resume it with --resume RUN).
"""


def add_parser(sub) -> None:
    """Add the ``interactive`` subcommand.

    Parameters
    ----------
    sub : argparse subparsers
        ``gielis``'s subcommands.
    """
    p = sub.add_parser("interactive", help="rate shapes and evolve them (paper 000, exp. 3)",
                       description="Interactive evolution: each generation you rate every "
                       "shape from 1 to 10, and NSGA-II breeds the next from your ratings and "
                       "the other objectives. A model learns your taste as you go.",
                       epilog=_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--genome", choices=("donut", "supershape"), default="donut",
                   help="donut (paper 000, default: 13 genes, wraps fixed) or supershape")
    p.add_argument("--range", default="0-60", help="supershape number range (default 0-60)")
    p.add_argument("--pop", type=int, default=9, help="shapes per generation (default 9)")
    p.add_argument("--generations", type=int, default=10, help="generations (default 10)")
    p.add_argument("--objectives", default="rating,faces:min", metavar="A,B",
                   help="the rating and measures (default rating,faces:min: faces is U + V)")
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument("--run", metavar="DIR", help="run folder (default "
                   "runs/interactive-DATE-sSEED)")
    p.add_argument("--resume", metavar="DIR", help="continue the run in DIR where it stopped")
    p.add_argument("--port", type=int, default=0, help="port on 127.0.0.1 (default: a free one)")
    p.add_argument("--terminal", action="store_true",
                   help="no browser: a contact sheet PNG per generation, ratings from stdin")
    p.add_argument("--rater", metavar="MEASURE",
                   help="a measure output rates instead of a person (NAME or NAME:min)")
    p.add_argument("--assist", action="store_true",
                   help="the learned taste rates shapes it is sure of; you rate the rest")
    p.add_argument("--assist-std", type=float, default=0.75, metavar="POINTS",
                   help="how sure: the model's std below this many rating points (0.75)")
    p.add_argument("--workers", type=int, default=2,
                   help="processes for the shapes' measures and pictures (default 2)")
    add_dask_option(p)
    p.set_defaults(func=run_interactive)


def _config(args) -> SessionConfig:
    # gielis.interactive loads pymoo, scikit-learn and the measures: only when a session runs
    from gielis.interactive import SessionConfig

    return SessionConfig(genome=args.genome, range=args.range, pop=args.pop,
                         generations=args.generations,
                         objectives=tuple(s.strip() for s in args.objectives.split(",")
                                          if s.strip()),
                         seed=args.seed, assist=args.assist, assist_std=args.assist_std,
                         rater=args.rater)


def run_interactive(args) -> int:
    """Run ``gielis interactive``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    # heavy (pymoo): loaded when the command runs, not for --help
    from gielis.evolve.config import ConfigError

    try:
        return _interactive(args)
    except ConfigError as e:  # the library names the option; the user typed a flag
        raise ParameterError(f"{flag_for(e.parameter, args.resume is not None)} "
                             f"{e.problem}") from None


def _interactive(args) -> int:
    # heavy (pymoo, scikit-learn, the renderer): loaded when the command runs, not for --help
    from gielis.interactive import SessionConfig
    from gielis.interactive.server import RatingServer  # (the same)
    if args.workers < 1:
        raise ParameterError(f"--workers {args.workers} is out of range: >= 1")
    if not 0 <= args.port <= 65535:
        raise ParameterError(f"--port {args.port} is out of range: 0 to 65535")
    resume = args.resume is not None
    config = None if resume else _config(args)
    run_dir = Path(args.resume or args.run or
                   f"runs/interactive-{time.strftime('%Y%m%d-%H%M%S')}-s{args.seed}")
    if resume and (run_dir / "config.json").is_file():
        rater = SessionConfig.read(run_dir / "config.json").rater
    else:
        rater = config.rater if config is not None else None
    if args.terminal or rater:
        return _local(run_dir, config, resume, args)
    print(f"{'Resuming' if resume else 'Run folder'} {run_dir}: making the first pictures...",
          flush=True)
    server = RatingServer(run_dir, config, resume=resume, port=args.port,
                          workers=args.workers)
    if server.finished.is_set():  # a finished run: nothing to rate, nothing to serve
        server.stop()
        _finished(run_dir, "was already finished")
        return 0
    print(f"Open {server.url}\nin your browser (Ctrl-C stops; --resume {run_dir} continues)",
          flush=True)
    try:
        server.serve_forever()  # until "Finish" on the page
    except KeyboardInterrupt:
        if server.finished.is_set():
            _finished(run_dir, "is finished")
            return 0
        print(f"\nStopped; every rating is stored. Continue with: gielis interactive "
              f"--resume {run_dir}", file=sys.stderr)
        return 130
    _finished(run_dir, "is finished; the page's server has stopped")
    return 0


def _finished(run_dir: Path, how: str) -> None:
    print(f"\nThe run {run_dir} {how}. Results: the gallery {run_dir / 'gallery' / 'index.html'}"
          f" (open it from disk), the final set in {run_dir / 'summary.json'}", flush=True)


def _local(run_dir: Path, config, resume: bool, args) -> int:
    # heavy, as above
    from gielis.interactive.session import Session
    from gielis.interactive.terminal import run_terminal, run_with_rater  # (the same)

    session = Session(run_dir, config, resume=resume, workers=args.workers)
    try:
        print(f"Run folder {run_dir}", flush=True)
        if session.config.rater and not args.terminal:
            run_with_rater(session)
            done = True
        else:
            done = run_terminal(session)
    except KeyboardInterrupt:
        print(f"\nStopped; every rating is stored. Continue with: gielis interactive "
              f"--resume {run_dir}{' --terminal' if args.terminal else ''}", file=sys.stderr)
        return 130
    finally:
        session.close()
    if not done:
        print(f"Continue with: gielis interactive --resume {run_dir} --terminal",
              file=sys.stderr)
        return 130
    print(f"Done. Gallery: {run_dir / 'gallery' / 'index.html'}")
    return 0
