"""The interactive run's own tables, in the run folder's ``run.sqlite`` beside the run store.

``ratings`` holds the current rating of each shape (who gave it: ``person``, ``model``
or ``rater``), ``rating_log`` every rating ever given in order (a changed mind is kept),
``generations`` the pymoo algorithm as it stood after asking for each generation, with
that generation's genomes, and ``taste_history`` the learned taste's cross-validated rank
correlation after each generation. Every write commits at once (SQLite WAL), so a rating
survives the browser closing, Ctrl-C or ``kill -9`` the moment it is acknowledged.
"""

from __future__ import annotations

import json
import pickle
import sqlite3
import time
from pathlib import Path

from gielis.evolve.config import ConfigError

__all__ = ["RatingStore", "SOURCES"]

#: Who gave a rating: a person, the learned taste (``--assist``) or a measure (``--rater``).
SOURCES = ("person", "model", "rater")

_SCHEMA = """
CREATE TABLE IF NOT EXISTS ratings (
    generation INTEGER NOT NULL,
    idx        INTEGER NOT NULL,
    rating     INTEGER NOT NULL,
    source     TEXT NOT NULL,
    created    REAL NOT NULL,
    PRIMARY KEY (generation, idx)
);
CREATE TABLE IF NOT EXISTS rating_log (
    id         INTEGER PRIMARY KEY AUTOINCREMENT,
    generation INTEGER NOT NULL,
    idx        INTEGER NOT NULL,
    rating     INTEGER NOT NULL,
    source     TEXT NOT NULL,
    created    REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS generations (
    generation INTEGER PRIMARY KEY,
    state      BLOB NOT NULL,
    genomes    TEXT NOT NULL,
    created    REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS taste_history (
    generation INTEGER PRIMARY KEY,
    n          INTEGER NOT NULL,
    spearman   REAL,
    asked      INTEGER NOT NULL,
    created    REAL NOT NULL
);
"""


class RatingStore:
    """Ratings and generation states of one interactive run.

    Parameters
    ----------
    path : str or Path
        The run's SQLite file (shared with :class:`gielis.evolve.RunStore`).
    """

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.db = sqlite3.connect(str(path), timeout=30)
        self.db.execute("PRAGMA journal_mode=WAL")
        self.db.executescript(_SCHEMA)
        self.db.commit()

    def rate(self, generation: int, idx: int, rating: int, source: str) -> None:
        """Store one rating (replacing that shape's earlier one) and commit it.

        Parameters
        ----------
        generation, idx : int
            The shape.
        rating : int
            1 to 10.
        source : str
            One of :data:`SOURCES`.
        """
        now = time.time()
        with self.db:
            self.db.execute("INSERT OR REPLACE INTO ratings VALUES (?,?,?,?,?)",
                            (generation, idx, int(rating), source, now))
            self.db.execute("INSERT INTO rating_log (generation, idx, rating, source, created)"
                            " VALUES (?,?,?,?,?)", (generation, idx, int(rating), source, now))

    def ratings(self, generation: int | None = None) -> dict[tuple[int, int], tuple[int, str]]:
        """Return ``{(generation, idx): (rating, source)}``, for one generation or all.

        Parameters
        ----------
        generation : int, optional
            Only this generation.
        """
        q, args = "SELECT generation, idx, rating, source FROM ratings", ()
        if generation is not None:
            q, args = q + " WHERE generation = ?", (generation,)
        return {(g, i): (r, s) for g, i, r, s in self.db.execute(q, args)}

    def log(self) -> list[dict]:
        """Every rating given, oldest first."""
        rows = self.db.execute("SELECT generation, idx, rating, source, created FROM "
                               "rating_log ORDER BY id")
        return [{"generation": g, "idx": i, "rating": r, "source": s, "created": c}
                for g, i, r, s, c in rows]

    def save_generation(self, generation: int, state, genomes: list[dict]) -> None:
        """Keep the algorithm as it stood after asking for ``generation``, and its genomes.

        Parameters
        ----------
        generation : int
            The generation asked for.
        state : object
            Anything picklable (the pymoo algorithm and the asked population).
        genomes : list of dict
            The generation's genomes, in order.
        """
        with self.db:
            self.db.execute("INSERT OR REPLACE INTO generations VALUES (?,?,?,?)",
                            (generation, pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL),
                             json.dumps(genomes), time.time()))

    def last_generation(self):
        """Return ``(generation, state, genomes)`` of the newest generation asked, or None.

        Raises
        ------
        gielis.evolve.ConfigError
            Naming ``run_dir``, when the algorithm state names a class this version no
            longer has (a run written by an older gielis).
        """
        row = self.db.execute("SELECT generation, state, genomes FROM generations "
                              "ORDER BY generation DESC LIMIT 1").fetchone()
        if row is None:
            return None
        try:
            state = pickle.loads(row[1])
        except (ModuleNotFoundError, AttributeError) as e:
            raise ConfigError("run_dir", f"{self.path.parent} was written by an older "
                              f"gielis whose algorithm state this one cannot read ({e}); "
                              "start a new run") from None
        return row[0], state, json.loads(row[2])

    def genomes(self, generation: int) -> list[dict]:
        """Return the genomes of one generation asked for ([] when unknown).

        Parameters
        ----------
        generation : int
            The generation.
        """
        row = self.db.execute("SELECT genomes FROM generations WHERE generation = ?",
                              (generation,)).fetchone()
        return [] if row is None else json.loads(row[0])

    def save_taste(self, generation: int, n: int, spearman: float | None, asked: int) -> None:
        """Record the learned taste's figures after ``generation``.

        Parameters
        ----------
        generation : int
            The generation just told.
        n : int
            Ratings it learned from.
        spearman : float or None
            Its cross-validated rank correlation.
        asked : int
            Ratings asked of the person (or rater) so far.
        """
        with self.db:
            self.db.execute("INSERT OR REPLACE INTO taste_history VALUES (?,?,?,?,?)",
                            (generation, n, spearman, asked, time.time()))

    def taste_history(self) -> list[dict]:
        """Return the learned taste's figures after each generation."""
        rows = self.db.execute("SELECT generation, n, spearman, asked FROM taste_history "
                               "ORDER BY generation")
        return [{"generation": g, "n": n, "spearman": s, "asked": a} for g, n, s, a in rows]

    def close(self) -> None:
        """Close the connection."""
        self.db.close()
