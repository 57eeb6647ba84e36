"""A run task that kills its process while a marker file exists (for test_runs.py)."""

import os
from pathlib import Path

from gielis.papers import runs

_RUN_TASK = runs._run_task  # the real one, whatever a test patches in later


def run_or_die(task):
    """Die like a crashing C library for the run named in the marker; else run it."""
    marker = Path(task[0]).parent.parent / "die-for"
    if marker.exists() and marker.read_text() == Path(task[0]).name:
        os._exit(139)
    return _RUN_TASK(task)
