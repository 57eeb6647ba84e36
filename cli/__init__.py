"""gielis.cli: the ``gielis`` command and ``make demo``, the top floor that wires the rest.

Each subcommand is a module here with ``add_parser(subparsers)`` and ``run(args) -> int``;
:mod:`gielis.cli.main` collects them and maps library errors to one line and an exit code.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

from .main import build_parser, main

__all__ = ["main", "build_parser"]
