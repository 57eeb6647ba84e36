"""Seeded property tests: each algorithm beats random sampling of as many evaluations.

On each algorithm's default objective(s), computed from the formula (no rendering) at a
low resolution: over a few seeds, the median best fitness (EP) or the median hypervolume
(NSGA-II, paper-moea; both on paper 000's symmetry and radius differential) of the run's
stored evaluations beats that of the same number of uniformly random genomes.
"""

import numpy as np
import pytest
from pymoo.indicators.hv import HV

from gielis import space
from gielis.evolve import RunConfig, RunStore, run_evolution
from gielis.evolve.algorithms import ALGORITHMS
from gielis.evolve.config import PAPER_MOEA_OBJECTIVES
from gielis.evolve.evaluate import evaluate_genome
from gielis.evolve.objectives import resolve_objectives
from gielis.evolve.problem import objective_matrix
from gielis.evolve.store import STORE_NAME

SEEDS = (1, 2, 3, 4, 5)
POP, GENERATIONS = 20, 8
#: nsga2's default objectives need renders; it is judged on paper-moea's formula pair.
OBJECTIVES = {"nsga2": PAPER_MOEA_OBJECTIVES, "ep": ALGORITHMS["ep"].objectives,
              "paper-moea": ALGORITHMS["paper-moea"].objectives}


def _random_F(objs, seed, n):
    sp = space("0-60")
    X = sp.sample_array(np.random.default_rng(10_000 + seed), n)
    measures = tuple(dict.fromkeys(o.measure for o in objs))
    evals = [evaluate_genome(sp, sp.to_genome(x), measures, resolution=24) for x in X]
    F, G, _ = objective_matrix(objs, evals)
    return F[G[:, 0] <= 0]


def _run_F(tmp_path, algorithm, objectives, seed):
    # the search itself against chance: no print constraint (nsga2 requires print_ok by
    # default, which would compare feasible shares instead)
    cfg = RunConfig(algorithm=algorithm, objectives=objectives, pop=POP,
                    generations=GENERATIONS, seed=seed, workers=1, resolution=24, require=())
    run_evolution(cfg, tmp_path / f"{algorithm}-{seed}", export=False, progress=lambda s: None)
    with RunStore(tmp_path / f"{algorithm}-{seed}" / STORE_NAME) as st:
        rows = st.evaluations()
    assert len(rows) == POP * (GENERATIONS + 1)
    return np.array([r["objectives"] for r in rows if r["objectives"] is not None])


def _hv_pair(a, b):
    """Hypervolumes of two sets of (minimized) points, normalized together.

    The radius differential spans many decades; its log keeps dominance and stops one
    extreme point from setting the whole scale.
    """
    def t(F):
        F = F.copy()
        F[:, 1] = -np.log10(-F[:, 1])
        return F
    a, b = t(a), t(b)
    both = np.vstack([a, b])
    lo, hi = both.min(axis=0), both.max(axis=0)
    hv = HV(ref_point=np.full(2, 1.1))
    return hv((a - lo) / (hi - lo)), hv((b - lo) / (hi - lo))


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", sorted(OBJECTIVES))
def test_beats_random_sampling_of_as_many_evaluations(tmp_path, algorithm):
    objs = resolve_objectives(OBJECTIVES[algorithm])
    ours, chance = [], []
    for seed in SEEDS:
        F = _run_F(tmp_path, algorithm, OBJECTIVES[algorithm], seed)
        R = _random_F(objs, seed, POP * (GENERATIONS + 1))
        if len(objs) == 1:
            ours.append(F[:, 0].min())
            chance.append(R[:, 0].min())
        else:
            a, b = _hv_pair(F, R)
            ours.append(-a)
            chance.append(-b)
    # minimized: lower is better
    assert np.median(ours) < np.median(chance), (algorithm, ours, chance)
