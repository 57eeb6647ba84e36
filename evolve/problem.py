"""The pymoo problem: a parameter space and named objectives, evaluated by the runner.

The problem only describes the search (bounds, number of objectives, one constraint);
evaluation happens outside it in :class:`evolve.evaluate.GenomeEvaluator`, so pickling
the problem (checkpoints, pymoo internals) never drags renderers, pools or meshes along.
"""

from __future__ import annotations

import math

import numpy as np
from pymoo.core.problem import Problem

__all__ = ["ShapeProblem", "objective_matrix", "INFEASIBLE_F"]

#: Objective value given to infeasible candidates; pymoo ranks them by violation first.
INFEASIBLE_F = 1e30


class ShapeProblem(Problem):
    """Minimize the objectives over a :class:`gielis.ParameterSpace`.

    One inequality constraint ``G <= 0``: 1 for a genome that cannot be meshed or whose
    objectives are not all finite (the reason is kept in the run store), 0 otherwise.
    """

    def __init__(self, space, objectives):
        self.space = space
        self.objectives = tuple(objectives)
        super().__init__(n_var=len(space), n_obj=len(self.objectives), n_ieq_constr=1,
                         xl=space.lower, xu=space.upper)

    def _evaluate(self, x, out, *args, **kwargs):
        raise RuntimeError("ShapeProblem is evaluated by evolve.runner, not by pymoo")


def objective_matrix(objectives, evaluations, required: tuple[str, ...] = ()
                     ) -> tuple[np.ndarray, np.ndarray, list]:
    """F (n, n_obj), G (n, 1) and per-row reasons for infeasibility (None if feasible).

    A row is infeasible when its genome could not be scored, an objective is undefined, or
    one of the ``required`` measure outputs is below 1 (fails: ``print_ok`` 0, say).
    """
    n, k = len(evaluations), len(objectives)
    F = np.full((n, k), INFEASIBLE_F)
    G = np.ones((n, 1))
    why: list[str | None] = []
    for i, ev in enumerate(evaluations):
        if not ev.valid:
            why.append(ev.reason)
            continue
        # the required outputs first: a shape failing one is not scored further (the gate)
        failed = [r for r in required if not ev.measures.get(r, math.nan) >= 1]
        if failed:
            v = ev.measures.get(failed[0], math.nan)
            why.append(f"required {failed[0]} is {v:g}: "
                       f"{ev.reasons.get(failed[0], 'the candidate fails it')}")
            continue
        f = [o.to_minimize(o.value(ev.measures)) for o in objectives]
        bad = [o.name for o, v in zip(objectives, f, strict=True) if not math.isfinite(v)]
        if bad:
            why.append(f"{bad[0]} is undefined: {ev.reasons.get(bad[0], 'NaN')}")
            continue
        F[i] = f
        G[i] = 0.0
        why.append(None)
    return F, G, why
