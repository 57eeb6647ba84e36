"""What must hold of every run, checked as it runs (cheaply) and again in the tests.

- Every individual the algorithm holds carries the objectives its genome was stored with:
  a child that was changed after evaluation (a parent mutated in place, a stale
  checkpoint) shows here as a genome whose objectives are not its own.
- A few stored genomes, evaluated again from scratch at the end of a run, score the
  objectives stored for them.

A failed check is a bug in gielis, not in the user's input: it raises
:class:`RunInvariantError` with the genome and both values.
"""

from __future__ import annotations

import math

import numpy as np

from gielis.shapes.spaces import genome_key

from .evaluate import CRASH_REASON, evaluate_genome
from .problem import objective_matrix

__all__ = ["RunInvariantError", "check_population", "rescore_sample", "same_objectives"]

#: Relative tolerance of a re-scored objective: the same computation on the same machine
#: agrees to the last bits; this only absorbs a different summation order in BLAS.
RESCORE_RTOL = 1e-9


class RunInvariantError(RuntimeError):
    """A run broke one of its invariants (see the module docstring)."""


def same_objectives(a, b, rtol: float = 0.0) -> bool:
    """Whether two objective vectors agree (None, infeasible, equals only None).

    Parameters
    ----------
    a, b : sequence of float or None
        Objective vectors.
    rtol : float
        Relative tolerance; 0 asks for equality.
    """
    if a is None or b is None:
        return a is None and b is None
    return len(a) == len(b) and all(
        math.isclose(x, y, rel_tol=rtol, abs_tol=0.0) or (x == y) for x, y in zip(a, b,
                                                                                   strict=True))


def check_population(population, space, scored: dict[str, list[float] | None],
                     generation: int) -> None:
    """Each individual's objectives are those stored for its genome.

    Parameters
    ----------
    population : pymoo Population
        What the algorithm keeps (its ``pop``).
    space : gielis.ParameterSpace
        To turn each ``X`` into a genome.
    scored : dict
        Genome key -> stored objective vector (minimized; None when infeasible).
    generation : int
        For the message.

    Raises
    ------
    RunInvariantError
        When an individual's genome was never stored or holds other objectives.
    """
    for ind in population:
        key = genome_key(space.to_genome(ind.get("X")))
        if key not in scored:
            raise RunInvariantError(f"generation {generation}: the algorithm holds genome "
                                    f"{key}, which was never evaluated")
        feasible = float(np.ravel(ind.get("CV"))[0]) <= 0
        have = [float(v) for v in ind.get("F")] if feasible else None
        if not same_objectives(have, scored[key]):
            raise RunInvariantError(f"generation {generation}: genome {key} holds objectives "
                                    f"{have}, but it was stored with {scored[key]}")


def rescore_sample(rows: list[dict], space, objectives, measures, config, *,
                   n: int = 3, always: tuple[str, ...] = (),
                   options: dict | None = None) -> int:
    """Evaluate a few stored genomes again and compare with their stored objectives.

    Parameters
    ----------
    rows : list of dict
        The store's computed rows (``key``, ``genome``, ``objectives``, ``reason``); those
        whose evaluation killed its worker are left out.
    space : gielis.ParameterSpace
        The run's space.
    objectives : sequence of Objective
        The run's objectives.
    measures : tuple of str
        The measures the run computes.
    config : RunConfig
        For the resolution, picture size and views.
    n : int
        How many rows to draw (seeded by ``config.seed``), besides ``always``.
    always : tuple of str
        Genome keys to check in any case (the reported best).
    options : dict, optional
        The measures' keyword options, as the run evaluates them.

    Returns
    -------
    int
        How many genomes were evaluated again.

    Raises
    ------
    RunInvariantError
        When a fresh evaluation does not give the stored objectives.
    """
    # A genome that killed its worker is not evaluated again here, in the run's own process.
    by_key = {r["key"]: r for r in rows if r["reason"] != CRASH_REASON}
    keys = [k for k in always if k in by_key]
    pool = sorted(set(by_key) - set(keys))
    rng = np.random.default_rng(config.seed)
    keys += [pool[i] for i in rng.choice(len(pool), min(n, len(pool)), replace=False)]
    for k in keys:
        row = by_key[k]
        ev = evaluate_genome(space, row["genome"], tuple(measures), config.resolution,
                             config.render_size, config.views, options=options,
                             gate=tuple(config.require))
        F, G, _ = objective_matrix(objectives, [ev], config.require)
        fresh = None if G[0, 0] > 0 else [float(v) for v in F[0]]
        if not same_objectives(fresh, row["objectives"], RESCORE_RTOL):
            raise RunInvariantError(f"genome {k} was stored with objectives "
                                    f"{row['objectives']}, but evaluated again it scores "
                                    f"{fresh}")
    return len(keys)
