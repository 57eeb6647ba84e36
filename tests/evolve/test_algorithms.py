import numpy as np
import pytest
from pymoo.core.individual import Individual
from pymoo.core.population import Population
from pymoo.core.problem import Problem

from gielis import space
from gielis.evolve.algorithms import build_algorithm
from gielis.evolve.config import EP_OBJECTIVE, ConfigError, RunConfig
from gielis.evolve.crossover import GeneRateUniformCrossover, PairRateUniformCrossover
from gielis.evolve.mutation import (
    AdditiveGaussianMutation,
    MultiplicativeGaussianMutation,
    gaussian_mutation,
)
from gielis.evolve.repair import QuantizeRepair


def _cross(op, n=4000, n_var=8, seed=0):
    """Offspring of n pairs (all-zero parent, all-one parent), as an (2n, n_var) array."""
    pop = Population.new("X", np.vstack([np.zeros((n, n_var)), np.ones((n, n_var))]))
    parents = np.column_stack([np.arange(n), np.arange(n, 2 * n)])
    off = op.do(Problem(n_var=n_var, xl=0, xu=1), pop, parents,
                random_state=np.random.default_rng(seed))
    return off.get("X")


def _mixed_children(X):
    """Share of children that hold genes of both parents."""
    return float(np.mean((X.min(axis=1) == 0) & (X.max(axis=1) == 1)))


def _minority_genes(X):
    """How the children split: share of children with k = 0..4 genes from the parent they
    hold fewer genes of (the same for a pair's two children, whichever parent it is)."""
    k = X.sum(axis=1)
    return np.bincount(np.minimum(k, X.shape[1] - k).astype(int), minlength=5) / len(X)


@pytest.mark.parametrize("cr,mr", [(0.5, 0.01), (0.9, 0.1)])
def test_paper_moea_uses_the_rates_asked_for(cr, mr):
    alg = build_algorithm(space("0-60"), RunConfig(algorithm="paper-moea", pop=100,
                                                   crossover_rate=cr, mutation_rate=mr))
    assert alg.mating.crossover.rate == cr
    assert alg.mating.mutation.prob_var.value == mr
    assert isinstance(alg.mating.mutation, AdditiveGaussianMutation)  # the default reading
    assert isinstance(alg.mating.crossover, PairRateUniformCrossover)  # the default reading


def test_gene_reading_swaps_that_share_of_genes_and_cannot_tell_r_from_1_minus_r():
    for r in (0.1, 0.5, 0.9):
        X = _cross(GeneRateUniformCrossover(r))
        # the first child of each pair starts as the zero parent: a gene is 1 iff swapped
        assert X[:4000].mean() == pytest.approx(r, abs=0.01)
    # ... and a rate r and 1 - r give the same offspring (as a set of children)
    lo = _cross(GeneRateUniformCrossover(0.1), n=20000)
    hi = _cross(GeneRateUniformCrossover(0.9), n=20000, seed=1)
    assert np.abs(_minority_genes(lo) - _minority_genes(hi)).max() < 0.015


def test_pair_reading_crosses_that_share_of_pairs_so_50_and_90_percent_differ():
    shares = {}
    for r in (0.5, 0.9):
        X = _cross(PairRateUniformCrossover(r))
        # an uncrossed pair gives the parents back; a crossed one (8 genes, each swapped
        # with probability 1/2) mixes both parents unless all 8 coins land alike
        shares[r] = _mixed_children(X)
        assert shares[r] == pytest.approx(r * (1 - 2 * 0.5 ** 8), abs=0.02)
    assert shares[0.9] - shares[0.5] > 0.3
    lo, hi = _cross(PairRateUniformCrossover(0.1)), _cross(PairRateUniformCrossover(0.9))
    assert np.abs(_minority_genes(lo) - _minority_genes(hi)).max() > 0.5


def test_multiplicative_mutation_scales_genes_and_keeps_zero_at_zero():
    prob = Problem(n_var=4, xl=0, xu=100)
    X = np.tile([0.0, 1.0, 40.0, 50.0], (20000, 1))
    Xp = MultiplicativeGaussianMutation(sigma=0.1, prob_var=1.0)._do(
        prob, X, random_state=np.random.default_rng(0))
    assert np.all(Xp[:, 0] == 0)  # a product cannot leave 0
    for j, x in ((1, 1.0), (2, 40.0), (3, 50.0)):
        assert Xp[:, j].std() == pytest.approx(0.1 * x, rel=0.05)  # steps scale with value
        assert Xp[:, j].mean() == pytest.approx(x, rel=0.01)
    add = gaussian_mutation("additive", 0.1, 1.0)._do(prob, X,
                                                      random_state=np.random.default_rng(0))
    assert add[:, 2].std() == pytest.approx(add[:, 3].std(), rel=0.1)  # additive: same step
    rate = MultiplicativeGaussianMutation(0.1, prob_var=0.1)._do(
        prob, X, random_state=np.random.default_rng(1))
    assert np.mean(rate[:, 1:] != X[:, 1:]) == pytest.approx(0.1, abs=0.01)


