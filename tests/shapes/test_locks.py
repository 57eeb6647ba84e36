"""One writer at a time: the lock names its holder and dies with it (``kill -9`` too)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from gielis.shapes.errors import BusyError
from gielis.shapes.locks import lock_file, lock_folder

HOLD = """
import sys, time
from gielis.shapes.locks import lock_file, lock_folder
lock = (lock_folder if sys.argv[1] == "folder" else lock_file)(sys.argv[2])
print("held", flush=True)
time.sleep(120)
"""


def _holder(kind, path):
    p = subprocess.Popen([sys.executable, "-c", HOLD, kind, str(path)],
                         stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "held"
    return p


@pytest.mark.parametrize("kind", ["folder", "file"])
def test_a_second_writer_is_refused_naming_the_holder_until_it_is_killed(tmp_path, kind):
    target = tmp_path / ("run" if kind == "folder" else "scores.json")
    if kind == "folder":
        target.mkdir()
    take = lock_folder if kind == "folder" else lock_file
    p = _holder(kind, target)
    try:
        with pytest.raises(BusyError) as e:
            take(target)
        assert e.value.pid == p.pid
        assert f"{target} is being written by process {p.pid} (" in str(e.value)
        assert "\n" not in str(e.value)
    finally:
        p.send_signal(signal.SIGKILL)
        p.wait()
    with take(target) as lock:  # the kernel dropped the dead holder's lock
        assert lock.held
    if kind == "file":
        assert not (tmp_path / ".scores.json.lock").exists()  # nothing left beside the file


def test_a_lock_is_released_and_can_be_taken_again_in_one_process(tmp_path):
    a = lock_file(tmp_path / "o.json")
    with pytest.raises(BusyError):
        lock_file(tmp_path / "o.json")
    a.release()
    a.release()  # twice is harmless
    b = lock_file(tmp_path / "o.json")
    assert b.held
    b.release()


def test_the_lock_is_not_inherited_by_child_processes(tmp_path):
    """A worker the writer started must not keep the lock after the writer dies."""
    code = ("import subprocess, sys, time\n"
            "from gielis.shapes.locks import lock_folder\n"
            "l = lock_folder(sys.argv[1])\n"
            "c = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'])\n"
            "print(c.pid, flush=True)\n"
            "time.sleep(60)\n")
    p = subprocess.Popen([sys.executable, "-c", code, str(tmp_path)], stdout=subprocess.PIPE,
                         text=True)
    child = int(p.stdout.readline())
    try:
        p.send_signal(signal.SIGKILL)
        p.wait()
        deadline = time.monotonic() + 10
        while True:
            try:
                lock_folder(tmp_path).release()
                break
            except BusyError:
                assert time.monotonic() < deadline, "the child process kept the lock"
                time.sleep(0.1)
    finally:
        os.kill(child, signal.SIGKILL)
