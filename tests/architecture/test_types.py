"""mypy checks a program written against the public API (``public_api_typed.py``).

The packages' folders install as ``gielis.<folder>`` through setuptools' editable import
hook, which type checkers do not follow; the test lays the folders out as the wheel does
(links under a ``gielis/`` in a temporary folder) and points mypy there. Names reached
through the lazy ``gielis.<name>`` attributes (PEP 562, no stubs) are ``Any`` to a checker,
so the program imports each name from its module.

Bug guarded: an annotation that disagrees with what a function returns or takes (a user's
checked program fails), or a checker run that sees no types at all (every name ``Any``,
which passes anything: the deliberate mistake below must be reported).
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from gielis import FLOORS

ROOT = Path(__file__).resolve().parents[2]
PROGRAM = Path(__file__).with_name("public_api_typed.py")


def _mypy(tmp_path, program: Path) -> subprocess.CompletedProcess:
    tree = tmp_path / "tree" / "gielis"
    if not tree.exists():
        tree.mkdir(parents=True)
        for f in (ROOT / "gielis").glob("*.py"):
            (tree / f.name).symlink_to(f)
        for pkg in FLOORS:
            (tree / pkg).symlink_to(ROOT / pkg, target_is_directory=True)
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--ignore-missing-imports", "--follow-imports=silent",
         "--no-color-output", "--cache-dir", str(tmp_path / "cache"), str(program)],
        env={**os.environ, "MYPYPATH": str(tree.parent)}, capture_output=True, text=True,
        timeout=900, cwd=tmp_path)


@pytest.mark.slow
def test_the_public_api_type_checks(tmp_path):
    p = _mypy(tmp_path, PROGRAM)
    assert p.returncode == 0, p.stdout + p.stderr
    wrong = tmp_path / "wrong.py"
    wrong.write_text(PROGRAM.read_text() + "\nnot_a_mesh: int = preset('star')\n")
    p = _mypy(tmp_path, wrong)
    assert p.returncode == 1 and 'has type "Supershape"' in p.stdout, p.stdout + p.stderr