def test_defaults_are_registered_with_the_algorithm_and_follow_the_papers():
    ep = RunConfig(algorithm="ep")
    assert (ep.pop, ep.generations, ep.objectives) == (100, 10, (EP_OBJECTIVE,))
    moea = RunConfig(algorithm="paper-moea")
    assert moea.generations == 200
    assert moea.objectives == ("formula_symmetry", "radius_differential")
    assert RunConfig().pop == 40 and RunConfig(pop=7, algorithm="ep").pop == 7
    alg = build_algorithm(space("0-20"), ep)
    assert alg.pop_size == 1 and alg.n_offsprings == 100


def test_repair_keeps_children_on_the_papers_grid():
    sp = space("0-20")
    X = np.random.default_rng(1).uniform(-5, 25, (50, 8))
    R = QuantizeRepair(sp)._do(None, X)
    assert np.all(R >= sp.lower) and np.all(R <= sp.upper)
    assert np.all(R[:, [0, 4]] == np.round(R[:, [0, 4]]))


@pytest.mark.parametrize("kw,parameter,needle", [
    ({"algorithm": "foo"}, "algorithm", "'foo' is unknown"),
    ({"pop": 3}, "pop", "3 is too small for nsga2 (needs >= 4)"),
    ({"algorithm": "paper-moea", "crossover_rate": 1.5}, "crossover_rate",
     "1.5 is out of range [0, 1]"),
    ({"algorithm": "ep", "mutation_reading": "times"}, "mutation_reading",
     "'times' is unknown"),
    ({"generations": -1}, "generations", "-1 is out of range"),
])
def test_bad_options_are_named_in_the_librarys_terms(kw, parameter, needle):
    with pytest.raises(ConfigError) as e:
        RunConfig(**kw)
    assert e.value.parameter == parameter and needle in str(e.value)
    assert "--" not in str(e.value)


def test_ep_children_are_new_individuals():
    """The EP aliasing bug, at the operator level: mutating children leaves the parent."""
    alg = build_algorithm(space("0-20"), RunConfig(algorithm="ep", pop=10))
    parent = Individual(X=np.full(8, 5.0))
    pop = Population.create(parent)
    off = alg.mating.do(alg.problem if alg.problem else Problem(n_var=8, xl=0, xu=20), pop,
                        10, algorithm=alg, random_state=np.random.default_rng(0))
    assert all(o is not parent for o in off)
    assert np.all(parent.X == 5.0)
    assert len({tuple(o.X) for o in off}) == 10


@pytest.mark.parametrize("reading", ["additive", "multiplicative"])
def test_mutation_at_the_bounds_repeats_from_its_seed(reading):
    """pymoo's GaussianMutation redraws out-of-bounds genes unseeded; ours does not."""
    prob = Problem(n_var=3, xl=0, xu=10)
    X = np.tile([0.1, 9.9, 5.0], (500, 1))
    op = gaussian_mutation(reading, 0.5, 1.0)
    a = op._do(prob, X, random_state=np.random.default_rng(3))
    b = op._do(prob, X, random_state=np.random.default_rng(3))
    assert np.array_equal(a, b)
    assert np.all((a >= 0) & (a <= 10))


def test_an_algorithm_refuses_the_operator_options_it_does_not_read():
    with pytest.raises(ConfigError) as e:
        RunConfig(algorithm="nsga2", crossover_rate=0.9)
    assert e.value.parameter == "crossover_rate" and "not used by nsga2" in e.value.problem
    with pytest.raises(ConfigError, match="reads only mutation_reading, sigma"):
        RunConfig(algorithm="ep", mutation_rate=0.01)
    cfg = RunConfig(algorithm="paper-moea", crossover_rate=0.9)
    assert (cfg.crossover_rate, cfg.mutation_rate) == (0.9, 0.1)   # given, and its default
    assert RunConfig().crossover_rate is None                        # nsga2 has none


def test_a_stored_config_with_options_that_had_no_effect_still_reads():
    # configs written before the refusal hold every option whatever the algorithm read
    old = {"algorithm": "nsga2", "pop": 8, "crossover_rate": 0.9, "mutation_rate": 0.1,
           "sigma": 0.1, "crossover_reading": "pair", "mutation_reading": "additive"}
    cfg = RunConfig.from_dict(old)
    assert cfg.pop == 8 and cfg.crossover_rate is None
    assert RunConfig.from_dict(cfg.to_dict()).identity() == cfg.identity()
    ep = RunConfig.from_dict({**old, "algorithm": "ep", "sigma": 0.2})
    assert ep.sigma == 0.2 and ep.crossover_rate is None
