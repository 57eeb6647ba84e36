"""The interactive loop: pymoo's ask and tell, with a person's ratings as the tell.

Each generation: ``ask`` pymoo's NSGA-II for ``pop`` genomes, make their meshes, measures
and pictures in the worker pool, and store the algorithm as it stood after asking; then
the ratings come in one by one (each stored the moment it is given) and, once every shape
is rated, ``tell`` pymoo the objectives (the rating, and measures such as the number of
faces) and ask again. A session reopened on the same folder returns to the generation it
was on, with the ratings already given.
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.evaluator import Evaluator as PymooEvaluator
from pymoo.core.problem import Problem
from pymoo.core.repair import Repair
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.problems.static import StaticProblem
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

import gielis.gallery as gallery
from gielis.evolve import RunStore
from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import write_json
from gielis.shapes.locks import check_free, lock_folder
from gielis.shapes.spaces import space as make_space

from .config import RATING, SessionConfig, parse_objectives
from .raters import MeasureRater
from .ratings import RatingStore
from .taste import TASTE_FILE, TasteModel, taste_features
from .work import Workers, shape_job, thumb_path, turntable_job, turntable_path

__all__ = ["Session", "RatingError", "StaleGeneration", "STORE_NAME"]

STORE_NAME = "run.sqlite"
#: pymoo's objective value for a shape that could not be made (ranked by violation first).
_INFEASIBLE_F = 1e30


class RatingError(ParameterError):
    """A rating that cannot be accepted (out of range, unknown shape, wrong generation)."""


class StaleGeneration(RatingError):
    """A rating or "next" sent for a generation that is no longer the current one."""


class GridRepair(Repair):
    """Children rounded to the space's grid (whole-number genes, one-decimal genes)."""

    def __init__(self, space):
        super().__init__()
        self.space = space

    def _do(self, problem, X, **kwargs):
        return self.space.quantize(X)


class RatingProblem(Problem):
    """The search space and objective count; evaluated by the session, never by pymoo."""

    def __init__(self, space, n_obj: int):
        super().__init__(n_var=len(space), n_obj=n_obj, n_ieq_constr=1, xl=space.lower,
                         xu=space.upper)

    def _evaluate(self, x, out, *args, **kwargs):
        raise RuntimeError("RatingProblem is evaluated by the person, through Session")


def _key(genome: dict) -> str:
    return ",".join(f"{k}={float(v):.12g}" for k, v in genome.items())


def _valid_rating(value) -> int:
    if isinstance(value, bool) or not isinstance(value, int | float) or value != value:
        raise RatingError(f"rating {value!r} is not a number: give a whole number from 1 to 10")
    if int(value) != value or not 1 <= value <= 10:
        raise RatingError(f"rating {value!r} is out of range: a whole number from 1 to 10")
    return int(value)


