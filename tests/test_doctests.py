"""Every docstring example in the installed packages runs and holds.

The modules are imported by their installed names (``gielis.render.renderer``), never as
the repository's top-level folders, so each module is loaded once, as users load it.
"""

import doctest
import importlib
import pkgutil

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
    assert gielis.__version__
    n = 0
    for name in _modules():
        mod = importlib.import_module(name)
        n += sum(len(t.examples) for t in doctest.DocTestFinder().find(mod, name))
    assert n >= 26  # the measures' property examples among them
