"""evolve: pymoo algorithms over superformula genomes, the run store and the runner.

Laid out like pymoo's core, one abstraction per file: the problem
(:mod:`~gielis.evolve.problem`), objectives (:mod:`~gielis.evolve.objectives`), the
operators (:mod:`~gielis.evolve.sampling`, :mod:`~gielis.evolve.repair`,
:mod:`~gielis.evolve.crossover`, :mod:`~gielis.evolve.mutation`,
:mod:`~gielis.evolve.survival`), the registry of algorithms
(:mod:`~gielis.evolve.algorithms`), the typed configuration holding every default
(:mod:`~gielis.evolve.config`), the evaluation (:mod:`~gielis.evolve.evaluate`), the store
(:mod:`~gielis.evolve.store`), the callbacks (:mod:`~gielis.evolve.callback`), the
invariants every run checks (:mod:`~gielis.evolve.invariants`), lineage
(:mod:`~gielis.evolve.lineage`) and the runner that ties them (:func:`run_evolution`).
"""

from __future__ import annotations

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

import importlib

#: Public name -> its submodule. Loaded on first use (PEP 562): `gielis runs` and `show`
#: read the store (sqlite, json) without importing pymoo.
_EXPORTS = {
    "ALGORITHMS": "algorithms", "build_algorithm": "algorithms",
    "register_algorithm": "algorithms",
    "Callback": "callback", "Checkpoint": "callback", "Progress": "callback",
    "AlgorithmSpec": "algorithms", "ConfigError": "config", "RunConfig": "config",
    "Evaluation": "evaluate", "GenomeEvaluator": "evaluate", "evaluate_genome": "evaluate",
    "genome_key": "evaluate", "mesh_and_score": "evaluate",
    "RunInvariantError": "invariants",
    "Objective": "objectives", "resolve_objectives": "objectives",
    "ShapeProblem": "problem",
    "EvolutionRun": "runner", "RunResult": "runner", "read_run_config": "runner",
    "run_evolution": "runner",
    "RunStore": "store",
}

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f"{__name__}.{_EXPORTS[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
