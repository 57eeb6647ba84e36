import json

import numpy as np
import pytest
from gielis.evolve import RunStore, run_evolution
from gielis.evolve.evaluate import evaluate_genome
from gielis.evolve.store import STORE_NAME

from gielis import space


def _dominates(a, b):
    return np.all(a <= b) and np.any(a < b)


def test_same_seed_same_run(tmp_path, quick_config, table):
    a = run_evolution(quick_config(), tmp_path / "a", export=False, progress=lambda s: None)
    b = run_evolution(quick_config(), tmp_path / "b", export=False, progress=lambda s: None)
    assert table(tmp_path / "a") == table(tmp_path / "b")
    assert a.front == b.front
    c = run_evolution(quick_config(seed=6), tmp_path / "c", export=False,
                      progress=lambda s: None)
    assert table(tmp_path / "c") != table(tmp_path / "a")
    assert c.generations == 4


def test_stopped_and_resumed_equals_uninterrupted(tmp_path, quick_config, table):
    full = run_evolution(quick_config(), tmp_path / "full", export=False,
                         progress=lambda s: None)
    part = tmp_path / "part"
    run_evolution(quick_config(), part, export=False, stop_after=2, progress=lambda s: None)
    with RunStore(part / STORE_NAME) as st:
        assert st.last_checkpoint()[0] == 1  # generations 0 and 1
    res = run_evolution(None, part, resume=True, export=False, progress=lambda s: None)
    assert table(part) == table(tmp_path / "full")
    assert res.front == full.front


def test_store_holds_every_evaluation(tmp_path, quick_config, table):
    cfg = quick_config(pop=10, generations=3)
    res = run_evolution(cfg, tmp_path / "r", export=False, progress=lambda s: None)
    rows = table(tmp_path / "r")
    assert [g for g, *_ in rows].count(0) == 10
    assert len(rows) == res.n_evals == 40  # the initial population and 3 rounds
    with RunStore(tmp_path / "r" / STORE_NAME) as st:
        ev = st.evaluations()
    for r in ev:
        assert set(r["genome"]) == {"m1", "n11", "n12", "n13", "m2", "n21", "n22", "n23"}
        if r["objectives"] is not None:
            assert set(r["measures"]) >= {"formula_symmetry", "radius_differential"}
        else:
            assert r["reason"]
    # identical genomes are computed once: computed rows have distinct keys
    computed = [r["key"] for r in ev if not r["reused"]]
    assert len(computed) == len(set(computed)) == res.n_computed
    cfg_json = json.loads((tmp_path / "r" / "config.json").read_text())
    assert cfg_json["config"]["seed"] == 5 and "pymoo" in cfg_json["versions"]


def test_invalid_genomes_are_counted_not_fatal(tmp_path, quick_config):
    # 0-240 with n1 down to 0.1 holds many genomes whose radii overflow
    res = run_evolution(quick_config(range="0-240", pop=40, generations=2, seed=1),
                        tmp_path / "r",
                        export=False, progress=lambda s: None)
    assert res.n_invalid > 0
    with RunStore(tmp_path / "r" / STORE_NAME) as st:
        bad = [r for r in st.evaluations() if r["objectives"] is None]
    assert len(bad) == res.n_invalid
    assert all(r["reason"] for r in bad)
    assert res.front  # the run still ends with feasible shapes


def test_final_front_is_non_dominated(tmp_path, quick_config):
    res = run_evolution(quick_config(pop=16, generations=5), tmp_path / "r", export=False,
                        progress=lambda s: None)
    from gielis.evolve import resolve_objectives

    objs = resolve_objectives(quick_config().objectives)
    F = np.array([[o.to_minimize(m["objectives"][o.name]) for o in objs] for m in res.front])
    assert len(F) >= 1
    for i in range(len(F)):
        for j in range(len(F)):
            assert not _dominates(F[i], F[j])


def test_ep_never_loses_its_best(tmp_path, quick_config):
    cfg = quick_config(algorithm="ep", objectives=("paper_fitness",), pop=20, generations=5)
    res = run_evolution(cfg, tmp_path / "r", export=False, progress=lambda s: None)
    with RunStore(tmp_path / "r" / STORE_NAME) as st:
        bests = [s["best"]["paper_fitness"] for s in st.summaries()]
        rows = st.evaluations()
    assert bests == sorted(bests)  # monotone: (1 + lambda) is elitist
    best_ever = max(-r["objectives"][0] for r in rows if r["objectives"] is not None)
    assert len(res.front) == 1
    assert res.front[0]["objectives"]["paper_fitness"] == pytest.approx(best_ever)
    # generation 0 samples lambda genomes; then `generations` rounds of lambda children
    assert [sum(1 for r in rows if r["generation"] == g) for g in range(6)] == [20] * 6
    assert res.generations == 5


def test_ep_breeds_distinct_children_and_reports_a_true_best(tmp_path, quick_config):
    """Each EP child is the parent mutated independently, and the reported best genome,
    evaluated again from scratch, scores the reported objective (not a stale one)."""
    cfg = quick_config(algorithm="ep", objectives=("paper_fitness",), pop=20, generations=4,
                       seed=1)
    res = run_evolution(cfg, tmp_path / "r", export=False, progress=lambda s: None)
    with RunStore(tmp_path / "r" / STORE_NAME) as st:
        rows = st.evaluations()
        sums = st.summaries()
    for g in range(5):
        keys = [r["key"] for r in rows if r["generation"] == g]
        assert len(set(keys)) >= 18, f"generation {g}: only {len(set(keys))} distinct children"
    assert [s["distinct"] for s in sums] == [
        len({r["key"] for r in rows if r["generation"] == g}) for g in range(5)]
    best = res.front[0]
    fresh = evaluate_genome(space("0-60"), best["genome"], ("paper_fitness",), resolution=24)
    assert fresh.measures["paper_fitness"] == pytest.approx(best["objectives"]["paper_fitness"])
    # the parent of each later generation is the best stored so far
    stored = {r["key"]: -r["objectives"][0] for r in rows if r["objectives"] is not None}
    assert best["objectives"]["paper_fitness"] == pytest.approx(max(stored.values()))


def test_image_objectives_with_two_workers(tmp_path, quick_config, table):
    cfg = quick_config(objectives=("view_complexity", "mirror_symmetry"), pop=8,
                       generations=2, workers=2, resolution=32)
    res = run_evolution(cfg, tmp_path / "r", progress=lambda s: None)
    run_evolution(quick_config(objectives=("view_complexity", "mirror_symmetry"),
                                     pop=8, generations=2, workers=1, resolution=32),
                        tmp_path / "one", export=False, progress=lambda s: None)
    assert table(tmp_path / "r") == table(tmp_path / "one")  # workers never change results
    best = tmp_path / "r" / "best"
    for i in range(len(res.front)):
        assert (best / f"{i:02d}.stl").stat().st_size > 84
        assert (best / f"{i:02d}.png").exists() and (best / f"{i:02d}-turntable.png").exists()
    assert (best / "front.csv").read_text().count("\n") == len(res.front) + 1
