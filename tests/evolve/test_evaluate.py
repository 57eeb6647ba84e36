import os

from gielis.evolve.evaluate import CRASH_REASON, Evaluator, _worker_task, genome_key

from gielis import space


def crash_on_m1_7(args):
    """A worker task that dies like a segfaulting C library would, for one genome."""
    if args[1]["m1"] == 7:
        os._exit(139)
    return _worker_task(args)


def test_a_genome_that_kills_its_worker_is_infeasible_and_the_rest_are_scored():
    sp = space("0-20")
    genomes = [{**sp.sample(s), "m1": m} for s, m in enumerate([3, 7, 4, 5, 6])]
    with Evaluator(sp, ("formula_symmetry",), workers=2, resolution=16,
                   task=crash_on_m1_7) as ev:
        out = ev.evaluate(genomes)
    assert [e.valid for e in out] == [True, False, True, True, True]
    assert out[1].reason == CRASH_REASON
    assert all("formula_symmetry" in e.measures for e in out if e.valid)
    assert len({genome_key(g) for g in genomes}) == ev.n_computed == 5
