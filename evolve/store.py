"""The run store: one SQLite file holding every evaluation and a checkpoint per generation.

SQLite in WAL mode commits each write atomically, so a run killed at any instant (even
``kill -9``) leaves the evaluations made so far and the last whole generation's
checkpoint; ``gielis evolve --resume`` continues from there.
"""

from __future__ import annotations

import json
import pickle
import sqlite3
import time
from pathlib import Path

from .config import ConfigError

__all__ = ["RunStore", "STORE_NAME", "check_store"]

STORE_NAME = "run.sqlite"
_KEEP_CHECKPOINTS = 3

_SCHEMA = """
CREATE TABLE IF NOT EXISTS evaluations (
    generation INTEGER NOT NULL,
    idx        INTEGER NOT NULL,
    key        TEXT NOT NULL,
    genome     TEXT NOT NULL,
    measures   TEXT NOT NULL,
    reasons    TEXT NOT NULL,
    objectives TEXT,
    valid      INTEGER NOT NULL,
    reason     TEXT,
    seconds    REAL NOT NULL,
    reused     INTEGER NOT NULL,
    created    REAL NOT NULL,
    PRIMARY KEY (generation, idx)
);
CREATE INDEX IF NOT EXISTS evaluations_key ON evaluations(key);
CREATE TABLE IF NOT EXISTS checkpoints (
    generation INTEGER PRIMARY KEY,
    state      BLOB NOT NULL,
    n_evals    INTEGER NOT NULL,
    summary    TEXT NOT NULL,
    created    REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
"""
#: Added after the first runs: the genome keys of a child's parents (JSON list), NULL for
#: the initial population and for runs made before it (see evolve/lineage.py).
_PARENTS_COLUMN = "ALTER TABLE evaluations ADD COLUMN parents TEXT"


def check_store(path: str | Path) -> None:
    """Refuse a damaged run store before a resume writes into it.

    Opens ``path`` read-only: a file SQLite cannot read, one that fails its quick check, or
    one without the run's tables (an empty file is an empty database) is not resumed.

    Parameters
    ----------
    path : path
        A ``run.sqlite``.

    Raises
    ------
    ConfigError
        Naming the file and what is wrong with it.
    """
    path = Path(path)
    try:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True, timeout=30)
        try:
            ok = db.execute("PRAGMA quick_check").fetchone()[0]
            tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master "
                                               "WHERE type = 'table'")}
        finally:
            db.close()
    except sqlite3.DatabaseError as e:
        ok, tables = str(e), set()
    missing = {"evaluations", "checkpoints", "meta"} - tables
    if ok != "ok" or missing:
        why = ok if ok != "ok" else f"no {', '.join(sorted(missing))} table"
        raise ConfigError("run_dir", f"{path} is damaged or not a run store ({why}); "
                          "restore it from a copy, or start a new run")


