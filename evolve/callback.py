"""Callbacks: what happens after each generation of a run (checkpoint, progress, yours).

pymoo's shape: ``initialize(run)`` once before the first generation of this call,
``notify(run)`` after each generation. ``run`` is the
:class:`~gielis.evolve.runner.EvolutionRun`: its ``generation``, ``algorithm``, ``store``
and ``report`` (the :class:`~gielis.evolve.runner.GenerationReport` just made). A callback
that raises (``KeyboardInterrupt`` included) stops the run; it resumes from the last
checkpoint written before it.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable

__all__ = ["Callback", "Checkpoint", "Progress"]


class Callback:
    """Base class: override either method; both do nothing here."""

    def initialize(self, run) -> None:
        """Prepare, once, before the first generation this call runs.

        Parameters
        ----------
        run : EvolutionRun
            The run being advanced.
        """

    def notify(self, run) -> None:
        """React to a generation, once its evaluations are stored.

        Parameters
        ----------
        run : EvolutionRun
            The run being advanced; ``run.report`` describes the generation.
        """


class Checkpoint(Callback):
    """Store the whole algorithm state and the generation's summary in the run store.

    The generation's evaluations are in the same transaction, so a run killed at any
    instant resumes from the last whole generation.
    """

    def notify(self, run) -> None:
        """Write the checkpoint of ``run.generation``.

        Parameters
        ----------
        run : EvolutionRun
            The run being advanced.
        """
        run.store.save_checkpoint(run.generation, run.algorithm, run.store.count(),
                                  run.report.summary)


class Progress(Callback):
    """One line per generation: evaluations, distinct children, new ones, rate, best.

    Parameters
    ----------
    say : callable(str), optional
        Receives each line (default: print to stderr).
    """

    def __init__(self, say: Callable[[str], None] | None = None):
        self.say = say or (lambda s: print(s, file=sys.stderr, flush=True))

    def initialize(self, run) -> None:
        """Say that the workers are starting (the first line waits for a generation).

        Parameters
        ----------
        run : EvolutionRun
            The run being advanced.
        """
        if run.algorithm.has_next():
            self.say(f"starting {run.config.workers} evaluation worker(s); the first "
                     f"generation's line follows once its {run.config.pop} shapes are scored")

    def notify(self, run) -> None:
        """Say the line for ``run.report``.

        Parameters
        ----------
        run : EvolutionRun
            The run being advanced.
        """
        r = run.report
        best = "  ".join(f"{k}={v:.4g}" for k, v in r.summary["best"].items())
        hv = f"  hv={r.summary['hv']:.4f}" if r.summary["hv"] is not None else ""
        rate = r.computed / r.seconds if r.seconds > 0 else math.inf
        self.say(f"gen {r.generation:>3}/{run.config.generations}  evals {r.evals:>4} "
                 f"(distinct {r.distinct:>4}, new {r.computed:>4}, {rate:5.1f}/s)  "
                 f"invalid {r.invalid:>3}  best {best or '-'}{hv}")
