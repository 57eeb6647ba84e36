"""Finds and imports every measure module, so that its ``@register`` decorators run.

Measure modules are discovered, never listed by hand (a module missing from a list would
silently never register):

- every public module of this package (``gielis.aesthetics.NAME``, no leading underscore);
- every module an installed distribution names under the entry-point group
  :data:`ENTRY_POINT_GROUP` (``gielis.measures``), so that a measure in another package
  registers in every process that imports the measures (the CLI and its spawned workers
  included) once that package is installed.
"""

from __future__ import annotations

import importlib
import pkgutil
from importlib.metadata import entry_points

from gielis.shapes.errors import GielisError

__all__ = ["ENTRY_POINT_GROUP", "load_measure_modules"]

#: The entry-point group other packages name their measure modules under.
ENTRY_POINT_GROUP = "gielis.measures"


_loaded = False


def _package_modules() -> list[str]:
    package = __name__.rpartition(".")[0]
    path = importlib.import_module(package).__path__
    return [f"{package}.{m.name}" for m in pkgutil.iter_modules(path)
            if not m.name.startswith("_")]


def load_measure_modules() -> None:
    """Import this package's public modules, then every ``gielis.measures`` entry point.

    Raises
    ------
    GielisError
        When an entry point's module fails to import; the message names the entry point
        and its distribution.
    """
    global _loaded
    if _loaded:
        return
    _loaded = True
    for name in _package_modules():
        importlib.import_module(name)
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        try:
            ep.load()
        except Exception as e:  # any failure of third-party code: name where it came from
            dist = f"{ep.dist.name} {ep.dist.version}" if ep.dist else "an unknown distribution"
            raise GielisError(f"measure module {ep.value!r} (entry point {ep.name!r} of group "
                              f"{ENTRY_POINT_GROUP!r}, from {dist}) failed to import: "
                              f"{type(e).__name__}: {e}") from e

