import numpy as np
import pytest
from gielis.evolve.algorithms import ALGORITHM_DEFAULTS, build_algorithm
from gielis.evolve.operators import QuantizeRepair, RateUniformCrossover
from pymoo.core.problem import Problem

from gielis import ParameterError, space


@pytest.mark.parametrize("cr,mr", [(0.5, 0.01), (0.9, 0.1)])
def test_paper_moea_uses_the_rates_asked_for(cr, mr):
    alg = build_algorithm("paper-moea", space("0-60"),
                          {"pop": 100, "crossover_rate": cr, "mutation_rate": mr})
    assert alg.mating.crossover.rate == cr
    assert alg.mating.mutation.prob_var.value == mr
    # and the crossover really swaps that share of genes
    rng = np.random.default_rng(0)
    X = np.stack([np.zeros((5000, 8)), np.ones((5000, 8))])
    prob = Problem(n_var=8, xl=0, xu=1)
    off = RateUniformCrossover(cr)._do(prob, X, random_state=rng)
    assert off[0].mean() == pytest.approx(cr, abs=0.01)


def test_paper_defaults_follow_the_papers():
    assert ALGORITHM_DEFAULTS["ep"]["pop"] == 100 and ALGORITHM_DEFAULTS["ep"]["generations"] == 10
    assert ALGORITHM_DEFAULTS["paper-moea"]["generations"] == 200
    assert ALGORITHM_DEFAULTS["paper-moea"]["objectives"] == ("formula_symmetry",
                                                             "radius_differential")
    ep = build_algorithm("ep", space("0-20"), {"pop": 100})
    assert ep.pop_size == 1 and ep.n_offsprings == 100


def test_repair_keeps_children_on_the_papers_grid():
    sp = space("0-20")
    X = np.random.default_rng(1).uniform(-5, 25, (50, 8))
    R = QuantizeRepair(sp)._do(None, X)
    assert np.all(R >= sp.lower) and np.all(R <= sp.upper)
    assert np.all(R[:, [0, 4]] == np.round(R[:, [0, 4]]))


def test_unknown_algorithm():
    with pytest.raises(ParameterError, match="unknown algorithm 'foo'"):
        build_algorithm("foo", space("0-20"), {})
