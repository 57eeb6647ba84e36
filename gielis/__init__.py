"""gielis: judge 3D shapes by how they look, and evolve better ones.

The packages, bottom to top (each imports only those below it):

- :mod:`gielis.shapes` — superformula shapes, parameter spaces, presets, mesh load/export;
- :mod:`gielis.render` — offscreen multi-view rendering of any mesh;
- :mod:`gielis.parallel` — the one worker pool (spawned processes or a Dask cluster);
- :mod:`gielis.aesthetics` — the measures, pure functions behind one ``score`` API;
- :mod:`gielis.filescore` — scoring folders of user mesh files (pools, resume, JSON/CSV);
- :mod:`gielis.evolve` and :mod:`gielis.gallery` — evolution runs and HTML galleries;
- :mod:`gielis.interactive` — a person (or a measure) rating shapes as they evolve;
- :mod:`gielis.papers` — the papers' experiments rerun;
- :mod:`gielis.cli` — the ``gielis`` command.

The shapes' public names are re-exported here (``gielis.preset``, ``gielis.Supershape``,
...), and each subpackage is an attribute (``gielis.render``). Both are loaded on first use,
so ``import gielis`` (and ``gielis --help``) does not pay for numpy, trimesh or OpenGL.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: The shapes' public names, re-exported from :mod:`gielis.shapes`.
_SHAPE_NAMES = (
    "GielisError", "InvalidShape", "MeshError", "ParameterError",
    "superformula", "Supershape", "GENES", "Donut", "DONUT_GENES",
    "Gene", "ParameterSpace", "RANGE_PRESETS", "space", "supershape_space", "donut_space",
    "genome_key", "atomic_write",
    "PRESETS", "preset", "presets",
    "load_mesh", "export_mesh", "scale_for_print", "EXPORTERS",
)
#: The subpackages, each a folder at the repository root installed as ``gielis.<folder>``, and
#: each one's floor: a package imports only packages on lower floors. The one list of them:
#: ``setup.py`` installs these folders, the lazy attributes below are these names, and the
#: tests (the layering, the docstring examples, docs/ARCHITECTURE.md's table) read it.
FLOORS = {
    "shapes": 0,
    "render": 1,
    "parallel": 2,
    "aesthetics": 2,
    "filescore": 3,
    "evolve": 4,
    "gallery": 5,
    "interactive": 6,
    "papers": 7,
    "cli": 9,
}
_SUBPACKAGES = tuple(FLOORS)

__all__ = ["FLOORS", *_SHAPE_NAMES, *_SUBPACKAGES]


def __getattr__(name: str):
    # PEP 562 lazy attributes: importing a subpackage here on first use keeps the CLI's
    # start-up light; the import graph is still one-way (subpackages never need this).
    if name in _SUBPACKAGES:
        return importlib.import_module(f"gielis.{name}")
    if name in _SHAPE_NAMES:
        return getattr(importlib.import_module("gielis.shapes"), name)
    raise AttributeError(f"module 'gielis' has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), *__all__})
