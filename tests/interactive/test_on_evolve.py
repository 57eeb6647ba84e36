"""An interactive run is an evolve run whose objective ``rating`` is given, not measured.

A seeded run with a measure as the rater stores, row for row, what evolve's own ask and
tell store when the same rater's ratings are given to :meth:`EvolutionRun.tell`; and
``gielis interactive --dask local:2`` runs its shapes and pictures on a Dask cluster.
"""

from __future__ import annotations

import json

import pytest

from gielis.cli.main import main
from gielis.evolve import RunConfig, RunStore
from gielis.evolve.runner import EvolutionRun
from gielis.interactive import Session
from gielis.interactive.raters import MeasureRater

from .conftest import stored_ratings

#: What a stored row holds besides how long it took and whether the cache answered it.
FIELDS = ("idx", "key", "genome", "measures", "reasons", "objectives", "valid", "reason",
          "parents")


def _rows(run_dir, offset: int = 0) -> list[tuple]:
    with RunStore(run_dir / "run.sqlite") as store:
        return [(r["generation"] + offset, *(json.dumps(r[f], sort_keys=True) for f in FIELDS))
                for r in store.evaluations()]


@pytest.mark.slow
def test_a_rater_run_stores_the_rows_of_the_same_evolve_run(tmp_path, small_config):
    cfg = small_config(rater="view_complexity", generations=3)
    with Session(tmp_path / "i", cfg, workers=1, gallery=False) as s:
        while not s.finished:
            s.rate_with_rater()
            s.advance()
        measures = s.measures
    # evolve's run: the same algorithm, objectives and seed; the generations after the
    # first counted as evolve counts them; the rating given at each tell
    rc = RunConfig(algorithm="nsga2", objectives=cfg.objectives, genome=cfg.genome,
                   pop=cfg.pop, generations=cfg.generations - 1, seed=cfg.seed, workers=1,
                   resolution=cfg.resolution, extra_measures=measures, require=())
    run = EvolutionRun.open(rc, tmp_path / "e")
    rater = MeasureRater(cfg.rater)
    try:
        while run.algorithm.has_next():
            gen = run.ask()
            valid = [i for i, e in enumerate(gen.evaluations) if e.valid]
            shown = [gen.evaluations[i].measures for i in valid]
            if rater.scale is None:
                rater.fix_scale(shown)
            rating = dict(zip(valid, rater.rate(shown), strict=True))
            run.tell(gen, [{"rating": float(rating[i])} if i in rating else {}
                           for i in range(len(gen.genomes))])
    finally:
        run.close()
    interactive, evolved = _rows(tmp_path / "i"), _rows(tmp_path / "e", offset=1)
    assert len(interactive) == cfg.pop * cfg.generations
    differ = [(a[0], a[1], f, x, y) for a, b in zip(interactive, evolved, strict=True)
              for f, x, y in zip(("generation", *FIELDS), a, b, strict=True) if x != y]
    assert not differ, differ[:3]
    # the rows hold the ratings the rater gave, read back from the ratings table
    cur, _ = stored_ratings(tmp_path / "i")
    with RunStore(tmp_path / "i" / "run.sqlite") as store:
        by_place = {(r["generation"], r["idx"]): r for r in store.evaluations()}
    assert cur and all(by_place[(g, i)]["measures"]["rating"] == r for g, i, r, _ in cur)


@pytest.mark.slow
def test_interactive_runs_on_a_dask_cluster(tmp_path):
    pytest.importorskip("distributed")
    run = tmp_path / "sim"
    assert main(["interactive", "--rater", "faces", "--pop", "4", "--generations", "2",
                 "--dask", "local:2", "--run", str(run)]) == 0
    cur, _ = stored_ratings(run)
    assert len(cur) == 8 and {s for *_, s in cur} == {"rater"}
    assert len(list((run / "pictures").glob("g00[12]/0[0-3].png"))) == 8
    assert (run / "gallery" / "index.html").is_file()
