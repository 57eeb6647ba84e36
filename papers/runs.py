"""Running an experiment's evolution runs: each in its own run folder, in parallel, resumable.

An experiment is a list of :class:`RunSpec` (a run folder name and a
:class:`gielis.evolve.RunConfig`). :func:`run_all` runs every one that is not finished, one
run per worker process (each run evaluates in its own process, ``workers=1``: the formula
objectives need no rendering), continuing a run that was killed from its last checkpoint
and never redoing a finished one (its ``summary.json`` is the mark). The results are read
back from the run folders, so a report can be rebuilt at any time from what is on disk.
"""

from __future__ import annotations

import json
import math
import shutil
import sqlite3
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from gielis.evolve import RunConfig, run_evolution
from gielis.evolve.store import STORE_NAME
from gielis.parallel import Crashed, make_executor
from gielis.shapes.errors import GielisError
from gielis.shapes.jsonfile import read_json, write_json

__all__ = ["RunSpec", "RunOutcome", "run_all", "run_pending", "is_finished", "read_run",
           "parallel_map", "prepare_run_dir", "add_seconds", "read_seconds",
           "evaluations"]

#: The folder (under the experiment's folder) that holds the run folders.
RUNS_DIR = "runs"
#: A run's own time, written when it finishes (a resumed run's adds to its first part's).
TIMING_FILE = "experiment-seconds.json"
#: Seconds between two progress lines of one run.
PROGRESS_EVERY = 30.0


@dataclass(frozen=True)
class RunSpec:
    """One evolution run of an experiment: its folder name, its configuration, its labels.

    ``labels`` are what the report groups by (range, reading, setting, seed, ...).
    """

    name: str
    config: RunConfig
    labels: tuple[tuple[str, object], ...] = ()
    export: bool = False

    def label(self, key: str, default=None):
        """Return the value of one label."""
        return dict(self.labels).get(key, default)


@dataclass
class RunOutcome:
    """A finished run as the report reads it: its final set and where it lies."""

    spec: RunSpec
    run_dir: Path
    front: list[dict]
    generations: int
    evaluations: int
    invalid: int
    seconds: float | None


def is_finished(run_dir: Path) -> bool:
    """Tell whether a run folder holds a finished run (``summary.json`` is written last)."""
    return (Path(run_dir) / "summary.json").exists()


class _RunProgress:
    """A run's generation lines, prefixed with its name, at most one per ``every`` seconds.

    Runs go on in worker processes, several at once, each for minutes: this keeps the
    terminal alive without a line per generation per run.
    """

    def __init__(self, name: str, every: float = PROGRESS_EVERY):
        self.name, self.every, self.last = name, every, -math.inf

    def __call__(self, line: str) -> None:
        now = time.monotonic()
        if line.startswith("gen") and now - self.last >= self.every:
            self.last = now
            print(f"  {self.name}: {line.split('  best')[0]}", file=sys.stderr, flush=True)


def prepare_run_dir(run_dir: Path, store_name: str = STORE_NAME) -> bool:
    """Tell whether ``run_dir`` holds a run to resume; clear a folder killed before that.

    Parameters
    ----------
    run_dir : Path
        The run's folder.
    store_name : str
        The run store's file name (an evolution's, or an interactive session's).
    """
    resume = (run_dir / "config.json").exists() and (run_dir / store_name).exists()
    if not resume and run_dir.exists():
        shutil.rmtree(run_dir)  # killed before its config was written: nothing to keep
    return resume


def add_seconds(run_dir: Path, seconds: float) -> float:
    """Record a run's time, added to what a killed earlier attempt spent; the total."""
    timing = run_dir / TIMING_FILE
    if timing.exists():  # a resumed run adds to the time it already spent
        seconds += float(read_json(timing).get("seconds", 0.0))
    write_json(timing, {"seconds": seconds})
    return seconds


def read_seconds(run_dir: Path) -> float | None:
    """Return the time :func:`add_seconds` recorded for a run, or None."""
    timing = run_dir / TIMING_FILE
    return read_json(timing)["seconds"] if timing.exists() else None


