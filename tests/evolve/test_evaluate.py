import os

import pytest

from gielis import space
from gielis.evolve.evaluate import CRASH_REASON, GenomeEvaluator, evaluate_task, genome_key


def crash_on_m1_7(ctx, genome):
    """A worker task that dies like a segfaulting C library would, for one genome."""
    if genome["m1"] == 7:
        os._exit(139)
    return evaluate_task(ctx, genome)


def test_a_genome_that_kills_its_worker_is_infeasible_and_the_rest_are_scored():
    sp = space("0-20")
    genomes = [{**sp.sample(s), "m1": m} for s, m in enumerate([3, 7, 4, 5, 6])]
    with GenomeEvaluator(sp, ("formula_symmetry",), workers=2, resolution=16,
                         task=crash_on_m1_7) as ev:
        out = ev.evaluate(genomes)
    assert [e.valid for e in out] == [True, False, True, True, True]
    assert out[1].reason == f"{CRASH_REASON} (exit code 139)"
    assert all("formula_symmetry" in e.measures for e in out if e.valid)
    assert len({genome_key(g) for g in genomes}) == ev.n_computed == 5


def test_workers_give_the_in_process_numbers():
    sp = space("0-20")
    genomes = [sp.sample(s) for s in range(6)]
    measures = ("view_complexity", "mirror_symmetry", "paper_fitness")
    with GenomeEvaluator(sp, measures, workers=1, resolution=24) as one, \
            GenomeEvaluator(sp, measures, workers=2, resolution=24) as two:
        a, b = one.evaluate(genomes), two.evaluate(genomes)
    assert [e.to_dict() | {"seconds": 0} for e in a] == \
        [e.to_dict() | {"seconds": 0} for e in b]
    assert sum(e.valid for e in a) >= 4


def _corpus(n_per_range: int, seed: int = 7):
    """Random genomes of every range, a fifth of them pushed to the bounds (extreme shapes)."""
    import numpy as np  # only these tests build genome arrays

    for name in ("0-20", "0-40", "0-60", "0-120", "0-240"):
        sp = space(name)
        rng = np.random.default_rng(seed)
        x = sp.sample_array(rng, n_per_range)
        x[::5] = np.where(rng.random(x[::5].shape) < 0.5, sp.lower, sp.upper)
        for row in sp.quantize(x):
            yield sp, sp.to_genome(row)


@pytest.mark.slow
def test_formula_only_evaluation_skips_the_mesh_but_not_its_verdict():
    """Formula measures are scored without a mesh; validity and values are the mesh path's."""
    from gielis.evolve.evaluate import evaluate_genome  # the single-genome entry point

    formula = ("formula_symmetry", "radius_differential")
    checked = invalid = 0
    for sp, g in _corpus(60):
        quick = evaluate_genome(sp, g, formula)
        # adding a mesh measure forces the mesh path: the independent verdict
        full = evaluate_genome(sp, g, formula + ("normal_hist",))
        assert quick.valid == full.valid, (g, quick.reason, full.reason)
        if quick.valid:
            assert {k: quick.measures[k] for k in formula} == \
                {k: full.measures[k] for k in formula}
        else:
            assert quick.reason == full.reason
            invalid += 1
        checked += 1
    assert checked == 300 and invalid > 0  # the corpus reaches invalid shapes too


def test_a_candidate_failing_a_required_output_is_not_drawn_and_one_passing_scores_alike(
        monkeypatch):
    # The gate (a run's require): a shape failing print_ok is infeasible whatever its other
    # values, so they are not scored and no view is drawn; a shape passing it gets exactly
    # the values it gets without the gate.
    import gielis.aesthetics.policy as policy
    from gielis.evolve.evaluate import evaluate_genome

    sp = space("0-60")
    measures = ("view_complexity", "intricacy", "print_checks")
    drawn = []
    real = policy.render_views
    monkeypatch.setattr(policy, "render_views",
                        lambda *a, **k: drawn.append(1) or real(*a, **k))
    seen = {True: 0, False: 0}
    for s in range(40):
        g = sp.sample(s)
        gated = evaluate_genome(sp, g, measures, gate=("print_ok",))
        if not gated.valid:
            continue
        before = len(drawn)
        full = evaluate_genome(sp, g, measures)
        assert len(drawn) == before + 1  # without the gate the views are always drawn
        assert gated.measures["print_ok"] == full.measures["print_ok"]
        passed = full.measures["print_ok"] >= 1
        seen[passed] += 1
        if passed:
            assert gated.measures == pytest.approx(full.measures, nan_ok=True)
        else:
            assert gated.measures["view_complexity"] != gated.measures["view_complexity"]
            assert gated.reasons["view_complexity"] == "not scored: required print_ok is 0"
            assert {k: v for k, v in gated.measures.items() if k in full.measures
                    and k not in ("view_complexity", "intricacy")} == pytest.approx(
                {k: v for k, v in full.measures.items()
                 if k not in ("view_complexity", "intricacy")}, nan_ok=True)
        if min(seen.values()) >= 2:
            break
    assert min(seen.values()) >= 2, seen
    # the gated failures drew nothing: one drawing per full evaluation, one per gated pass
    assert len(drawn) == sum(seen.values()) + seen[True]
