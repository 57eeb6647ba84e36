"""Options several subcommands share."""

from __future__ import annotations

import argparse

__all__ = ["add_dask_option", "flag_for"]


def flag_for(name: str, resume: bool = False) -> str:
    """Return the flag that sets the library's option ``name`` (``crossover_rate``).

    Library errors name their parameter (``gielis.evolve.ConfigError.parameter``); this is
    the one place that turns it into what the user typed.

    Parameters
    ----------
    name : str
        The parameter, as the library names it.
    resume : bool
        Whether the command was resuming a run (``run_dir`` is then ``--resume``).

    Examples
    --------
    >>> flag_for("assist_std"), flag_for("run_dir", resume=True)
    ('--assist-std', '--resume')
    """
    if name == "run_dir":
        return "--resume" if resume else "--run"
    return "--" + name.replace("_", "-")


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
