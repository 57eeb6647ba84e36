"""Resuming from a damaged run folder ends in one line naming the damaged file, exit code
non-zero, and leaves the folder as it was: never a traceback, never a run that silently
starts over or writes into the damaged store.

Bug guarded: a truncated ``run.sqlite`` (a copy cut short, a full disk) or a hand-edited
``config.json`` reaching the user as a sqlite3/JSON/KeyError traceback, or being replaced.
"""

import json
import shutil

import pytest

from gielis.cli.main import main
from gielis.evolve import RunConfig, run_evolution

from .conftest import FORMULA


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("damaged") / "run"
    run_evolution(RunConfig(algorithm="nsga2", objectives=FORMULA, pop=4, generations=1,
                            seed=2, workers=1, resolution=24), run, export=False)
    return run


def _truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 3])


def _files(run):
    # SQLite's own side files (-wal, -shm) may appear when the store is read
    return {p.name: p.read_bytes() for p in run.iterdir()
            if p.is_file() and not p.name.endswith(("-wal", "-shm"))}


DAMAGE = {
    "run.sqlite cut short": ("run.sqlite", _truncate),
    "run.sqlite empty": ("run.sqlite", lambda p: p.write_bytes(b"")),
    "run.sqlite not a database": ("run.sqlite", lambda p: p.write_bytes(b"x" * 4096)),
    "config.json cut short": ("config.json", _truncate),
    "config.json not an object": ("config.json", lambda p: p.write_text("[1, 2]")),
    "config.json without its config": ("config.json", lambda p: p.write_text(
        json.dumps({k: v for k, v in json.loads(p.read_text()).items() if k != "config"}))),
    "config.json with a bad value": ("config.json", lambda p: p.write_text(json.dumps(
        {**json.loads(p.read_text()),
         "config": {**json.loads(p.read_text())["config"], "pop": "many"}}))),
}


@pytest.mark.parametrize("damage", list(DAMAGE))
def test_resuming_a_damaged_run_is_one_line(finished_run, tmp_path, capsys, damage):
    name, harm = DAMAGE[damage]
    run = tmp_path / "run"
    shutil.copytree(finished_run, run)
    harm(run / name)
    before = _files(run)
    code = main(["evolve", "--resume", str(run), "--generations", "2", "--workers", "1"])
    err = capsys.readouterr().err
    assert code in (1, 2), (code, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert name in lines[0] or str(run) in lines[0], lines[0]
    assert _files(run) == before  # nothing rewritten, nothing added