class Session:
    """One interactive run in a folder: create it, or reopen it where it stopped.

    Parameters
    ----------
    run_dir : str or Path
        The run folder (``config.json``, ``run.sqlite``, ``pictures/``, ``taste.json``,
        at the end ``summary.json`` and ``gallery/``).
    config : SessionConfig, optional
        Options of a new run (ignored on resume: the folder's config.json rules).
    resume : bool
        Reopen an existing run folder.
    workers : int
        Spawned processes for meshes, measures and pictures (1: this process).
    gallery_workers : int, optional
        Processes for the final gallery (default ``workers``).
    gallery : bool
        Build ``RUN/gallery`` at the end (experiments may skip it).
    """

    def __init__(self, run_dir, config: SessionConfig | None = None, *, resume: bool = False,
                 workers: int = 2, gallery_workers: int | None = None, gallery: bool = True):
        self.run_dir = Path(run_dir)
        self._prepare_dir(resume)
        self._lock = lock_folder(self.run_dir)  # one writer: a second one gets BusyError
        try:
            self._open(config, resume, workers, gallery_workers, gallery)
        except BaseException:
            self._lock.release()
            raise

    def _open(self, config, resume, workers, gallery_workers, gallery) -> None:
        self.config = (SessionConfig.read(self.run_dir / "config.json") if resume
                       else (config or SessionConfig()))
        self.objectives = parse_objectives(self.config.objectives)
        self.space = make_space(self.config.space_name)
        self.features = taste_features()
        extra = [o.name for o in self.objectives if o.name != RATING]
        rater = [self.config.rater.partition(":")[0]] if self.config.rater else []
        self.measures = tuple(dict.fromkeys([*self.features, *extra, *rater]))
        self.gallery_workers = gallery_workers or workers
        self.make_gallery = gallery
        self.workers = Workers(workers)
        self.workers.warm_up()
        self.store = RunStore(self.run_dir / STORE_NAME)
        self.ratings = RatingStore(self.run_dir / STORE_NAME)
        self.taste = TasteModel(self.features)
        self.rater = MeasureRater(self.config.rater) if self.config.rater else None
        self._turntables: dict[int, object] = {}
        self.generation = 0
        self.genomes: list[dict] = []
        self.shapes: list[dict] = []
        self.last_wait = math.nan
        if resume:
            self._reopen()
        else:
            self.config.write(self.run_dir / "config.json", self.space.to_dict())
            self.store.set_meta("status", "running")
            self._start()

    # --- opening ----------------------------------------------------------------------
    def _prepare_dir(self, resume: bool) -> None:
        d = self.run_dir
        if resume:
            if not (d / "config.json").is_file() or not (d / STORE_NAME).is_file():
                raise ParameterError(f"{d} is not a run folder (no config.json and "
                                     f"{STORE_NAME}); start one with --run {d}")
            return
        if d.exists() and (not d.is_dir() or any(d.iterdir())):
            check_free(d)  # BusyError while its session is going
            raise ParameterError(f"run folder {d} already exists: continue it with "
                                 f"--resume {d}, or choose another --run")
        d.mkdir(parents=True, exist_ok=True)

    def _start(self) -> None:
        cfg = self.config
        rng = np.random.default_rng(cfg.seed)
        algorithm = NSGA2(pop_size=cfg.pop, sampling=self.space.sample_array(rng, cfg.pop),
                          crossover=SBX(prob=0.9, eta=15), mutation=PM(eta=20),
                          repair=GridRepair(self.space), eliminate_duplicates=True)
        algorithm.setup(RatingProblem(self.space, len(self.objectives)),
                        termination=("n_gen", cfg.generations), seed=cfg.seed, verbose=False)
        self._ask(algorithm, 1)

    def _reopen(self) -> None:
        last = self.ratings.last_generation()
        if last is None:  # stopped before the first generation was stored
            self._start()
            return
        self.generation, (self._algorithm, self._pop), self.genomes = last
        rows = {r["idx"]: r for r in self.store.evaluations(self.generation)}
        todo = [i for i in range(len(self.genomes))
                if i not in rows or (rows[i]["valid"] and not thumb_path(
                    self.run_dir, self.generation, i).is_file())]
        if todo:  # pictures or measures lost with the process: make them again
            self._make_shapes(self.generation, self.genomes, todo)
            rows = {r["idx"]: r for r in self.store.evaluations(self.generation)}
        self.shapes = [self._shape_row(rows[i]) for i in range(len(self.genomes))]
        self._fit_taste()
        if self.rater and self.store.get_meta("rater_scale") is not None:
            self.rater.scale = tuple(self.store.get_meta("rater_scale"))
        if not self.finished:
            self._start_turntables()

    def _shape_row(self, row: dict) -> dict:
        return {"genome": row["genome"], "valid": row["valid"], "reason": row["reason"],
                "measures": row["measures"], "reasons": row["reasons"]}

    # --- asking -----------------------------------------------------------------------
    def _ask(self, algorithm, generation: int, while_waiting=None) -> None:
        pop = algorithm.ask()
        X = self.space.quantize(pop.get("X"))
        pop.set("X", X)
        genomes = [self.space.to_genome(x) for x in X]
        pending = self._submit_shapes(generation, genomes, range(len(genomes)))
        if while_waiting is not None:
            while_waiting()  # e.g. fit the taste while the workers draw
        self._collect_shapes(generation, genomes, pending)
        self.ratings.save_generation(generation, (algorithm, pop), genomes)
        self._algorithm, self._pop = algorithm, pop
        self.generation, self.genomes = generation, genomes
        rows = {r["idx"]: r for r in self.store.evaluations(generation)}
        self.shapes = [self._shape_row(rows[i]) for i in range(len(genomes))]
        if self.rater is not None and self.rater.scale is None:
            self.rater.fix_scale([s["measures"] for s in self.shapes if s["valid"]])
            self.store.set_meta("rater_scale", list(self.rater.scale))
        self._assist()
        self._start_turntables()

    def _make_shapes(self, generation: int, genomes: list[dict], which) -> None:
        self._collect_shapes(generation, genomes,
                             self._submit_shapes(generation, genomes, which))

    def _submit_shapes(self, generation: int, genomes: list[dict], which) -> list:
        sj = self.space.to_json()
        return [(i, self.workers.submit(shape_job, {
            "space": sj, "genome": genomes[i], "measures": self.measures,
            "resolution": self.config.resolution,
            "thumb": str(thumb_path(self.run_dir, generation, i))})) for i in which]

    def _collect_shapes(self, generation: int, genomes: list[dict], pending: list) -> None:
        for i, fut in pending:
            ev = SimpleNamespace(genome=genomes[i], **fut.result())
            self.store.add_evaluation(generation, i, _key(genomes[i]), ev, None, False)
        self.store.commit()

    def _start_turntables(self) -> None:
        self._turntables = {}
        if self.workers.workers == 1:
            return  # made on demand: in this process they would hold up the page
        for i, s in enumerate(self.shapes):
            if s["valid"] and not turntable_path(self.run_dir, self.generation, i).is_file():
                self._turntables[i] = self.workers.submit(turntable_job, self._tt_job(i))

    def _tt_job(self, i: int) -> dict:
        return {"space": self.space.to_json(), "genome": self.genomes[i],
                "resolution": self.config.resolution,
                "path": str(turntable_path(self.run_dir, self.generation, i))}

    def turntable(self, idx) -> tuple[Path, object]:
        """Find or start the turntable sprite of shape ``idx`` of this generation.

        Parameters
        ----------
        idx : int
            The shape's place in the generation.

        Returns
        -------
        path : Path
            Where the sprite is (or will be).
        pending : Future or None
            Wait on it (``result()["error"]`` is None when the sprite was made) before
            reading ``path``; None when the file is there already.

        Raises
        ------
        RatingError
            For an unknown shape or one that could not be made.
        """
        if isinstance(idx, bool) or not isinstance(idx, int) or \
                not 0 <= idx < len(self.shapes) or not self.shapes[idx]["valid"]:
            raise RatingError(f"shape {idx!r} is not a shape of generation {self.generation}")
        path = turntable_path(self.run_dir, self.generation, idx)
        if path.is_file():
            return path, None
        fut = self._turntables.get(idx)
        if fut is None or fut.cancelled():
            fut = self._turntables[idx] = self.workers.submit(turntable_job, self._tt_job(idx))
        return path, fut

    # --- rating -----------------------------------------------------------------------
    @property
    def finished(self) -> bool:
        """True once the last generation has been told and the run written up."""
        return self.store.get_meta("status") == "complete"

    def current_ratings(self) -> dict[int, tuple[int, str]]:
        """``{idx: (rating, source)}`` of the current generation."""
        return {i: v for (_, i), v in self.ratings.ratings(self.generation).items()}

    def to_rate(self) -> list[int]:
        """Return the shapes of the current generation still waiting for a rating."""
        done = self.current_ratings()
        return [i for i, s in enumerate(self.shapes) if s["valid"] and i not in done]

    def rate(self, idx, rating, *, generation=None, source: str = "person") -> None:
        """Store one rating of a shape of the current generation, at once.

        Parameters
        ----------
        idx : int
            The shape's place in the generation.
        rating : int
            A whole number from 1 to 10.
        generation : int, optional
            The generation the rater saw; refused when it is not the current one.
        source : str
            ``person``, ``model`` or ``rater``.

        Raises
        ------
        RatingError
            For anything but a whole 1-10 rating of a valid shape of the current generation.
        """
        if self.finished:
            raise RatingError("this run is finished: its last generation has been rated")
        if generation is not None and (isinstance(generation, bool)
                                       or generation != self.generation):
            raise StaleGeneration(f"generation {generation!r} is not the current one "
                              f"({self.generation}): reload the page")
        if isinstance(idx, bool) or not isinstance(idx, int) or \
                not 0 <= idx < len(self.shapes):
            raise RatingError(f"shape {idx!r} is not a shape of generation {self.generation} "
                              f"(0 to {len(self.shapes) - 1})")
        if not self.shapes[idx]["valid"]:
            raise RatingError(f"shape {idx} could not be made, so it takes no rating")
        self.ratings.rate(self.generation, idx, _valid_rating(rating), source)

    def _assist(self) -> None:
        """Let the learned taste rate the shapes it is sure of (``--assist``)."""
        cfg = self.config
        if not (cfg.assist and self.taste.ready and self.taste.n >= cfg.assist_min
                and self.taste.spearman >= cfg.assist_rho):
            return
        todo = self.to_rate()
        if not todo:
            return
        mean, std = self.taste.predict([self.shapes[i]["measures"] for i in todo])
        for i, m, s in zip(todo, mean, std, strict=True):
            if s < cfg.assist_std:
                self.ratings.rate(self.generation, i, int(np.clip(np.rint(m), 1, 10)), "model")

    def predictions(self) -> dict[int, float]:
        """Return the learned taste's predicted rating of each valid shape of this generation."""
        if not self.taste.ready:
            return {}
        idx = [i for i, s in enumerate(self.shapes) if s["valid"]]
        if not idx:
            return {}
        mean, _ = self.taste.predict([self.shapes[i]["measures"] for i in idx])
        return {i: float(np.clip(m, 1, 10)) for i, m in zip(idx, mean, strict=True)}

    def rate_with_rater(self) -> None:
        """Let the ``--rater`` measure rate every shape still waiting (through :meth:`rate`)."""
        if self.rater is None:
            raise RatingError("this run has no --rater measure")
        todo = self.to_rate()
        values = self.rater.rate([self.shapes[i]["measures"] for i in todo])
        for i, r in zip(todo, values, strict=True):
            self.rate(i, r, generation=self.generation, source="rater")

    # --- telling ----------------------------------------------------------------------
    def advance(self) -> None:
        """Tell pymoo this generation's objectives and ask for the next (or finish).

        Raises
        ------
        RatingError
            When a shape still waits for its rating (or the run is finished).
        """
        if self.finished:
            raise RatingError("this run is finished")
        missing = self.to_rate()
        if missing:
            raise RatingError(f"{len(missing)} shape(s) still wait for a rating: "
                              + ", ".join(str(i + 1) for i in missing))
        t0 = time.perf_counter()
        for f in self._turntables.values():
            f.cancel()  # queued turntables must not hold up the next generation
        F, G = self._objective_matrix()
        PymooEvaluator().eval(StaticProblem(self._algorithm.problem, F=F, G=G), self._pop)
        self._algorithm.tell(infills=self._pop)
        if self.generation >= self.config.generations or not self._algorithm.has_next():
            self._fit_taste(record=True)
            self._finish()
        else:
            self._ask(self._algorithm, self.generation + 1,
                      while_waiting=lambda: self._fit_taste(record=True))
        self.last_wait = time.perf_counter() - t0

    def _objective_matrix(self) -> tuple[np.ndarray, np.ndarray]:
        got = self.current_ratings()
        n = len(self.shapes)
        F = np.full((n, len(self.objectives)), _INFEASIBLE_F)
        G = np.ones((n, 1))
        for i, s in enumerate(self.shapes):
            measures = dict(s["measures"])
            objectives = None
            reason = s["reason"]
            if s["valid"]:
                measures[RATING] = float(got[i][0])
                f = [o.to_minimize(measures.get(o.name, math.nan)) for o in self.objectives]
                bad = [o.name for o, v in zip(self.objectives, f, strict=True)
                       if not math.isfinite(v)]
                if bad:
                    reason = f"{bad[0]} is undefined: {s['reasons'].get(bad[0], 'NaN')}"
                else:
                    F[i], G[i], objectives = f, 0.0, [float(v) for v in f]
            ev = SimpleNamespace(genome=s["genome"], valid=s["valid"], reason=reason,
                                 measures=measures, reasons=s["reasons"], seconds=0.0)
            self.store.add_evaluation(self.generation, i, _key(s["genome"]), ev, objectives,
                                      False)
        self.store.commit()
        return F, G

    def _training(self) -> tuple[list[dict], list[float]]:
        rows = {(r["generation"], r["idx"]): r for r in self.store.evaluations()}
        X, y = [], []
        for (g, i), (r, src) in sorted(self.ratings.ratings().items()):
            if src != "model" and (g, i) in rows and rows[(g, i)]["valid"]:
                X.append(rows[(g, i)]["measures"])
                y.append(float(r))
        return X, y

    def _fit_taste(self, record: bool = False) -> None:
        X, y = self._training()
        self.taste.fit(X, y)
        if record:
            self.taste.save(self.run_dir / TASTE_FILE)
            rho = None if math.isnan(self.taste.spearman) else self.taste.spearman
            self.ratings.save_taste(self.generation, self.taste.n, rho, self.asked())

    def asked(self) -> int:
        """How many ratings the person (or the ``--rater``) gave, changes of mind included."""
        return sum(1 for r in self.ratings.log() if r["source"] != "model")

    # --- finishing ----------------------------------------------------------------------
    def _front(self) -> list[dict]:
        rows = [r for r in self.store.evaluations() if r["objectives"] is not None]
        if not rows:
            return []
        F = np.array([r["objectives"] for r in rows])
        first = NonDominatedSorting().do(F, only_non_dominated_front=True)
        out = []
        for j in sorted(first, key=lambda j: tuple(F[j])):
            r = rows[j]
            out.append({"genome": r["genome"], "measures": r["measures"],
                        "reasons": r["reasons"], "generation":
                        r["generation"], "objectives": {
                            o.name: (-f if o.direction == "maximize" else f)
                            for o, f in zip(self.objectives, r["objectives"], strict=True)}})
        return list({_key(m["genome"]): m for m in out}.values())

    def _finish(self) -> None:
        front = self._front()
        summary = {"generations": self.generation, "evaluations": self.store.count(),
                   "invalid": self.store.count_infeasible(), "front": front,
                   "ratings_asked": self.asked(), "taste": self.ratings.taste_history()}
        write_json(self.run_dir / "summary.json", summary, indent=2)
        self.store.set_meta("front", front)
        self.store.set_meta("status", "complete")
        if self.make_gallery:
            self.build_gallery()

    def build_gallery(self) -> Path:
        """Write the run's gallery into ``RUN/gallery`` (see :mod:`gielis.gallery`)."""
        out = self.run_dir / "gallery"
        gallery.build_run_gallery(self.run_dir, out, workers=self.gallery_workers,
                                  turntables=max(9, len(self.store.get_meta("front") or [])),
                                  progress=False)
        return out / "index.html"

    def close(self) -> None:
        """Stop the workers and close the stores (every rating is already on disk)."""
        for f in self._turntables.values():
            f.cancel()
        try:
            self.workers.close()
            self.store.close()
            self.ratings.close()
        finally:
            self._lock.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
