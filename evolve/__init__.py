"""evolve: pymoo problems and algorithms over superformula genomes, and the run store.

Read like pymoo: the problem (:mod:`evolve.problem`), the algorithms
(:mod:`evolve.algorithms`), the evaluation (:mod:`evolve.evaluate`), the store
(:mod:`evolve.store`) and the runner that ties them (:func:`run_evolution`).
"""

from .algorithms import ALGORITHM_DEFAULTS, ALGORITHMS, build_algorithm, register_algorithm
from .config import RunConfig
from .evaluate import Evaluation, Evaluator, evaluate_genome, genome_key
from .objectives import DEFAULT_OBJECTIVES, Objective, resolve_objectives
from .problem import ShapeProblem
from .runner import RunResult, run_evolution
from .store import RunStore

__all__ = ["ALGORITHMS", "ALGORITHM_DEFAULTS", "build_algorithm", "register_algorithm",
           "RunConfig", "Evaluation", "Evaluator", "evaluate_genome", "genome_key",
           "DEFAULT_OBJECTIVES", "Objective", "resolve_objectives", "ShapeProblem",
           "RunResult", "run_evolution", "RunStore"]