def _run_task(task: tuple[str, dict, bool]) -> dict:
    """Run or resume one run in this process; module level so spawned workers import it."""
    run_dir, cfg, export = Path(task[0]), RunConfig.from_dict(task[1]), task[2]
    cfg.workers = 1
    if is_finished(run_dir):
        return {"run_dir": str(run_dir), "skipped": True, "seconds": 0.0}
    resume = prepare_run_dir(run_dir)
    result = run_evolution(cfg, run_dir, resume=resume, progress=_RunProgress(run_dir.name),
                           export=export)
    seconds = add_seconds(run_dir, result.seconds)
    return {"run_dir": str(run_dir), "skipped": False, "seconds": seconds}


def parallel_map(fn: Callable, items: list, workers: int) -> Iterable:
    """``map(fn, items)`` on ``workers`` spawned processes (in this one for 1), in order.

    Parameters
    ----------
    fn : callable
        A module-level function (spawned workers import it).
    items : list
        Its arguments, one per task.
    workers : int
        Processes at once.
    """
    if workers <= 1 or len(items) <= 1:
        yield from map(fn, items)
        return
    with make_executor(min(workers, len(items))) as ex:
        yield from ex.map(fn, items)


def run_pending(specs: list, out: Path, task: Callable, make_task: Callable, *,
                workers: int = 1, say: Callable[[str], None] | None = None,
                note: str = "") -> tuple[Path, list[str]]:
    """Run ``task(make_task(root / spec.name, spec))`` for each spec whose run is not finished.

    The scaffolding every experiment shares: distinct names, ``out/runs``, finished runs
    kept, a line per run with an ETA, a run whose process died named (its folder keeps
    what it made; the next call resumes it).

    Parameters
    ----------
    specs : list
        Objects with a ``name`` (the run folder's).
    out : path
        The experiment folder.
    task : callable
        Module-level (spawned workers import it); returns a dict with ``seconds``.
    make_task : callable(Path, spec)
        The task's picklable argument.
    workers : int
        Runs at once, one per spawned process (1: one after another in this process).
    say : callable(str), optional
        Progress lines (default: stderr).
    note : str
        Appended to the "to do" line.

    Returns
    -------
    (Path, list of str)
        The runs folder, and the names of runs whose process died.
    """
    say = say or (lambda s: print(s, file=sys.stderr, flush=True))
    if len({s.name for s in specs}) != len(specs):
        raise GielisError("an experiment names a run twice")
    root = Path(out) / RUNS_DIR
    root.mkdir(parents=True, exist_ok=True)
    todo = [s for s in specs if not is_finished(root / s.name)]
    if len(todo) < len(specs):
        say(f"{len(specs) - len(todo)} of {len(specs)} runs already finished: kept as they are")
    tasks = [make_task(root / s.name, s) for s in todo]
    if tasks:
        say(f"{len(tasks)} run(s) to do, {max(1, min(workers, len(tasks)))} at once{note}")
    t0 = time.monotonic()
    died = []
    results = parallel_map(task, tasks, workers)
    for k, (spec, r) in enumerate(zip(todo, results, strict=True), start=1):
        left = (time.monotonic() - t0) / k * (len(tasks) - k)
        eta = f"; about {_minutes(left)} left" if k < len(tasks) else ""
        if isinstance(r, Crashed):  # its store keeps every whole generation it made
            died.append(spec.name)
            say(f"run {k}/{len(tasks)}: {spec.name}'s process died ({r.how}); the same "
                f"command resumes it{eta}")
            continue
        say(f"run {k}/{len(tasks)} finished: {spec.name} ({r['seconds']:.1f} s){eta}")
    return root, died


