"""Running an evolution: ask, evaluate, store, tell, checkpoint; resume after a kill."""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from gielis.shapes.atomic import atomic_write
from gielis.shapes.errors import ParameterError
from gielis.shapes.spaces import space as make_space
from pymoo.core.evaluator import Evaluator as PymooEvaluator
from pymoo.indicators.hv import HV
from pymoo.problems.static import StaticProblem

from .algorithms import ALGORITHM_DEFAULTS, build_algorithm
from .config import RunConfig
from .evaluate import Evaluation, Evaluator, genome_key
from .lineage import parent_keys, record_lineage
from .objectives import DEFAULT_OBJECTIVES, resolve_objectives
from .problem import ShapeProblem, objective_matrix
from .store import STORE_NAME, RunStore

__all__ = ["run_evolution", "RunResult", "measures_for"]


@dataclass
class RunResult:
    run_dir: Path
    generations: int
    n_evals: int
    n_computed: int
    n_invalid: int
    front: list[dict]  # genome, measures, objectives for each member of the final set
    seconds: float


def measures_for(config: RunConfig, objectives) -> tuple[str, ...]:
    """The measures to compute: those the objectives come from, plus any extras."""
    names: list[str] = []
    for o in objectives:
        if o.measure not in names:
            names.append(o.measure)
    for m in config.extra_measures:
        if m not in names:
            names.append(m)
    return tuple(names)


def _prepare_dir(run_dir: Path, resume: bool) -> None:
    if resume:
        if not (run_dir / "config.json").exists() or not (run_dir / STORE_NAME).exists():
            raise ParameterError(f"{run_dir} is not a run folder (no config.json and "
                                 f"{STORE_NAME}); start a new run with --run {run_dir}")
        return
    if run_dir.exists() and any(run_dir.iterdir()):
        raise ParameterError(f"run folder {run_dir} already exists: continue it with "
                             f"--resume {run_dir}, or choose another --run")
    run_dir.mkdir(parents=True, exist_ok=True)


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


