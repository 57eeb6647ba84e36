"""Options several subcommands share."""

from __future__ import annotations

import argparse

__all__ = ["add_dask_option"]


def add_dask_option(p: argparse.ArgumentParser) -> None:
    """Add ``--dask SPEC`` to a subcommand that evaluates in workers.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The subcommand's parser.
    """
    p.add_argument("--dask", metavar="SPEC",
                   help="evaluate on a Dask cluster: local:N starts N worker processes here, "
                   "tcp://HOST:8786 joins a running scheduler (needs: pip install "
                   "'gielis[dask]'); results are the same as with the local pool")
