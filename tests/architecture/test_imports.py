"""Packages import one way only: by their installed names, from wherever pytest starts.

The folders at the repository root are the packages' sources, not packages of their own:
``import render`` from the root would load a second copy of ``gielis.render`` (its own
renderer cache and registries), and a test reaching for the folder skips or misbehaves when
pytest runs from elsewhere.
"""

import subprocess
import sys
from pathlib import Path

import pytest

from gielis import FLOORS

ROOT = Path(__file__).resolve().parents[2]


def test_a_folder_imported_by_its_folder_name_fails_at_once():
    """Bug guarded: ``import render`` from the repository root loading a second copy of the
    package. Each folder fails before any of its modules load, with one line to act on."""
    code = ("import sys\n"
            "for f in sys.argv[1:]:\n"
            "    try:\n"
            "        __import__(f)\n"
            "    except ImportError as e:\n"
            "        print(f, e, sep='|')\n"
            "    else:\n"
            "        print(f, 'imported', sep='|')\n"
            "print('loaded', *sorted({m.split('.')[0] for m in sys.modules} & set(sys.argv)))")
    p = subprocess.run([sys.executable, "-c", code, *FLOORS], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    *lines, loaded = p.stdout.splitlines()
    assert lines == [f"{f}|{f!r} is the folder of gielis.{f}: import gielis.{f} instead"
                     for f in FLOORS]
    assert loaded == "loaded"  # no folder stayed imported, nothing of theirs ran


@pytest.mark.slow
def test_pytest_from_another_directory_runs_the_renderer_tests(tmp_path):
    """Bug guarded: a test fixture importing the folder ``render`` (found only when the
    repository root is the working directory), so ``python -m pytest`` started elsewhere
    skips every renderer-based aesthetics test instead of running it."""
    p = subprocess.run([sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider",
                        str(ROOT / "tests" / "aesthetics" / "test_mirror.py")],
                       cwd=tmp_path, capture_output=True, text=True, timeout=600)
    tail = p.stdout.strip().splitlines()[-1]
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-2000:]
    assert "skipped" not in tail and "passed" in tail, tail
    collected = subprocess.run([sys.executable, "-m", "pytest", "-q", "--collect-only",
                                "-p", "no:cacheprovider", "tests/aesthetics/test_mirror.py"],
                               cwd=ROOT, capture_output=True, text=True, timeout=600).stdout
    assert int(tail.split()[0]) == collected.count("::")  # every test of the file ran
