"""Lineage: which parents each child was bred from, recorded as pymoo makes children.

pymoo's mating (selection, crossover, mutation) returns bare offspring. :func:`record_lineage`
wraps an algorithm's crossover in :class:`RecordParents`, which gives each child a
``parents`` attribute (the parents' decision vectors) before mutation changes it; the
runner turns those into genome keys with :func:`parent_keys` and stores them beside the
child's evaluation. The initial population has no parents.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.crossover import Crossover

from gielis.shapes import genome_key

__all__ = ["RecordParents", "record_lineage", "parent_keys"]


class RecordParents(Crossover):
    """A crossover that runs another and notes each child's parents on it.

    Parameters
    ----------
    inner : pymoo.core.crossover.Crossover
        The crossover that makes the children (its repair and variable type still apply).
    """

    def __init__(self, inner: Crossover):
        super().__init__(inner.n_parents, inner.n_offsprings)
        self.inner = inner

    def do(self, problem, pop, parents=None, *args, random_state=None, **kwargs):
        """Make children with the inner crossover and note their parents.

        Child ``j`` of ``m`` matings gets the parents of mating ``j % m``: pymoo lays the
        children out offspring-major.
        """
        matings = [pop[m] for m in parents] if parents is not None else pop
        off = self.inner(problem, pop, parents, *args, random_state=random_state, **kwargs)
        n = len(matings)
        for j, child in enumerate(off):
            child.set("parents", [np.array(p.X, dtype=float) for p in matings[j % n]])
        return off


def record_lineage(algorithm):
    """Wrap ``algorithm``'s crossover in :class:`RecordParents` (once); return it.

    Parameters
    ----------
    algorithm : pymoo.core.algorithm.Algorithm
        A genetic algorithm with a ``mating`` (NSGA-II, GA); others are left as they are.
    """
    mating = getattr(algorithm, "mating", None)
    if mating is not None and not isinstance(mating.crossover, RecordParents):
        mating.crossover = RecordParents(mating.crossover)
    return algorithm


def parent_keys(pop, space) -> list[list[str] | None]:
    """Return each individual's parents as genome keys (None where it has none).

    Parameters
    ----------
    pop : pymoo.core.population.Population
        What ``algorithm.ask()`` returned.
    space : gielis.shapes.ParameterSpace
        Turns decision vectors into genomes.
    """
    out = []
    for ind in pop:
        ps = ind.get("parents")
        out.append(None if ps is None else
                   list(dict.fromkeys(genome_key(space.to_genome(x)) for x in ps)))
    return out
