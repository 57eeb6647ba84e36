"""The literal readings of paper 000's crossover and mutation sentences: rates read as 1 - rate."""

from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem

from gielis.evolve.crossover import rate_crossover
from gielis.evolve.mutation import gaussian_mutation


def _problem(n_var=8):
    return Problem(n_var=n_var, n_obj=1, xl=np.zeros(n_var), xu=np.full(n_var, 100.0))


def test_literal_crossover_swaps_a_gene_with_probability_one_minus_the_rate():
    rng = np.random.default_rng(0)
    a, b = np.zeros((1, 4000, 8)), np.ones((1, 4000, 8))
    X = np.concatenate([a, b])
    for rate in (0.5, 0.9):
        lit = rate_crossover("literal", rate)._do(_problem(), X, random_state=rng)
        gene = rate_crossover("gene", rate)._do(_problem(), X, random_state=rng)
        # first child: a gene from parent b is a swapped gene
        assert abs(lit[0].mean() - (1 - rate)) < 0.01
        assert abs(gene[0].mean() - rate) < 0.01


def test_literal_mutation_multiplies_genes_with_probability_one_minus_the_rate():
    rng = np.random.default_rng(1)
    X = np.full((4000, 8), 50.0)
    for rate in (0.01, 0.1):
        out = gaussian_mutation("literal", 0.1, rate)._do(_problem(), X, random_state=rng)
        changed = out != 50.0
        assert abs(changed.mean() - (1 - rate)) < 0.01
        # multiplied by N(1, 0.1^2): steps proportional to the value
        assert abs(np.std(out[changed] / 50.0) - 0.1) < 0.01
        usual = gaussian_mutation("multiplicative", 0.1, rate)._do(_problem(), X,
                                                                   random_state=rng)
        assert abs((usual != 50.0).mean() - rate) < 0.01