def run_evolution(config: RunConfig | None = None, run_dir: str | Path = "runs/run", *,
                  resume: bool = False, progress=None, stop_after: int | None = None,
                  export: bool = True) -> RunResult:
    """Run (or resume) an evolution in ``run_dir``.

    Parameters
    ----------
    config : RunConfig
        Ignored on resume except for ``workers``: the run folder's ``config.json`` rules.
    run_dir : path
        The run folder: ``config.json``, ``run.sqlite`` and, at the end, ``best/``.
    resume : bool
        Continue from the last checkpoint; evaluations stored after it are reused.
    progress : callable(str), optional
        Receives one line per generation (default: print to stderr).
    stop_after : int, optional
        Stop (as if killed) after this many generations in this call; for tests.
    export : bool
        Write the final set as STL and PNG into ``run_dir/best``.
    """
    t_start = time.perf_counter()
    run_dir = Path(run_dir)
    say = progress or (lambda s: print(s, file=sys.stderr, flush=True))
    _prepare_dir(run_dir, resume)
    workers = config.workers if config is not None else None
    if resume:
        config = RunConfig.read(run_dir / "config.json")
        if workers:
            config.workers = workers
    if config is None:
        config = RunConfig()
    if not config.objectives:
        config.objectives = tuple(ALGORITHM_DEFAULTS.get(config.algorithm, {}).get(
            "objectives") or DEFAULT_OBJECTIVES)
    objectives = resolve_objectives(config.objectives)
    space = make_space(config.space_name)
    problem = ShapeProblem(space, objectives)
    store = RunStore(run_dir / STORE_NAME)
    if not resume:
        config.write(run_dir / "config.json", {"space": space.to_dict()})
        store.set_meta("status", "running")

    algorithm = record_lineage(build_algorithm(config.algorithm, space, config.to_dict()))
    # pymoo counts the initial population as a generation; the papers count the rounds of
    # children after it ("10 generations" of a (1 + 100) EP is 10 x 100 children). The
    # initial population is stored as generation 0 and ``generations`` rounds follow.
    algorithm.setup(problem, termination=("n_gen", config.generations + 1), seed=config.seed,
                    verbose=False)
    generation, hv_norm = -1, None
    ck = store.last_checkpoint() if resume else None
    if ck is not None:
        generation, algorithm, summary = ck
        hv_norm = summary.get("hv_norm")
    evaluator = Evaluator(space, measures_for(config, objectives), workers=config.workers,
                          resolution=config.resolution, render_size=config.render_size,
                          views=config.views)
    for row in store.computed():  # a resumed run never evaluates a genome twice
        evaluator.cache[row["key"]] = Evaluation(row["genome"], row["valid"], row["reason"],
                                                 row["measures"], row["reasons"],
                                                 row["seconds"])
    done_here = 0
    say(f"starting {config.workers} evaluation worker(s); the first generation's line "
        f"follows once its {config.pop} shapes are scored")
    try:
        while algorithm.has_next():
            generation += 1
            t0 = time.perf_counter()
            pop = algorithm.ask()
            genomes = [space.to_genome(x) for x in pop.get("X")]
            parents = parent_keys(pop, space)
            computed_before = evaluator.n_computed

            def keep(i, ev, reused, _g=generation, _genomes=genomes, _parents=parents):
                store.add_evaluation(_g, i, genome_key(_genomes[i]), ev, None, reused,
                                     parents=_parents[i])
                if not reused:
                    store.commit()  # each new evaluation is durable at once

            evals = evaluator.evaluate(genomes, on_result=keep)
            F, G, why = objective_matrix(objectives, evals)
            for i in range(len(evals)):
                store.set_objectives(generation, i,
                                     None if G[i, 0] > 0 else [float(v) for v in F[i]], why[i])
            PymooEvaluator().eval(StaticProblem(problem, F=F, G=G), pop)
            algorithm.tell(infills=pop)
            if hv_norm is None and (G[:, 0] <= 0).any():
                Ff = F[G[:, 0] <= 0]
                hv_norm = [Ff.min(axis=0).tolist(), Ff.max(axis=0).tolist()]
            opt = algorithm.opt if algorithm.opt is not None else algorithm.pop
            summary = _summary(objectives, opt.get("F"), opt.get("G"), hv_norm)
            summary["hv_norm"] = hv_norm
            n_new = evaluator.n_computed - computed_before
            dt = time.perf_counter() - t0
            distinct = len({genome_key(g) for g in genomes})
            summary.update(evals=len(evals), computed=n_new, distinct=distinct, seconds=dt)
            store.save_checkpoint(generation, algorithm, store.count(), summary)
            best = "  ".join(f"{k}={v:.4g}" for k, v in summary["best"].items())
            hv = f"  hv={summary['hv']:.4f}" if summary["hv"] is not None else ""
            rate = n_new / dt if dt > 0 else math.inf
            say(f"gen {generation:>3}/{config.generations}  evals {len(evals):>4} "
                f"(distinct {distinct:>4}, new {n_new:>4}, {rate:5.1f}/s)  "
                f"invalid {int((G[:, 0] > 0).sum()):>3}  "
                f"best {best or '-'}{hv}")
            done_here += 1
            if stop_after is not None and done_here >= stop_after and algorithm.has_next():
                raise _Stopped()
    except _Stopped:
        evaluator.close()
        n_evals, n_invalid = store.count(), store.count_infeasible()
        store.close()
        return RunResult(run_dir, generation, n_evals, evaluator.n_computed, n_invalid, [],
                         time.perf_counter() - t_start)
    finally:
        evaluator.close()

    front = _final_set(algorithm, space, objectives, evaluator)
    store.set_meta("status", "complete")
    store.set_meta("front", front)
    n_evals = store.count()
    n_invalid = store.count_infeasible()
    store.close()
    if export:
        from .export import export_front

        say(f"exporting the final set to {run_dir / 'best'}: STL, 3MF and pictures of "
            f"{len(front)} shapes")
        export_front(run_dir, space, front, resolution=max(config.resolution, 96),
                     progress=lambda i, n: say(f"  exported {i}/{n}") if i % 5 == 0 or i == n
                     else None)
    atomic_write(run_dir / "summary.json", json.dumps(
        {"generations": generation, "evaluations": n_evals, "invalid": n_invalid,
         "front": front}, indent=2))
    return RunResult(run_dir, generation, n_evals, evaluator.n_computed, n_invalid, front,
                     time.perf_counter() - t_start)


class _Stopped(Exception):
    pass


def _final_set(algorithm, space, objectives, evaluator) -> list[dict]:
    """The Pareto set (or the best, for one objective), feasible members only."""
    opt = algorithm.opt
    out = []
    if opt is None:
        return out
    for ind in opt:
        if ind.get("CV") is not None and float(np.ravel(ind.get("CV"))[0]) > 0:
            continue
        g = space.to_genome(ind.get("X"))
        ev = evaluator.cache.get(genome_key(g))
        out.append({"genome": g, "measures": ev.measures if ev else {},
                    "objectives": {o.name: float(o.from_minimized(f))
                                   for o, f in zip(objectives, ind.get("F"), strict=True)}})
    # Stable order: by the first objective, best first.
    out.sort(key=lambda r: [objectives[0].to_minimize(r["objectives"][objectives[0].name])])
    return out
