"""The ``gielis`` command line: wires shapes, rendering, measures, evolution and galleries.

Each subcommand lives in its own module with ``add_parser(subparsers)`` and
``run(args) -> int``; this file only collects them and turns errors a user can cause into
one line on stderr and a non-zero exit code (2 for bad arguments, 1 for failures).

Start-up is part of the interface: ``gielis --help``, ``presets``, ``runs`` and ``show``
answer in well under 0.3 s because building the parser imports only the command modules,
and those import their heavy dependencies (numpy, trimesh, pymoo, OpenGL) inside the
functions that run a command (benchmarks/RESULTS.md has the ``-X importtime`` figures).
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import importlib.util
import sys
from importlib.metadata import version

from gielis.shapes.errors import BusyError, GielisError, OptionError, ParameterError

__all__ = ["main", "build_parser"]

#: Subcommand modules, in the order ``gielis --help`` lists them. Each must stay cheap to
#: import: no numpy, trimesh, pymoo or OpenGL at module level.
COMMAND_MODULES = ("gielis.cli.shape", "gielis.cli.render", "gielis.cli.score",
                   "gielis.cli.evolve", "gielis.cli.runs", "gielis.cli.gallery",
                   "gielis.cli.fit", "gielis.cli.measures", "gielis.cli.interactive",
                   "gielis.cli.experiment")

_EXAMPLES = """examples:
  gielis presets                          # the named shapes
  gielis shape --preset star -o star.stl --size-mm 60
  gielis evolve --pop 24 --generations 8  # evolve shapes (NSGA-II)
  gielis runs                             # list runs; gielis show RUN for one
  gielis gallery runs/RUN -o site/        # an HTML gallery to open from disk
  gielis interactive                      # rate shapes in the browser, evolve your taste
  gielis score my-models/ --json s.json   # score your own STL files
  gielis experiment range-sweep --quick   # rerun a paper's experiment, with its report

Run 'gielis COMMAND --help' for a command's options and examples.
"""


def _commands():
    for name in COMMAND_MODULES:
        if importlib.util.find_spec(name) is not None:
            yield importlib.import_module(name)


def build_parser() -> argparse.ArgumentParser:
    """Return the ``gielis`` parser with every subcommand of :data:`COMMAND_MODULES`."""
    parser = argparse.ArgumentParser(
        prog="gielis",
        description="Judge 3D shapes by how they look and evolve better ones.",
        epilog=_EXAMPLES, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"gielis {version('gielis')}")
    parser.add_argument("--traceback", action="store_true",
                        help="show the full Python traceback on errors (for bug reports)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _commands():
        mod.add_parser(sub)
    return parser


def _subparsers(parser: argparse.ArgumentParser) -> dict:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices
    return {}


def unknown_option(parser: argparse.ArgumentParser, argv: list[str]) -> str | None:
    """Name the first option in ``argv`` the chosen subcommand does not have.

    argparse checks required arguments before it reports unknown ones, so a typo such as
    ``gielis shape --presett star`` would otherwise read "one of the arguments --preset
    --params --random is required". Abbreviations of a known option are accepted.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The ``gielis`` parser.
    argv : list of str
        The command line after ``gielis``.

    Returns
    -------
    str or None
        One line naming the option and the closest known one, or None when all are known.
    """
    commands = _subparsers(parser)
    cmd = next((a for a in argv if not a.startswith("-")), None)
    if cmd not in commands:
        return None
    sub = commands[cmd]
    known = [o for a in sub._actions for o in a.option_strings if o.startswith("--")]
    for arg in argv[argv.index(cmd) + 1:]:
        if arg == "--":
            break
        if not arg.startswith("--"):
            continue
        name = arg.split("=", 1)[0]
        if name in known or sum(k.startswith(name) for k in known) == 1:
            continue
        close = difflib.get_close_matches(name, known, n=1)
        hint = f" (did you mean {close[0]}?)" if close else ""
        return (f"gielis {cmd}: error: unknown option {name}{hint}; "
                f"'gielis {cmd} --help' lists the options")
    return None


def _dispatch(args) -> int:
    spec = getattr(args, "dask", None)
    if not spec:
        return int(args.func(args) or 0)
    # gielis.parallel loads the renderer's environment: only when a cluster is asked for
    from gielis.parallel import use_cluster

    if hasattr(args, "workers"):
        # a map goes to the cluster when it has more than one worker
        n = spec.split(":", 1)[1] if spec.startswith("local:") else ""
        args.workers = int(n) if n.isdigit() and int(n) > 1 else max(args.workers or 0, 2)
    try:
        with use_cluster(spec):
            return int(args.func(args) or 0)
    except ValueError as e:
        if "dask cluster" in str(e):
            raise ParameterError(f"--dask: {e}") from e
        raise


def main(argv: list[str] | None = None) -> int:
    """Run the ``gielis`` command; returns the exit status.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``gielis`` (default: ``sys.argv[1:]``).
    """
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    problem = unknown_option(parser, argv)
    if problem:
        print(problem, file=sys.stderr)
        return 2
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return _dispatch(args)
    except OptionError as e:  # the library names its parameter; the user typed a flag
        if args.traceback:
            raise
        print(f"gielis {args.command}: error: --{e.parameter.replace('_', '-')} {e.problem}",
              file=sys.stderr)
        return 2
    except (ParameterError, BusyError) as e:  # a bad argument, or a folder already in use
        if args.traceback:
            raise
        print(f"gielis {args.command}: error: {e}", file=sys.stderr)
        return 2
    except GielisError as e:
        if args.traceback:
            raise
        print(f"gielis {args.command}: error: {e}", file=sys.stderr)
        return 1
    except BrokenPipeError:  # output piped into head & co.: stop quietly
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:
        print(f"gielis {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
