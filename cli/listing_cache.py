"""Text derived from the installed code, kept between runs so a listing imports nothing heavy.

``gielis measures`` prints what the registry holds, and loading the registry imports every
measure module (numpy, SciPy, trimesh, OpenCV: seconds). The text depends only on the
code, so it is kept in the user's cache folder with a stamp of the files it came from:
the size and modification time of every Python file in the folders of the modules that
produced it, of those folders themselves (a module added or removed changes them), and of
every ``sys.path`` folder (a distribution installed or removed changes them, and with it
the entry points). Any difference, another interpreter or another ``sys.path`` builds the
text again; nothing here ever decides what the text says.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from collections.abc import Callable, Iterable
from pathlib import Path

from gielis.shapes.atomic import atomic_write

__all__ = ["cached_text", "cache_folder"]


def cache_folder() -> Path:
    """Return gielis's cache folder: ``$XDG_CACHE_HOME/gielis`` or ``~/.cache/gielis``."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "gielis"


def _stamp(paths: Iterable[str]) -> dict[str, list[int] | None]:
    out: dict[str, list[int] | None] = {}
    for p in sorted(set(paths)):
        try:
            st = os.stat(p)
        except OSError:
            out[p] = None
        else:
            out[p] = [st.st_mtime_ns, st.st_size]
    return out


def _sources(modules: Iterable[str]) -> list[str]:
    folders = {os.path.dirname(os.path.abspath(sys.modules[m].__file__))
               for m in modules if getattr(sys.modules.get(m), "__file__", None)}
    files = [str(p) for f in folders for p in Path(f).glob("*.py")]
    return [*folders, *files, *(p for p in sys.path if p and os.path.isdir(p))]


def cached_text(name: str, build: Callable[[], tuple[str, Iterable[str]]]) -> str:
    """Return the text ``build`` makes, from the cache while its sources are unchanged.

    Parameters
    ----------
    name : str
        What the text is (``measures``); one cache file per name, interpreter and path.
    build : callable
        Returns ``(text, module_names)``: the text and the imported modules it was read
        from (their folders are stamped).

    Returns
    -------
    str
        The text.
    """
    key = hashlib.sha256(json.dumps([sys.executable, sys.path]).encode()).hexdigest()[:16]
    path = cache_folder() / f"{name}-{key}.json"
    try:
        kept = json.loads(path.read_text())
        if kept["stamp"] == _stamp(kept["stamp"]):
            return kept["text"]
    except (OSError, ValueError, KeyError, TypeError):
        pass  # no cache yet, or one from another version: build the text
    text, modules = build()
    try:
        atomic_write(path, json.dumps({"stamp": _stamp(_sources(modules)), "text": text}))
    except OSError:
        pass  # a read-only home only costs the next listing its import time
    return text
