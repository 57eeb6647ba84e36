"""gielis.cli: the ``gielis`` command and ``make demo``, the top floor that wires the rest.

Each subcommand is a module here with ``add_parser(subparsers)`` and ``run(args) -> int``;
:mod:`gielis.cli.main` collects them and maps library errors to one line and an exit code.
"""

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    from gielis import _folder_import_error

    raise _folder_import_error(__name__)

from .main import build_parser, main

__all__ = ["main", "build_parser"]
