"""gielis.shapes: the bottom floor — superformula shapes, parameter spaces, presets, mesh I/O.

The shapes (:class:`Supershape`, :class:`Donut`), their parameter spaces and the papers'
presets, loading and validating user meshes, and printable export. It imports only numpy,
trimesh and small format libraries; every other gielis package may import it, it imports
none of them.

The names below load on first use (PEP 562), so ``from gielis.shapes.errors import ...``
(which the ``gielis`` command does to start) does not pay for numpy and trimesh.
"""

from __future__ import annotations

if not __name__.startswith("gielis."):  # the folder imported by its folder name: refuse
    # (said here, not imported from gielis: a package imports nothing above itself)
    raise ImportError(f"{__name__!r} is the folder of gielis.{__name__}: "
                      f"import gielis.{__name__} instead")

import importlib
import sys
import types

#: Public name -> the submodule that defines it.
_EXPORTS = {
    "atomic_path": "atomic", "atomic_write": "atomic",
    "read_json": "jsonfile", "write_json": "jsonfile",
    "DONUT_GENES": "donut", "Donut": "donut",
    "BusyError": "errors", "GielisError": "errors", "InvalidShape": "errors",
    "MeshError": "errors",
    "ParameterError": "errors",
    "EXPORTERS": "io", "export_mesh": "io", "load_mesh": "io", "scale_for_print": "io",
    "READERS": "io", "register_exporter": "io", "register_reader": "io",
    "reader_extensions": "io",
    "PRESETS": "presets", "preset": "presets", "presets": "presets",
    "PRINT_SIZE_MM": "printsize", "UNITS": "printsize", "format_size": "printsize",
    "print_scale": "printsize", "likely_units": "printsize", "PLAUSIBLE_MM": "printsize",
    "RANGE_PRESETS": "spaces", "Gene": "spaces", "ParameterSpace": "spaces",
    "donut_space": "spaces", "genome_key": "spaces", "space": "spaces",
    "supershape_space": "spaces",
    "mesh_for": "sampling", "resolution_for": "sampling",
    "superformula": "superformula",
    "GENES": "supershape", "Supershape": "supershape",
}

__all__ = [
    "GielisError", "InvalidShape", "MeshError", "ParameterError",
    "superformula", "Supershape", "GENES", "Donut", "DONUT_GENES",
    "Gene", "ParameterSpace", "genome_key", "RANGE_PRESETS", "space", "supershape_space",
    "donut_space",
    "PRESETS", "preset", "presets", "resolution_for", "mesh_for",
    "load_mesh", "export_mesh", "scale_for_print", "EXPORTERS", "register_exporter", "READERS",
    "register_reader", "reader_extensions", "atomic_write", "atomic_path",
    "PRINT_SIZE_MM", "UNITS", "print_scale", "format_size", "likely_units", "PLAUSIBLE_MM",
]


def __getattr__(name: str):
    # A public name, or a submodule used as an attribute (``shapes.io``) before its import.
    # "presets" and "superformula" are modules and functions: the function wins, as before.
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f"{__name__}.{_EXPORTS[name]}"), name)
        globals()[name] = value
        return value
    try:
        return importlib.import_module(f"{__name__}.{name}")
    except ModuleNotFoundError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))


#: Functions named like the submodule that defines them (``presets``, ``superformula``).
_SHADOWED = frozenset(n for n, m in _EXPORTS.items() if n == m)


class _Package(types.ModuleType):
    """The package module: a function named like its submodule stays the function.

    The import system would otherwise set the attribute to the submodule.
    """

    def __setattr__(self, name, value):
        if name in _SHADOWED and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