def run_all(specs: list[RunSpec], out: Path, *, workers: int = 1,
            say: Callable[[str], None] | None = None) -> list[RunOutcome]:
    """Run every spec not yet finished under ``out/runs``, then read them all back.

    Parameters
    ----------
    specs : list of RunSpec
        The experiment's runs; their names must be distinct.
    out : path
        The experiment folder.
    workers : int
        Runs at once, one per spawned process (1: one after another in this process).
    say : callable(str), optional
        Receives a progress line per finished run (default: stderr).

    Returns
    -------
    list of RunOutcome
        In the order of ``specs``.
    """
    root, died = run_pending(
        specs, out, _run_task, lambda d, s: (str(d), s.config.to_dict(), s.export),
        workers=workers, say=say,
        note=f"; each says how far it is every {PROGRESS_EVERY:.0f} s")
    if died:
        raise GielisError(f"{len(died)} run(s) stopped when their process died "
                          f"({', '.join(died)}); run the same command again to resume them")
    return [read_run(s, root / s.name) for s in specs]


def _minutes(seconds: float) -> str:
    return f"{seconds:.0f} s" if seconds < 120 else f"{seconds / 60:.0f} min"


def read_run(spec: RunSpec, run_dir: Path) -> RunOutcome:
    """Read a finished run's final set and counts from its folder."""
    summary = json.loads((run_dir / "summary.json").read_text())
    return RunOutcome(spec, run_dir, summary.get("front", []), int(summary["generations"]),
                      int(summary["evaluations"]), int(summary["invalid"]),
                      read_seconds(run_dir))


def evaluations(run_dir: Path) -> list[dict]:
    """Return every stored evaluation of a run: generation, measures, objectives.

    Read with a plain query of the columns every version of the run store has, so a
    report can be rebuilt from runs an older gielis made.
    """
    db = sqlite3.connect(f"file:{Path(run_dir) / STORE_NAME}?mode=ro", uri=True)
    try:
        rows = db.execute("SELECT generation, measures, objectives FROM evaluations "
                          "ORDER BY generation, idx").fetchall()
    finally:
        db.close()
    return [{"generation": g, "measures": json.loads(m),
             "objectives": None if o is None else json.loads(o)} for g, m, o in rows]


def code_version() -> str:
    """Return the gielis version and, in a git checkout, its commit (``0.1.0+abc1234``)."""
    import subprocess  # (git, only to stamp results)
    from importlib.metadata import PackageNotFoundError, version  # (as above)

    try:
        v = version("gielis")
    except PackageNotFoundError:
        v = "unknown"
    try:
        sha = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, cwd=Path(__file__).parent, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        sha = ""
    return f"{v}+{sha}" if sha else v


def write_results(out: Path, experiment: str, outcomes: list[RunOutcome], *,
                  settings: dict | None = None, extra: dict | None = None) -> Path:
    """Write ``out/results.json``: every run's seed, settings, final set and the code version.

    The compact record a reader recomputes a report's tables from, committed beside it
    (the run stores are not).

    Parameters
    ----------
    out : path
        The experiment folder.
    experiment : str
        The experiment's name (``gielis experiment NAME``).
    outcomes : list of RunOutcome
        The finished runs.
    settings : dict, optional
        The experiment's size (its settings dataclass as a dict).
    extra : dict, optional
        More top-level entries (an experiment's own measurements).
    """
    import dataclasses  # (only to plain-ify a spec)

    def clean(v):
        if isinstance(v, float) and not math.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, list | tuple):
            return [clean(x) for x in v]
        return v

    version = code_version()
    runs = [{"name": o.spec.name, "labels": dict(o.spec.labels), "seed": o.spec.config.seed,
             "settings": clean(dataclasses.asdict(o.spec.config)),
             "final": [{"genome": m["genome"], "objectives": clean(m.get("objectives", {}))}
                       for m in o.front],
             "generations": o.generations, "evaluations": o.evaluations,
             "invalid": o.invalid, "seconds": o.seconds, "code_version": version}
            for o in outcomes]
    doc = {"experiment": experiment, "code_version": version, "settings": settings or {},
           "runs": runs, **(extra or {})}
    path = Path(out) / "results.json"
    write_json(path, clean(doc))
    return path
