"""Running an evolution: ask, evaluate, store, tell; callbacks checkpoint and report.

:func:`run_evolution` is the whole loop::

    run = EvolutionRun.open(config, run_dir, resume=resume)
    while run.algorithm.has_next():
        run.step()                      # one generation, its evaluations stored at once
        for cb in callbacks: cb.notify(run)   # checkpoint, progress, yours
    run.finish()                        # final set, invariants, summary, best/
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from functools import partial
from pathlib import Path

import numpy as np
from pymoo.core.evaluator import Evaluator as PymooEvaluator
from pymoo.indicators.hv import HV
from pymoo.problems.static import StaticProblem
from pymoo.termination.max_gen import MaximumGenerationTermination
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

import gielis.aesthetics as aesthetics
from gielis.shapes.atomic import atomic_write
from gielis.shapes.jsonfile import write_json
from gielis.shapes.locks import WriteLock, check_free, lock_folder
from gielis.shapes.spaces import below_exponent_bound, genome_key
from gielis.shapes.spaces import space as make_space

from .algorithms import build_algorithm
from .callback import Callback, Checkpoint, Progress
from .config import IDENTITY, ConfigError, RunConfig
from .evaluate import Evaluation, GenomeEvaluator
from .export import BEST_FILES, export_front
from .invariants import RunInvariantError, check_population, rescore_sample
from .lineage import parent_keys, record_lineage
from .objectives import resolve_objectives
from .problem import ShapeProblem, objective_matrix
from .store import STORE_NAME, RunStore, check_store

#: A seeded run's copy of its fit (``gielis fit``'s JSON), beside ``config.json``.
ORIGINAL_NAME = "original.json"

__all__ = ["run_evolution", "RunResult", "EvolutionRun", "Generation", "GenerationReport",
           "measures_for", "read_run_config", "final_set"]

#: How many stored genomes (besides the best) a finished run evaluates again.
RESCORED = 3


@dataclass
class RunResult:
    """What a finished run made (also in ``summary.json``)."""

    run_dir: Path
    generations: int
    n_evals: int
    n_computed: int
    n_invalid: int
    front: list[dict]  # genome, measures, objectives for each member of the final set
    seconds: float


@dataclass
class Generation:
    """One asked generation, evaluated and stored, waiting for :meth:`EvolutionRun.tell`."""

    number: int
    pop: object
    genomes: list[dict]
    evaluations: list[Evaluation]
    parents: list
    reused: list[bool]
    computed: int
    started: float


@dataclass
class GenerationReport:
    """One generation: counts, time and the summary its checkpoint stores."""

    generation: int
    evals: int
    computed: int
    distinct: int
    invalid: int
    seconds: float
    summary: dict


def measures_for(config: RunConfig, objectives) -> tuple[str, ...]:
    """Return the measures to compute: those the objectives come from, plus any extras.

    Parameters
    ----------
    config : RunConfig
        For ``extra_measures`` and the measures of the ``require`` outputs.
    objectives : sequence of Objective
        The run's objectives.
    """
    # a derived objective reads its inputs; one given, not measured (an interactive run's
    # rating), reads none
    names = [m for o in objectives for m in (o.inputs or (() if o.given else (o.measure,)))]
    for r in config.require:
        try:
            names.append(aesthetics.get(r).name)  # the registry's look-up by output name
        except ValueError as e:
            raise ConfigError("require", f"{r!r} is not a measure output ({e})") from e
    if config.seed_from:
        names.append("distance_to_original")  # a seeded run records how far it has gone
    return tuple(dict.fromkeys(names + list(config.extra_measures)))


def _measure_options(config: RunConfig, run_dir: Path, measures) -> dict:
    """Keyword options of the run's measures: the original's radii for a seeded run."""
    if "distance_to_original" not in measures:
        return {}
    if not config.seed_from:
        raise ConfigError("objectives", "distance_to_original needs a run seeded from a fit "
                          "(seed_from)")
    from .fit import Fit  # scipy's optimisers load only for a seeded run

    own = run_dir / ORIGINAL_NAME
    fit = Fit.read(own if own.exists() else config.seed_from)
    return {"distance_to_original": {"reference": fit.reference,
                                     "max_distance": config.near_distance}}


def read_run_config(run_dir: str | Path) -> RunConfig:
    """Read the configuration of the run in ``run_dir``.

    Parameters
    ----------
    run_dir : path
        A run folder.

    Raises
    ------
    ConfigError
        When the folder holds no run (no ``config.json`` and run store).
    """
    run_dir = Path(run_dir)
    if not (run_dir / "config.json").exists() or not (run_dir / STORE_NAME).exists():
        raise ConfigError("run_dir", f"{run_dir} is not a run folder (no config.json and "
                          f"{STORE_NAME}); start a new run there instead")
    path = run_dir / "config.json"
    try:
        config = RunConfig.read(path)
    except ConfigError:
        raise
    except (ValueError, TypeError, KeyError, AttributeError, OSError) as e:  # JSON or fields
        raise ConfigError("run_dir", f"{path} is damaged ({type(e).__name__}: {e}); restore "
                          "it from a copy, or start a new run") from None
    check_store(run_dir / STORE_NAME)
    return config


def final_set(rows: list[dict], objectives) -> list[dict]:
    """Return the final set: the non-dominated set of the feasible rows, one per genome.

    With one objective, the best. Best by the first objective first. The one final set
    of evolution and interactive runs.

    Parameters
    ----------
    rows : list of dict
        Run-store rows (:meth:`RunStore.computed`), oldest first: a genome stored twice
        counts as its last row.
    objectives : sequence of Objective
        The run's objectives, in the order of each row's ``objectives``.
    """
    rows = {r["key"]: r for r in rows if r["objectives"] is not None}
    if not rows:
        return []
    keys = list(rows)
    F = np.array([rows[k]["objectives"] for k in keys], dtype=float)
    if len(objectives) == 1:
        front = np.flatnonzero(F[:, 0] == F[:, 0].min())[:1]
    else:
        front = NonDominatedSorting().do(F, only_non_dominated_front=True)
    out = [{"genome": rows[keys[i]]["genome"], "measures": rows[keys[i]]["measures"],
            "reasons": rows[keys[i]]["reasons"],
            "objectives": {o.name: float(o.from_minimized(f))
                           for o, f in zip(objectives, F[i], strict=True)}}
           for i in front]
    first = objectives[0]
    out.sort(key=lambda r: (first.to_minimize(r["objectives"][first.name]),
                            genome_key(r["genome"])))
    return out


def _summary(objectives, pop_F, pop_G, hv_norm) -> dict:
    feas = pop_G.ravel() <= 0
    best = {}
    if feas.any():
        F = pop_F[feas]
        for j, o in enumerate(objectives):
            best[o.name] = float(o.from_minimized(F[:, j].min()))
    hv = None
    if len(objectives) > 1 and feas.any() and hv_norm is not None:
        lo, hi = np.array(hv_norm[0]), np.array(hv_norm[1])
        Fn = (pop_F[feas] - lo) / np.where(hi - lo > 0, hi - lo, 1.0)
        hv = float(HV(ref_point=np.full(len(objectives), 1.1))(Fn))
    return {"best": best, "hv": hv}


class EvolutionRun:
    """One run folder's live state: config, space, store, evaluator and algorithm.

    Made by :meth:`open`; :meth:`step` advances one generation, :meth:`finish` ends the
    run. ``scored`` maps every stored genome key to its objectives (minimized; None when
    infeasible), which the invariant checks compare against.
    """

    def __init__(self, config: RunConfig, run_dir: Path, store: RunStore):
        self.config = config
        self.run_dir = run_dir
        self.store = store
        self.objectives = resolve_objectives(config.objectives)
        self.space = make_space(config.space_name)
        self.problem = ShapeProblem(self.space, self.objectives)
        self.algorithm = record_lineage(build_algorithm(self.space, config))
        # pymoo counts the initial population as a generation; the papers count the
        # rounds of children after it ("10 generations" of a (1 + 100) EP is 10 x 100
        # children). The initial population is generation 0; ``generations`` rounds follow.
        self.algorithm.setup(self.problem, termination=("n_gen", config.generations + 1),
                             seed=config.seed, verbose=False)
        self.generation, self.hv_norm = -1, None
        self.report: GenerationReport | None = None
        self.scored: dict[str, list[float] | None] = {}
        measures = measures_for(config, self.objectives)
        self.evaluator = GenomeEvaluator(self.space, measures,
                                   workers=config.workers, resolution=config.resolution,
                                   render_size=config.render_size, views=config.views,
                                   options=_measure_options(config, run_dir, measures),
                                   gate=tuple(config.require))
        self.t_start = time.perf_counter()
        self.lock: WriteLock | None = None  # the run folder's write lock (set by open)

    @classmethod
    def open(cls, config: RunConfig | None, run_dir: str | Path, *,
             resume: bool = False) -> EvolutionRun:
        """Start a run in an empty folder, or continue the one there.

        Parameters
        ----------
        config : RunConfig or None
            A new run's options (None: the defaults). On resume, None keeps the stored
            ones; a config given must agree with them except in ``workers`` and in
            ``generations``, which may grow to extend a finished run.
        run_dir : path
            The run folder.
        resume : bool
            Continue from the last checkpoint; evaluations stored after it are reused.

        Raises
        ------
        ConfigError
            A new run in a folder that holds one, a resume of a folder that holds none,
            or a resume that changes the run.
        """
        run_dir = Path(run_dir)
        if resume:
            read_run_config(run_dir)  # not a run folder: say so, before making a lock file
            lock = lock_folder(run_dir)  # one writer: a second one stops here (BusyError)
            try:
                stored = read_run_config(run_dir)  # as the lock holder left it
                config = _resumed_config(stored, config)
                run = cls(config, run_dir, RunStore(run_dir / STORE_NAME))
                run.lock = lock
                old = below_exponent_bound((r["genome"] for r in run.store.evaluations()),
                                           str(run_dir), then="it cannot be resumed in today's "
                                           "space; start a new run")
                if old:  # its population lies outside today's space: continuing would change it
                    run.store.close()
                    raise ConfigError("run_dir", old)
                run._restore(changed=config.generations != stored.generations)
            except BaseException:
                lock.release()
                raise
            return run
        if run_dir.exists() and any(run_dir.iterdir()):
            check_free(run_dir)  # BusyError while its run is going
            raise ConfigError("run_dir", f"{run_dir} already exists: resume the run there, "
                              "or choose another folder")
        run_dir.mkdir(parents=True, exist_ok=True)
        if config is not None and config.seed_from:
            # the run keeps its own copy of the fit: it resumes without the original file
            atomic_write(run_dir / ORIGINAL_NAME, Path(config.seed_from).read_text())
        lock = lock_folder(run_dir)
        try:
            run = cls(config or RunConfig(), run_dir, RunStore(run_dir / STORE_NAME))
            run.lock = lock
            run.config.write(run_dir / "config.json", {"space": run.space.to_dict()})
            run.store.set_meta("status", "running")
        except BaseException:
            lock.release()
            raise
        return run

    def _restore(self, changed: bool) -> None:
        """Load the last checkpoint and every stored evaluation (never evaluated twice)."""
        try:
            ck = self.store.last_checkpoint()
        except (ModuleNotFoundError, AttributeError) as e:  # a class the pickle names is gone
            raise ConfigError("run_dir", f"{self.run_dir} was written by an older gielis whose "
                              f"algorithm state this one cannot read ({e}); start a new run"
                              ) from None
        if ck is not None:
            self.generation, self.algorithm, summary = ck
            self.hv_norm = summary.get("hv_norm")
        if self.config.generations < self.generation:
            raise ConfigError("generations", f"{self.config.generations} is fewer than the "
                              f"{self.generation} this run has done")
        self.algorithm.termination = MaximumGenerationTermination(self.config.generations + 1)
        if ck is not None:
            # A fresh termination reads "not done" until updated: without this a run killed
            # after its last generation (in its export) would run one generation more.
            self.algorithm.termination.update(self.algorithm)
        if changed:
            self.config.write(self.run_dir / "config.json", {"space": self.space.to_dict()})
            self.store.set_meta("status", "running")
        for row in self.store.computed():
            self.evaluator.cache[row["key"]] = Evaluation(
                row["genome"], row["valid"], row["reason"], row["measures"], row["reasons"],
                row["seconds"])
        for row in self.store.evaluations():
            self.scored[row["key"]] = row["objectives"]

    def _keep(self, genomes: list[dict], parents: list, i: int, ev: Evaluation,
              reused: bool) -> None:
        self.store.add_evaluation(self.generation, i, genome_key(genomes[i]), ev, None, reused,
                                  parents=parents[i])
        if not reused:
            self.store.commit()  # each new evaluation is durable at once

    def step(self) -> GenerationReport:
        """Ask the algorithm for a generation, evaluate and store it, tell the results."""
        return self.tell(self.ask())

    def ask(self) -> Generation:
        """Ask the algorithm for the next generation; evaluate and store it (not told yet)."""
        self.generation += 1
        t0 = time.perf_counter()
        pop = self.algorithm.ask()
        genomes = [self.space.to_genome(x) for x in pop.get("X")]
        computed_before = self.evaluator.n_computed
        parents = parent_keys(pop, self.space)
        reused = [False] * len(genomes)

        def keep(i: int, ev: Evaluation, was_reused: bool) -> None:
            reused[i] = was_reused
            self._keep(genomes, parents, i, ev, was_reused)

        evals = self.evaluator.evaluate(genomes, on_result=keep)
        return Generation(self.generation, pop, genomes, evals, parents, reused,
                          self.evaluator.n_computed - computed_before, t0)

    def tell(self, gen: Generation, given: list[dict] | None = None) -> GenerationReport:
        """Store the objectives of an asked generation and tell the algorithm.

        Parameters
        ----------
        gen : Generation
            What :meth:`ask` returned.
        given : list of dict, optional
            Per shape, values that are not measures but that objectives read (an
            interactive run's ``rating``): added to its measures and stored with its row.
        """
        pop, genomes, evals = gen.pop, gen.genomes, gen.evaluations
        if given is not None:
            evals = [replace(ev, measures={**ev.measures, **x})
                     for ev, x in zip(evals, given, strict=True)]
        F, G, why = objective_matrix(self.objectives, evals, self.config.require)
        for i, g in enumerate(genomes):
            f = None if G[i, 0] > 0 else [float(v) for v in F[i]]
            if given is not None:
                self.store.add_evaluation(self.generation, i, genome_key(g), evals[i], None,
                                          gen.reused[i], parents=gen.parents[i])
            self.store.set_objectives(self.generation, i, f, why[i])
            self.scored[genome_key(g)] = f
        self.store.commit()  # the generation's objectives are durable once told
        PymooEvaluator().eval(StaticProblem(self.problem, F=F, G=G), pop)
        self.algorithm.tell(infills=pop)
        check_population(self.algorithm.pop, self.space, self.scored, self.generation)
        feasible = G[:, 0] <= 0
        if self.hv_norm is None and feasible.any():
            self.hv_norm = [F[feasible].min(axis=0).tolist(), F[feasible].max(axis=0).tolist()]
        opt = self.algorithm.opt if self.algorithm.opt is not None else self.algorithm.pop
        summary = _summary(self.objectives, opt.get("F"), opt.get("G"), self.hv_norm)
        distinct = len({genome_key(g) for g in genomes})
        seconds = time.perf_counter() - gen.started
        summary.update(hv_norm=self.hv_norm, evals=len(evals), computed=gen.computed,
                       distinct=distinct, seconds=seconds)
        self.report = GenerationReport(self.generation, len(evals), gen.computed, distinct,
                                       int((~feasible).sum()), seconds, summary)
        return self.report

    def final_set(self) -> list[dict]:
        """Return the final set of the evaluations stored (:func:`final_set`)."""
        return final_set(self.store.computed(), self.objectives)

    def _check_best(self, front: list[dict]) -> None:
        """Check that an elitist single-objective algorithm holds the best stored genome."""
        if len(self.objectives) != 1 or not front or self.algorithm.opt is None:
            return
        best = front[0]["objectives"][self.objectives[0].name]
        held = _summary(self.objectives, self.algorithm.opt.get("F"),
                        self.algorithm.opt.get("G"), None)["best"]
        if held.get(self.objectives[0].name) != best:
            raise RunInvariantError(f"the algorithm's best {held} is not the best stored "
                                    f"({self.objectives[0].name}={best})")

    def finish(self, export: bool = True, say=None, best_files: int = BEST_FILES) -> RunResult:
        """End the run: final set, invariant checks, ``summary.json`` and ``best/``.

        Parameters
        ----------
        export : bool
            Write the final set into ``run_dir/best``: pictures and genomes of all, STL and
            3MF of the first ``best_files`` (:func:`gielis.evolve.export.export_front`).
        say : callable(str), optional
            Told about the export as it goes (it takes seconds per shape).
        best_files : int
            How many of the final set, best first, get STL and 3MF files.
        """
        front = self.final_set()
        self._check_best(front)
        rescore_sample(self.store.computed(), self.space, self.objectives,
                       self.evaluator.measures, self.config, n=RESCORED,
                       always=tuple(genome_key(m["genome"]) for m in front[:1]),
                       options=self.evaluator.options)
        self.store.set_meta("status", "complete")
        self.store.set_meta("front", front)
        n_evals, n_invalid = self.store.count(), self.store.count_infeasible()
        if export:
            say = say or (lambda s: None)
            say(f"exporting the final set to {self.run_dir / 'best'}: pictures of "
                f"{len(front)} shapes, STL and 3MF of the first {min(best_files, len(front))}")
            t_export = time.perf_counter()
            export_front(self.run_dir, self.space, front, files=best_files,
                         resolution=self.config.resolution, executor=self.evaluator.pool(),
                         progress=partial(_say_every_5, say))
            # timings go to the store, not summary.json: a rerun's summary is byte-equal
            self.store.set_meta("export_seconds", time.perf_counter() - t_export)
            self.store.set_meta("run_seconds", time.perf_counter() - self.t_start)
        write_json(self.run_dir / "summary.json",
                   {"generations": self.generation, "evaluations": n_evals,
                    "invalid": n_invalid, "front": front}, indent=2)
        return RunResult(self.run_dir, self.generation, n_evals, self.evaluator.n_computed,
                         n_invalid, front, time.perf_counter() - self.t_start)

    def close(self) -> None:
        """Stop the workers, close the store and let the next writer in."""
        try:
            self.evaluator.close()
            self.store.close()
        finally:
            if self.lock is not None:
                self.lock.release()


def _say_every_5(say, done: int, total: int) -> None:
    if done % 5 == 0 or done == total:
        say(f"  exported {done}/{total}")


def _resumed_config(stored: RunConfig, given: RunConfig | None) -> RunConfig:
    if given is None:
        return stored
    want, have = given.identity(), stored.identity()
    for k in IDENTITY:
        if want[k] != have[k]:
            raise ConfigError(k, f"{want[k]!r} differs from the resumed run's {have[k]!r}: "
                              "a resumed run keeps its options")
    return replace(stored, workers=given.workers, generations=given.generations)


def run_evolution(config: RunConfig | None = None, run_dir: str | Path = "runs/run", *,
                  resume: bool = False, progress=None, callbacks: tuple[Callback, ...] = (),
                  export: bool = True, best_files: int = BEST_FILES) -> RunResult:
    """Run (or resume, or extend) an evolution in ``run_dir``.

    Parameters
    ----------
    config : RunConfig, optional
        The run's options. On resume, None keeps the stored ones; a config given must
        agree with them except in ``workers`` and ``generations`` (a larger
        ``generations`` extends a finished run).
    run_dir : path
        The run folder: ``config.json``, ``run.sqlite`` and, at the end, ``best/``.
    resume : bool
        Continue from the last checkpoint; evaluations stored after it are reused.
    progress : callable(str), optional
        Receives one line per generation (default: print to stderr).
    callbacks : tuple of Callback
        Notified after each generation, after the checkpoint is written; one that raises
        stops the run, which resumes from that checkpoint.
    export : bool
        Write the final set into ``run_dir/best`` (pictures and genomes of all of it).
    best_files : int
        How many of the final set, best first, also get STL and 3MF files there.
    """
    run = EvolutionRun.open(config, run_dir, resume=resume)
    try:
        line = Progress(progress)
        hooks = (Checkpoint(), line, *callbacks)
        for cb in hooks:
            cb.initialize(run)
        while run.algorithm.has_next():
            run.step()
            for cb in hooks:
                cb.notify(run)
        return run.finish(export, say=line.say, best_files=best_files)
    finally:
        run.close()
