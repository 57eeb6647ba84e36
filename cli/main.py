"""The ``gielis`` command line: wires shapes, rendering, measures, evolution and galleries.

Each subcommand lives in its own module with ``add_parser(subparsers)`` and
``run(args) -> int``; this file only collects them and turns errors a user can cause into
one line on stderr and a non-zero exit code (2 for bad arguments, 1 for failures).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from importlib.metadata import version

from gielis.shapes.errors import GielisError, ParameterError

__all__ = ["main", "build_parser"]

#: Subcommand modules, in the order ``gielis --help`` lists them.
COMMAND_MODULES = ("gielis.cli.shape", "gielis.cli.render", "gielis.cli.score",
                   "gielis.cli.evolve", "gielis.cli.gallery")


def _commands():
    for name in COMMAND_MODULES:
        if importlib.util.find_spec(name) is not None:
            yield importlib.import_module(name)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="gielis",
        description="Judge 3D shapes by how they look and evolve better ones.",
        epilog="Run 'gielis COMMAND --help' for a command's options and examples.",
    )
    parser.add_argument("--version", action="version", version=f"gielis {version('gielis')}")
    parser.add_argument("--traceback", action="store_true",
                        help="show the full Python traceback on errors (for bug reports)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _commands():
        mod.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except ParameterError as e:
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
