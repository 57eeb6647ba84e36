"""Install the folders listed once in ``gielis.FLOORS`` as ``gielis.<folder>``.

Everything else about the distribution is in pyproject.toml; only the package list and
its folders come from here, read (not imported) from ``gielis/__init__.py`` so the list is
written once.
"""

import ast
from pathlib import Path

from setuptools import setup


def _floors() -> dict[str, int]:
    tree = ast.parse((Path(__file__).parent / "gielis" / "__init__.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == "FLOORS"
                                                for t in node.targets):
            return ast.literal_eval(node.value)
    raise RuntimeError("gielis/__init__.py defines no FLOORS")


_PACKAGES = list(_floors())
setup(packages=["gielis", *(f"gielis.{p}" for p in _PACKAGES)],
      package_dir={"gielis": "gielis", **{f"gielis.{p}": p for p in _PACKAGES}})
