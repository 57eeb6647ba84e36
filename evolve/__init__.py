"""evolve: pymoo problems and algorithms over superformula genomes, and the run store.

Read like pymoo: the problem (:mod:`evolve.problem`), the algorithms
(:mod:`evolve.algorithms`), the evaluation (:mod:`evolve.evaluate`), the store
(:mod:`evolve.store`) and the runner that ties them (:func:`run_evolution`).
"""

from __future__ import annotations

import importlib

#: Public name -> its submodule. Loaded on first use (PEP 562): `gielis runs` and `show`
#: read the store (sqlite, json) without importing pymoo.
_EXPORTS = {
    "ALGORITHM_DEFAULTS": "algorithms", "ALGORITHMS": "algorithms",
    "build_algorithm": "algorithms", "register_algorithm": "algorithms",
    "RunConfig": "config",
    "Evaluation": "evaluate", "Evaluator": "evaluate", "evaluate_genome": "evaluate",
    "genome_key": "evaluate",
    "DEFAULT_OBJECTIVES": "objectives", "Objective": "objectives",
    "resolve_objectives": "objectives",
    "ShapeProblem": "problem", "RunResult": "runner", "run_evolution": "runner",
    "RunStore": "store",
}

__all__ = ["ALGORITHMS", "ALGORITHM_DEFAULTS", "build_algorithm", "register_algorithm",
           "RunConfig", "Evaluation", "Evaluator", "evaluate_genome", "genome_key",
           "DEFAULT_OBJECTIVES", "Objective", "resolve_objectives", "ShapeProblem",
           "RunResult", "run_evolution", "RunStore"]


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f"{__name__}.{_EXPORTS[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
