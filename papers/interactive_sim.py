"""Paper 000, Experiment 3: interactive evolution, with a measure standing in for the person.

The paper's setting (§3.3): the donut (15 parameters, 13 evolved, the two Boolean wrap
flags fixed), genes initialized at random, 10 generations, two objectives: the person's
rating of every shape and the number of faces U + V (eq. 4). The paper gives no
population size; ``gielis interactive``'s default 9 (one 3 x 3 page) is used, with its
reading of the objectives (the rating maximized, the faces minimized: a rating must earn
its faces).

Each run is a :class:`gielis.interactive.Session` driven without the browser: a
``--rater`` measure (:class:`gielis.interactive.MeasureRater`) gives every rating through
the same path as a person's (:meth:`~gielis.interactive.Session.rate_with_rater`), once
without and once with ``--assist`` (the learned taste rates the shapes it is sure of),
per seed. The raters: ``faces`` (U + V itself, what the paper's raters preferred; not
among the taste model's features, so the model must learn it from the others) and
``view_complexity`` (one of its features).

Before a generation is rated the run records, in ``RUN/sim-generations.json``, what the
report needs and the run store does not keep: the learned taste's predictions for the
generation (made before its ratings: the honest "ahead" figure), the rater's own rating
of every shape (what the person would have said: with ``--assist`` the model gives some
of the ratings pymoo sees) and the ratings the model gave. A killed run resumes from the
session's store (the taste is then refitted without its warm start, which may move its
later predictions slightly); the session's ``summary.json``, written last, marks a run
finished, and a finished run is never redone.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from gielis.interactive import Session, SessionConfig
from gielis.interactive.session import STORE_NAME
from gielis.shapes.jsonfile import read_json, write_json

from .interactive_report import write_report
from .runs import add_seconds, is_finished, prepare_run_dir, read_seconds, run_pending

__all__ = ["InteractiveSettings", "RATERS", "SimSpec", "SimRun", "run_interactive_sim",
           "run_sims", "ROWS_FILE"]

#: The measures standing in for the person: one the taste model does not read, one it does.
RATERS = ("faces", "view_complexity")
#: Per generation, what the simulated person saw and said (in each run folder).
ROWS_FILE = "sim-generations.json"
_SESSION = SessionConfig()


@dataclass(frozen=True)
class InteractiveSettings:
    """The experiment's size: the paper's (default) or ``--quick``."""

    seeds: int = 5
    generations: int = _SESSION.generations
    pop: int = _SESSION.pop
    raters: tuple[str, ...] = RATERS
    assist_min: int = _SESSION.assist_min
    #: The faces objective's direction. Paper 000 §4.3 says its raters liked more faces but
    #: not which way the second objective points: ``min`` (a rating must earn its faces,
    #: `gielis interactive`'s default) or ``max`` (the objective agrees with the raters).
    faces: str = "min"

    def __post_init__(self):
        if self.faces not in ("min", "max"):
            raise ValueError(f"faces={self.faces!r} is not 'min' or 'max'")

    @classmethod
    def quick(cls, seeds: int | None = None, **kw) -> InteractiveSettings:
        """1 seed × 3 generations × 6 shapes; the taste may assist after 6 ratings (tests)."""
        return cls(seeds=seeds or 1, generations=3, pop=6, assist_min=6, **kw)

    @property
    def milestones(self) -> tuple[int, int, int]:
        """Ratings after which the taste is judged: a third, two thirds and all of a run's.

        30, 60 and 90 at the paper's size (9 shapes × 10 generations).
        """
        n = self.pop * self.generations
        return (n // 3, 2 * n // 3, n)


@dataclass(frozen=True)
class SimSpec:
    """One simulated session: its folder name, rater, assist setting and seed."""

    name: str
    config: SessionConfig
    rater: str
    assist: bool
    seed: int


@dataclass
class SimRun:
    """A finished simulated session as the report reads it."""

    spec: SimSpec
    run_dir: Path
    rows: list[dict]
    summary: dict
    seconds: float | None


def _specs(s: InteractiveSettings) -> list[SimSpec]:
    out = []
    for rater in s.raters:
        for assist in (False, True):
            for seed in range(1, s.seeds + 1):
                cfg = SessionConfig(pop=s.pop, generations=s.generations, seed=seed,
                                    rater=rater, assist=assist, assist_min=s.assist_min,
                                    objectives=("rating", f"faces:{s.faces}"))
                tag = "" if s.faces == "min" else "-facesmax"  # another reading, another run
                name = f"{rater}-{'assist' if assist else 'plain'}{tag}-seed{seed}"
                out.append(SimSpec(name, cfg, rater, assist, seed))
    return out


def _clean(v) -> float | None:
    return float(v) if v is not None and math.isfinite(v) else None


def _observe(s: Session) -> dict:
    """Record what the simulated person sees and says of this generation, before rating."""
    valid = [i for i, sh in enumerate(s.shapes) if sh["valid"]]
    measures = [s.shapes[i]["measures"] for i in valid]
    pred = s.predictions()
    return {"generation": s.generation, "shown": len(s.shapes), "idx": valid,
            "genomes": [s.shapes[i]["genome"] for i in valid],
            "value": [_clean(s.rater.value(m)) for m in measures],
            "rating": s.rater.rate(measures),
            "faces": [_clean(m.get("faces")) for m in measures],
            "predicted": [pred[i] for i in valid] if pred else None,
            "model": {str(i): r for i, (r, src) in s.current_ratings().items()
                      if src == "model"}}


def _read_rows(run_dir: Path) -> list[dict]:
    path = run_dir / ROWS_FILE
    return read_json(path) if path.exists() else []


def _sim_task(task: tuple[str, dict]) -> dict:
    """Run or resume one simulated session (module level: spawned workers import it)."""
    run_dir, cfg = Path(task[0]), SessionConfig.from_dict(task[1])
    if is_finished(run_dir):
        return {"run_dir": str(run_dir), "skipped": True, "seconds": 0.0}
    resume = prepare_run_dir(run_dir, STORE_NAME)
    rows = _read_rows(run_dir) if resume else []
    t0 = time.perf_counter()
    with Session(run_dir, None if resume else cfg, resume=resume, workers=1,
                 gallery=False) as s:
        while not s.finished:
            if all(r["generation"] != s.generation for r in rows):
                rows.append(_observe(s))
                write_json(run_dir / ROWS_FILE, rows, indent=None)
            s.rate_with_rater()
            s.advance()
    seconds = add_seconds(run_dir, time.perf_counter() - t0)
    return {"run_dir": str(run_dir), "skipped": False, "seconds": seconds}


def read_sim(spec: SimSpec, run_dir: Path) -> SimRun:
    """Read a finished simulated session back from its folder."""
    summary = json.loads((run_dir / "summary.json").read_text())
    return SimRun(spec, run_dir, _read_rows(run_dir), summary, read_seconds(run_dir))


def run_sims(specs: list[SimSpec], out: Path, *, workers: int = 1,
             say: Callable[[str], None] | None = None) -> list[SimRun]:
    """Run every simulated session not yet finished under ``out/runs``; read them all back.

    Parameters
    ----------
    specs : list of SimSpec
        The sessions; their names must be distinct.
    out : path
        The experiment folder.
    workers : int
        Sessions at once, one per spawned process (1: one after another in this process).
    say : callable(str), optional
        A progress line per finished session (default: stderr).

    Returns
    -------
    list of SimRun
        The finished sessions, in the order of ``specs`` (one whose worker died is left
        out; the next call resumes it).
    """
    root, _ = run_pending(specs, out, _sim_task, lambda d, s: (str(d), s.config.to_dict()),
                          workers=workers, say=say)
    return [read_sim(s, root / s.name) for s in specs if is_finished(root / s.name)]


def run_interactive_sim(out: Path, *, settings: InteractiveSettings | None = None,
                        workers: int = 1, say=None) -> Path:
    """Run (or resume) Experiment 3 with simulated persons in ``out``; write its report.

    Parameters
    ----------
    out : path
        The experiment folder (run folders in ``out/runs``).
    settings : InteractiveSettings
        The paper's size by default.
    workers : int
        Sessions at once.
    say : callable(str), optional
        Progress lines.

    Returns
    -------
    Path
        ``out/report.md`` (beside it ``gallery.html`` and the plots).
    """
    s = settings or InteractiveSettings()
    out = Path(out)
    specs = _specs(s)
    sims = run_sims(specs, out, workers=workers, say=say)
    done = {r.spec.name for r in sims}
    return write_report(out, s, sims, missing=[p.name for p in specs if p.name not in done])
