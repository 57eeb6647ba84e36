"""``scripts/ensure-debs.sh`` waits for the package manager's lock, for a bounded time.

apt and dpkg hold fcntl locks; here a process holds one (fcntl, as they do) on a file
the script is pointed at (``GIELIS_APT_LOCKS``), and a stand-in ``apt-get`` records
that it ran instead of installing anything.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "ensure-debs.sh"
HOLD = """
import fcntl, os, sys, time
fd = os.open(sys.argv[1], os.O_RDWR | os.O_CREAT)
fcntl.lockf(fd, fcntl.LOCK_EX)
print("held", flush=True)
time.sleep(float(sys.argv[2]))
"""

pytestmark = pytest.mark.skipif(os.geteuid() != 0, reason="the wait is the root path")


def _run(tmp_path, wait: int) -> tuple[subprocess.CompletedProcess, float]:
    fake = tmp_path / "apt-get"
    fake.write_text(f"#!/bin/sh\necho \"$@\" >> {tmp_path / 'ran'}\n")
    fake.chmod(0o755)
    env = dict(os.environ, GIELIS_APT_LOCKS=str(tmp_path / "lock"),
               GIELIS_APT_WAIT=str(wait), GIELIS_APT_GET=str(fake))
    t0 = time.monotonic()
    r = subprocess.run(["bash", str(SCRIPT), "gielis-no-such-package"], env=env,
                       capture_output=True, text=True, timeout=60)
    return r, time.monotonic() - t0


def _holder(tmp_path, seconds: float) -> subprocess.Popen:
    p = subprocess.Popen([sys.executable, "-c", HOLD, str(tmp_path / "lock"), str(seconds)],
                         stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "held"
    return p


def test_a_held_lock_is_waited_for_then_given_up_with_one_line(tmp_path):
    p = _holder(tmp_path, 30)
    try:
        r, took = _run(tmp_path, wait=2)
    finally:
        p.kill()
    assert r.returncode == 1
    assert "Waiting for another apt-get or dpkg to finish" in r.stderr
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("Gave up after ") and "waiting for the package manager" in last
    assert str(tmp_path / "lock") in last
    assert not (tmp_path / "ran").exists() and 2 <= took < 20


def test_a_lock_released_in_time_lets_the_install_go_on(tmp_path):
    p = _holder(tmp_path, 2)
    try:
        r, _ = _run(tmp_path, wait=30)
    finally:
        p.kill()
    assert r.returncode == 0, r.stderr
    assert "Waiting for" in r.stderr and "The package manager is free after" in r.stderr
    ran = (tmp_path / "ran").read_text().splitlines()
    assert ran[0].endswith("update -qq") and "gielis-no-such-package" in ran[1]
    assert "DPkg::Lock::Timeout=30" in ran[1]


def test_no_lock_no_wait(tmp_path):
    r, _ = _run(tmp_path, wait=30)
    assert r.returncode == 0 and "Waiting" not in r.stderr
