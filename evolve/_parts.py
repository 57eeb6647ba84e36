"""What the algorithm builders assemble: pymoo's algorithms and operators, and ours.

:mod:`gielis.evolve.algorithms` imports this inside its builders, so that reading the
registry (``gielis evolve --help``) does not load pymoo.
"""

from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.operators.selection.rnd import RandomSelection

from .crossover import CloneParent, rate_crossover
from .mutation import gaussian_mutation
from .repair import QuantizeRepair
from .sampling import SpaceSampling
from .survival import MuPlusLambdaSurvival, ParetoFrontSurvival

__all__ = ["GA", "NSGA2", "PM", "SBX", "CloneParent", "MuPlusLambdaSurvival",
           "ParetoFrontSurvival", "QuantizeRepair", "RandomSelection", "SpaceSampling",
           "gaussian_mutation", "rate_crossover"]
