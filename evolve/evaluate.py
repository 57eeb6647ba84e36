"""Evaluating genomes: mesh, render and measure, in-process or in spawned workers.

Batches run on a :mod:`gielis.parallel` executor started once per evaluator: each worker
keeps one renderer for its lifetime (:func:`gielis.aesthetics.score_shape` renders with
the per-process renderer) and returns plain numbers, never meshes or images (pickling depth
stacks back costs more than it saves). What every task needs (the parameter space, the
measures, the render settings) travels once per worker as the map's context; a task is
one genome. Identical genomes are evaluated once per run: results are cached by genome.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import gielis.aesthetics as aesthetics
from gielis.aesthetics import POLICY_CANDIDATE, ScoringPolicy
from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE
from gielis.parallel import Executor, make_executor
from gielis.shapes.errors import GielisError
from gielis.shapes.sampling import resolution_for
from gielis.shapes.spaces import genome_key

__all__ = ["Evaluation", "EvalContext", "evaluate_genome", "mesh_and_score", "GenomeEvaluator",
           "genome_key", "CRASH_REASON"]

#: Why a genome is infeasible when evaluating it kills its worker twice (a crash in a C
#: library); how the worker died follows in brackets.
CRASH_REASON = "the worker process crashed while evaluating this genome"
#: Genomes in flight or done but not yet yielded: more than any generation holds.
_WINDOW = 100_000


@dataclass
class Evaluation:
    """What one genome scored: every requested measure, or why it is invalid."""

    genome: dict
    valid: bool
    reason: str | None = None
    measures: dict[str, float] = field(default_factory=dict)
    reasons: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0

    def to_dict(self) -> dict:
        """Return the evaluation as plain data (what a worker sends back)."""
        return {"genome": self.genome, "valid": self.valid, "reason": self.reason,
                "measures": self.measures, "reasons": self.reasons, "seconds": self.seconds}


@functools.cache
def _needs_mesh(measures: tuple[str, ...]) -> bool:
    return any({"mesh", "views"} & set(aesthetics.get(m).needs) for m in measures)


def evaluate_genome(space, genome: dict, measures: tuple[str, ...], resolution: int = 0,
                    render_size: int = VIEW_SIZE, views: str = VIEW_SET, *,
                    policy: ScoringPolicy | None = None,
                    options: dict | None = None, gate: tuple[str, ...] = ()) -> Evaluation:
    """Mesh ``genome`` in ``space`` and score it; an invalid shape is a result, not an error.

    The shape is meshed and scored as :data:`gielis.aesthetics.POLICY_CANDIDATE` says
    (:func:`gielis.aesthetics.shape_mesh`, :func:`gielis.aesthetics.score_shape`): a
    measure that fails on it is NaN with the reason, and the genome is infeasible only if
    an objective reads that NaN.

    Parameters
    ----------
    space : gielis.ParameterSpace
        The space the genome belongs to (its kind says how to mesh it).
    genome : dict
        Gene name -> value.
    measures : tuple of str
        Registry measure names to compute.
    resolution : int
        0 meshes each genome as its one mesh (:func:`gielis.shapes.mesh_for`: the mesh its
        pictures and print files are made of); N > 0 on a fixed N x N grid (supershapes; a
        donut has its own). The views draw that same mesh, as its exported file's do.
    render_size, views : int, str
        Render settings for the measures that need views (the policy's ``view_size`` and
        ``view_set``).
    policy : ScoringPolicy, optional
        The whole policy instead (``render_size`` and ``views`` are then ignored).
    options : dict, optional
        Keyword options per measure (as :func:`gielis.aesthetics.score_shape` takes them).
    gate : tuple of str, optional
        The run's required outputs: when the shape fails one, its other measures are not
        scored (:func:`gielis.aesthetics.score_shape`'s ``gate``); it is infeasible anyway.

    Returns
    -------
    Evaluation
        ``valid`` False with the reason when the shape cannot be meshed.
    """
    if policy is None:
        policy = POLICY_CANDIDATE.replace(view_size=render_size, view_set=views)
    return mesh_and_score(space, genome, measures, resolution, policy=policy,
                          options=options, gate=gate)[0]


def mesh_and_score(space, genome: dict, measures: tuple[str, ...], resolution: int = 0, *,
                   policy: ScoringPolicy = POLICY_CANDIDATE, keep_mesh: bool = False,
                   options: dict | None = None, gate: tuple[str, ...] = ()):
    """:func:`evaluate_genome` under ``policy``, and the mesh it scored (for pictures).

    Parameters
    ----------
    space, genome, measures, resolution
        As for :func:`evaluate_genome`.
    policy : ScoringPolicy
        The scoring policy (:data:`gielis.aesthetics.POLICY_CANDIDATE` or a copy).
    keep_mesh : bool
        Mesh the shape even when only formula measures are asked for (they need no mesh).
    options : dict, optional
        Keyword options per measure.
    gate : tuple of str, optional
        As for :func:`evaluate_genome`.

    Returns
    -------
    evaluation : Evaluation
    mesh : trimesh.Trimesh or None
        None when the genome could not be meshed or no mesh was needed.
    """
    t0 = time.perf_counter()
    try:
        shape = space.shape(genome)
        # resolution 0: the genome's one mesh, converged to the print tolerance
        if keep_mesh or _needs_mesh(tuple(measures)) or not hasattr(shape, "check"):
            mesh = aesthetics.shape_mesh(shape, policy, resolution)
        else:  # formula measures only: the same validity, without the mesh (12x cheaper)
            mesh = None
            shape.check(resolution or resolution_for(shape))
    except GielisError as e:
        return Evaluation(genome, False, str(e), seconds=time.perf_counter() - t0), None
    scores = aesthetics.score_shape(mesh, genome=genome, measures=list(measures), policy=policy,
                                    options=options, gate=gate)
    values = {k: float(v) for k, v in scores.items()}
    return Evaluation(genome, True, None, values, dict(scores.reasons),
                      time.perf_counter() - t0), mesh


@dataclass(frozen=True)
class EvalContext:
    """What every evaluation of one run shares: sent once to each worker, not per genome.

    Parameters
    ----------
    space : gielis.ParameterSpace
    measures : tuple of str
    resolution, render_size : int
    views : str
    options : dict
        Keyword options per measure.
    gate : tuple of str
        The run's required outputs (see :func:`evaluate_genome`).
    """

    space: object
    measures: tuple[str, ...]
    resolution: int
    render_size: int
    views: str
    options: dict = field(default_factory=dict)
    gate: tuple[str, ...] = ()


def evaluate_task(ctx: EvalContext, genome: dict) -> dict:
    """Evaluate one genome as a worker task: :func:`evaluate_genome` as a plain dict.

    Parameters
    ----------
    ctx : EvalContext
        The run's shared settings.
    genome : dict
        The genome to evaluate.
    """
    return evaluate_genome(ctx.space, genome, ctx.measures, ctx.resolution, ctx.render_size,
                           ctx.views, options=ctx.options, gate=ctx.gate).to_dict()


def _crashed(genome: dict, how: str) -> dict:
    return Evaluation(genome, False, f"{CRASH_REASON} ({how})").to_dict()


class GenomeEvaluator:
    """Evaluates batches of genomes with a cache and an optional pool of spawned workers.

    Named so as not to be taken for pymoo's ``Evaluator``, which the run loop also uses.

    Parameters
    ----------
    space : gielis.ParameterSpace
    measures : tuple of str
        The measure names to compute (those the objectives need, plus any extras).
    workers : int
        1 evaluates in this process; more starts that many spawned workers once, on first
        use, kept until :meth:`close`.
    resolution, render_size, views
        Mesh and render settings (see :func:`evaluate_genome`).
    options : dict, optional
        Keyword options per measure.
    gate : tuple of str, optional
        Required outputs: a genome failing one is not scored further (see
        :func:`evaluate_genome`).
    task : callable, optional
        Stand-in for :func:`evaluate_task`, ``task(ctx, genome) -> dict``; module-level, so
        spawned workers can unpickle it.
    """

    def __init__(self, space, measures, *, workers: int = 1, resolution: int = 0,
                 render_size: int = VIEW_SIZE, views: str = VIEW_SET, options: dict | None = None,
                 gate: tuple[str, ...] = (),
                 task: Callable[[EvalContext, dict], dict] | None = None):
        self.space = space
        self.measures = tuple(measures)
        self.workers = max(1, int(workers))
        self.resolution = int(resolution)
        self.render_size = int(render_size)
        self.views = views
        self.cache: dict[str, Evaluation] = {}
        self.options = dict(options or {})
        self._context = EvalContext(space, self.measures, self.resolution, self.render_size,
                                    views, self.options, tuple(gate))
        self._executor: Executor | None = None
        self._in_process = make_executor(1)
        self._task = task or evaluate_task
        self.n_computed = 0

    def evaluate(self, genomes: list[dict],
                 on_result: Callable[[int, Evaluation, bool], None] | None = None
                 ) -> list[Evaluation]:
        """Evaluate ``genomes`` in order, each distinct one once.

        Parameters
        ----------
        genomes : list of dict
            The genomes of one generation.
        on_result : callable, optional
            ``on_result(i, evaluation, reused)``, called as each one is known (cached ones
            first), so a caller can store them as they come.
        """
        results: list[Evaluation | None] = [None] * len(genomes)
        todo: dict[str, list[int]] = {}
        for i, g in enumerate(genomes):
            k = genome_key(g)
            if k in self.cache:
                results[i] = self.cache[k]
                if on_result:
                    on_result(i, results[i], True)
            else:
                todo.setdefault(k, []).append(i)
        if todo:
            for k, ev in zip(todo, self._compute([genomes[ix[0]] for ix in todo.values()]),
                             strict=True):
                self.cache[k] = ev
                self.n_computed += 1
                for n, i in enumerate(todo[k]):
                    results[i] = ev
                    if on_result:
                        on_result(i, ev, n > 0)
        return results  # type: ignore[return-value]

    def pool(self) -> Executor:
        """Return the evaluator's executor (started on first use): the run's worker pool.

        Other work of the run (exporting its final set) runs on the same workers, which
        already hold a renderer each.
        """
        if self.workers == 1:
            return self._in_process
        if self._executor is None:
            # A generation is used whole: no task waits for a slow one before it.
            self._executor = make_executor(self.workers, window=_WINDOW)
        return self._executor

    def _compute(self, genomes: list[dict]) -> Iterable[Evaluation]:
        # one genome: not worth a round trip to a worker
        ex = self._in_process if len(genomes) == 1 else self.pool()
        for d in ex.map(self._task, genomes, context=self._context, on_crash=_crashed):
            yield Evaluation(**d)

    def close(self) -> None:
        """End the worker processes, if any were started."""
        if self._executor is not None:
            self._executor.close()
            self._executor = None

    def __enter__(self) -> GenomeEvaluator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
