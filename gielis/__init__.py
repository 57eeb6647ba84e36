"""gielis: judge 3D shapes by how they look, and evolve better ones.

The packages, bottom to top (each imports only those below it):

- :mod:`gielis.shapes` — superformula shapes, parameter spaces, presets, mesh load/export;
- :mod:`gielis.render` — offscreen multi-view rendering of any mesh;
- :mod:`gielis.aesthetics` — the measures, pure functions behind one ``score`` API;
- :mod:`gielis.filescore` — scoring folders of user mesh files (pools, resume, JSON/CSV);
- :mod:`gielis.evolve` and :mod:`gielis.gallery` — evolution runs and HTML galleries;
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
_SUBPACKAGES = ("shapes", "render", "aesthetics", "filescore", "evolve", "gallery", "cli")

__all__ = [*_SHAPE_NAMES, *_SUBPACKAGES]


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
