"""Every docstring example in the installed packages runs and holds.

The modules are imported by their installed names (``gielis.render.renderer``), never as
the repository's top-level folders, so each module is loaded once, as users load it.
"""

import doctest
import importlib
import pkgutil
import re
from pathlib import Path

import pytest

import gielis

PACKAGES = [f"gielis.{p}" for p in gielis.FLOORS]  # every subpackage: the one list


def _modules():
    names = ["gielis"]
    for pkg_name in PACKAGES:
        pkg = importlib.import_module(pkg_name)
        names.append(pkg_name)
        names += [m.name for m in pkgutil.walk_packages(pkg.__path__, pkg_name + ".")
                  if not m.name.endswith("__main__")]
    return names


@pytest.mark.parametrize("name", _modules())
def test_docstring_examples(name):
    mod = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for t in finder.find(mod, name, globs={**vars(mod)}):
        runner.run(t)
    res = runner.summarize(verbose=False)
    assert res.failed == 0, f"{res.failed} of {res.attempted} examples in {name} failed"


def test_the_examples_are_found():
    """Every ``>>>`` line in the packages' sources is an example doctest finds and runs.

    Bug guarded: a package or module left out of the list (the doctests of parallel and
    interactive never ran), or examples doctest cannot see (in a function it does not
    reach); the old check asked for 26 where 128 existed.
    """
    assert gielis.__version__
    n, files = 0, set()
    for name in _modules():
        mod = importlib.import_module(name)
        n += sum(len(t.examples) for t in doctest.DocTestFinder().find(mod, name))
        files.add(mod.__file__)
    written = sum(len(re.findall(r"^\s*>>> ", Path(f).read_text(), re.M)) for f in files)
    assert n == written and n > 150