class RunStore:
    """Evaluations, checkpoints and run metadata of one run folder."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.db = sqlite3.connect(str(self.path), timeout=30)
        self.db.execute("PRAGMA journal_mode=WAL")
        self.db.execute("PRAGMA synchronous=NORMAL")
        self.db.executescript(_SCHEMA)
        cols = {r[1] for r in self.db.execute("PRAGMA table_info(evaluations)")}
        if "parents" not in cols:
            self.db.execute(_PARENTS_COLUMN)
        self.db.commit()

    # --- evaluations ------------------------------------------------------------------
    def add_evaluation(self, generation: int, idx: int, key: str, ev, objectives,
                       reused: bool, parents: list[str] | None = None) -> None:
        """Record one evaluation (not committed: :meth:`commit` makes it durable).

        Parameters
        ----------
        generation, idx : int
            Where in the run it was asked for.
        key : str
            The genome's key.
        ev : Evaluation
            What it scored.
        objectives : list of float or None
            Its objective values, when already known.
        reused : bool
            Whether the evaluation was computed earlier in the run and reused.
        parents : list of str, optional
            Genome keys of the parents it was bred from (None for the initial population).
        """
        self.db.execute(
            "INSERT OR REPLACE INTO evaluations (generation, idx, key, genome, measures, "
            "reasons, objectives, valid, reason, seconds, reused, created, parents) "
            "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)",
            (generation, idx, key, json.dumps(ev.genome), json.dumps(ev.measures),
             json.dumps(ev.reasons), None if objectives is None else json.dumps(objectives),
             int(ev.valid), ev.reason, float(ev.seconds), int(reused), time.time(),
             None if parents is None else json.dumps(parents)))

    def set_objectives(self, generation: int, idx: int, objectives, reason) -> None:
        """Record an evaluation's objective values (None when infeasible, with why)."""
        self.db.execute("UPDATE evaluations SET objectives = ?, reason = COALESCE(reason, ?) "
                        "WHERE generation = ? AND idx = ?",
                        (None if objectives is None else json.dumps(objectives), reason,
                         generation, idx))

    def commit(self) -> None:
        """Make the writes so far durable."""
        self.db.commit()

    def evaluations(self, generation: int | None = None) -> list[dict]:
        """Return the stored evaluations, in run order.

        Parameters
        ----------
        generation : int, optional
            Only those of this generation.
        """
        q = ("SELECT generation, idx, key, genome, measures, reasons, objectives, valid, reason,"
             " seconds, reused, parents FROM evaluations")
        args: tuple = ()
        if generation is not None:
            q += " WHERE generation = ?"
            args = (generation,)
        rows = self.db.execute(q + " ORDER BY generation, idx", args).fetchall()
        return [{"generation": r[0], "idx": r[1], "key": r[2], "genome": json.loads(r[3]),
                 "measures": json.loads(r[4]), "reasons": json.loads(r[5]),
                 "objectives": None if r[6] is None else json.loads(r[6]), "valid": bool(r[7]),
                 "reason": r[8], "seconds": r[9], "reused": bool(r[10]),
                 "parents": None if r[11] is None else json.loads(r[11])} for r in rows]

    def computed(self) -> list[dict]:
        """One row per distinct genome actually evaluated (not reused), oldest first."""
        return [r for r in self.evaluations() if not r["reused"]]

    def count(self) -> int:
        """Return the number of stored evaluations."""
        return self.db.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0]

    def count_infeasible(self) -> int:
        """Count the evaluations that could not be meshed or scored (no objectives)."""
        return self.db.execute(
            "SELECT COUNT(*) FROM evaluations WHERE objectives IS NULL").fetchone()[0]

    # --- checkpoints -------------------------------------------------------------------
    def save_checkpoint(self, generation: int, algorithm, n_evals: int, summary: dict) -> None:
        """Store the whole algorithm state after ``generation``, and commit.

        In the same transaction as that generation's evaluations; states older than the
        last few are dropped, the per-generation summaries are kept.

        Parameters
        ----------
        generation : int
            The generation just finished.
        algorithm : pymoo Algorithm
            Pickled whole.
        n_evals : int
            Evaluations stored so far.
        summary : dict
            The generation's summary (JSON).
        """
        self.db.execute("INSERT OR REPLACE INTO checkpoints VALUES (?,?,?,?,?)",
                        (generation, pickle.dumps(algorithm, protocol=pickle.HIGHEST_PROTOCOL),
                         n_evals, json.dumps(summary), time.time()))
        # Old states are dropped (they are large); their summaries stay as the run's history.
        self.db.execute("UPDATE checkpoints SET state = x'' WHERE generation <= ?",
                        (generation - _KEEP_CHECKPOINTS,))
        self.db.commit()

    def last_checkpoint(self):
        """Return ``(generation, algorithm, summary)`` of the newest checkpoint, or None."""
        row = self.db.execute("SELECT generation, state, summary FROM checkpoints WHERE "
                              "length(state) > 0 ORDER BY generation DESC LIMIT 1").fetchone()
        if row is None:
            return None
        return row[0], pickle.loads(row[1]), json.loads(row[2])

    def summaries(self) -> list[dict]:
        """Return each checkpointed generation's summary, oldest first."""
        rows = self.db.execute("SELECT generation, summary FROM checkpoints ORDER BY generation")
        return [dict(json.loads(s), generation=g) for g, s in rows]

    # --- metadata ------------------------------------------------------------------------
    def set_meta(self, key: str, value) -> None:
        """Store a run fact (status, final set) as JSON, and commit.

        Parameters
        ----------
        key : str
            Its name.
        value : object
            Any JSON-ready value.
        """
        self.db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, json.dumps(value)))
        self.db.commit()

    def get_meta(self, key: str, default=None):
        """Return a run fact stored by :meth:`set_meta`, or ``default``.

        Parameters
        ----------
        key : str
            Its name.
        default : object
            Returned when the fact is not stored.
        """
        row = self.db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return default if row is None else json.loads(row[0])

    def close(self) -> None:
        """Close the database."""
        self.db.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
