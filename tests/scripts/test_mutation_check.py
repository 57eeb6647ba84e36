"""``scripts/mutation_check.py`` stays runnable as the code changes: every mutant's code is
found exactly once in its file, and every test it names exists.

Bug guarded: a refactoring that moves the mutated line (the script then stops at that
mutant) or renames a guarding test (pytest runs nothing, and the mutant reads as survived)
unseen until someone runs the slow check. The check itself (about 25 minutes) is not run here.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _mutants() -> dict:
    spec = importlib.util.spec_from_file_location("mutation_check",
                                                  ROOT / "scripts" / "mutation_check.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.MUTANTS


MUTANTS = _mutants()


@pytest.mark.parametrize("name", sorted(MUTANTS))
def test_each_mutant_applies_and_names_tests_that_exist(name):
    rel, code, bug, tests, what = MUTANTS[name]
    text = (ROOT / rel).read_text()
    codes, bugs = ((code,), (bug,)) if isinstance(code, str) else (code, bug)
    assert len(codes) == len(bugs) and what
    for c, b in zip(codes, bugs, strict=True):
        assert text.count(c) == 1, (name, rel, c)
        assert c != b
    assert tests
    for t in tests:
        path, _, node = t.partition("::")
        assert (ROOT / path).is_file(), (name, path)
        if node:
            func = node.split("[")[0]
            assert re.search(rf"^def {re.escape(func)}\(", (ROOT / path).read_text(),
                             re.MULTILINE), (name, t)
