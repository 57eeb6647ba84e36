"""Evaluating genomes: mesh, render and measure, in a pool of spawned workers.

Each worker keeps one renderer for its lifetime (``aesthetics.score`` uses the
per-process renderer) and returns plain numbers, never meshes or images: pickling depth
stacks back costs more than it saves (DESIGN.md). Identical genomes are evaluated once
per run: results are cached by genome.
"""

from __future__ import annotations

import multiprocessing as mp
import time
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field

from gielis.shapes.spaces import genome_key

__all__ = ["Evaluation", "evaluate_genome", "Evaluator", "genome_key", "CRASH_REASON"]

#: Why a genome is infeasible when evaluating it kills its worker (a crash in a C library).
CRASH_REASON = "the worker process crashed while evaluating this genome"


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
        return {"genome": self.genome, "valid": self.valid, "reason": self.reason,
                "measures": self.measures, "reasons": self.reasons, "seconds": self.seconds}


def evaluate_genome(space, genome: dict, measures: tuple[str, ...], resolution: int = 64,
                    render_size: int = 128, views: str = "fibonacci-42") -> Evaluation:
    """Mesh ``genome`` in ``space`` and score it; an invalid shape is a result, not an error."""
    import gielis.aesthetics as aesthetics
    from gielis.shapes.errors import GielisError

    t0 = time.perf_counter()
    try:
        shape = space.shape(genome)
        mesh = shape.mesh(resolution)
    except GielisError as e:
        return Evaluation(genome, False, str(e), seconds=time.perf_counter() - t0)
    try:
        viewset = None
        if any("views" in aesthetics.get(m).needs for m in measures):
            import gielis.render as render
            viewset = render.get_renderer(render_size, views).render(
                mesh, channels=("silhouette", "depth"))
        scores = aesthetics.score(mesh, views=viewset, genome=genome, measures=list(measures),
                                  explain=True)
    except Exception as e:  # a measure crashing on one odd shape must not end a run
        reason = f"scoring failed: {type(e).__name__}: {str(e).splitlines()[0][:160]}"
        return Evaluation(genome, False, reason, seconds=time.perf_counter() - t0)
    values = {k: float(v) for k, v in scores.items()}
    reasons = dict(getattr(scores, "reasons", {}) or {})
    return Evaluation(genome, True, None, values, reasons, time.perf_counter() - t0)


def _worker_task(args) -> dict:
    space_json, genome, measures, resolution, size, views = args
    from gielis.shapes.spaces import ParameterSpace

    space = _SPACES.get(space_json)
    if space is None:
        space = _SPACES[space_json] = ParameterSpace.from_json(space_json)
    return evaluate_genome(space, genome, measures, resolution, size, views).to_dict()


_SPACES: dict = {}


class Evaluator:
    """Evaluates batches of genomes with a cache and an optional pool of spawned workers.

    Parameters
    ----------
    space : gielis.ParameterSpace
    measures : tuple of str
        The measure names to compute (those the objectives need, plus any extras).
    workers : int
        1 evaluates in this process; more starts a ``spawn`` pool once, on first use.
    """

    def __init__(self, space, measures, *, workers: int = 1, resolution: int = 64,
                 render_size: int = 128, views: str = "fibonacci-42", task=None):
        self.space = space
        self.measures = tuple(measures)
        self.workers = max(1, int(workers))
        self.resolution = int(resolution)
        self.render_size = int(render_size)
        self.views = views
        self.cache: dict[str, Evaluation] = {}
        self._pool: ProcessPoolExecutor | None = None
        self._task = task or _worker_task  # module-level, so spawned workers can unpickle it
        self.n_computed = 0

    def _pool_get(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(self.workers, mp_context=mp.get_context("spawn"))
        return self._pool

    def evaluate(self, genomes: list[dict],
                 on_result: Callable[[int, Evaluation, bool], None] | None = None
                 ) -> list[Evaluation]:
        """Evaluate ``genomes`` in order; ``on_result(i, evaluation, reused)`` is called as
        each one is known (cached ones first), so a caller can store them as they come.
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

    def _compute(self, genomes: list[dict]) -> Iterable[Evaluation]:
        if self.workers == 1 or len(genomes) == 1:
            for g in genomes:
                yield evaluate_genome(self.space, g, self.measures, self.resolution,
                                      self.render_size, self.views)
            return
        from gielis.render import worker_environment

        sj = self.space.to_json()
        tasks = [(sj, g, self.measures, self.resolution, self.render_size, self.views)
                 for g in genomes]
        with worker_environment():  # the pool starts (and restarts) processes on submit
            yield from self._compute_in_pool(tasks)

    def _compute_in_pool(self, tasks: list) -> Iterable[Evaluation]:
        i = 0
        while i < len(tasks):
            futures = [self._pool_get().submit(self._task, t) for t in tasks[i:]]
            try:
                for f in futures:
                    yield Evaluation(**f.result())
                    i += 1
            except BrokenProcessPool:
                # A worker died: the first unfinished genome, or one in flight with it. Run
                # that one alone; if it kills its worker again it is the culprit.
                self._reset_pool()
                try:
                    d = self._pool_get().submit(self._task, tasks[i]).result()
                except BrokenProcessPool:
                    self._reset_pool()
                    d = Evaluation(tasks[i][1], False, CRASH_REASON).to_dict()
                yield Evaluation(**d)
                i += 1

    def _reset_pool(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
