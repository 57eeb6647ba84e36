"""Strict JSON: the one way gielis writes a JSON document, and reads its own back.

JSON has no NaN or infinity; Python's ``json`` writes them as bare ``NaN`` and
``Infinity``, which JavaScript's ``JSON.parse`` and other strict parsers refuse. Every
JSON file (and answer) gielis writes goes through :func:`dumps`: a non-finite number is
written as ``null``, and the outermost object that holds it gets a ``"nonfinite"`` map
from the value's JSON pointer (RFC 6901, relative to that object) to ``"nan"``, ``"inf"``
or ``"-inf"``, so the reason a value is missing stays beside it and nothing is lost.
:func:`loads` puts those values back. Numpy scalars and arrays are written as plain
numbers and lists.

Where a caller knows *why* a value is NaN (a measure that does not apply) it writes that
reason too, in its own ``reasons`` field; ``nonfinite`` only says which kind of number
it was.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from .atomic import atomic_write

__all__ = ["dumps", "loads", "write_json", "read_json", "NONFINITE_KEY"]

#: The key of the map that records which values were written as null.
NONFINITE_KEY = "nonfinite"
_KIND = {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}


def _kind(x: float) -> str:
    return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")


def _pointer(parts: tuple) -> str:
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


def _clean(obj, path: tuple, notes: dict):
    """Return ``obj`` as plain JSON values, non-finite numbers as None noted in ``notes``."""
    if isinstance(obj, bool) or obj is None or isinstance(obj, (str, int)):
        return obj
    if isinstance(obj, float):
        if math.isfinite(obj):
            return obj
        notes[_pointer(path)] = _kind(obj)
        return None
    if isinstance(obj, dict):
        return {str(k): _clean(v, (*path, k), notes) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v, (*path, i), notes) for i, v in enumerate(obj)]
    tolist = getattr(obj, "tolist", None)  # numpy scalars and arrays
    if tolist is not None:
        return _clean(tolist(), path, notes)
    raise TypeError(f"cannot write {type(obj).__name__} value {obj!r} at "
                    f"{_pointer(path) or '/'} as JSON")


def _strict(obj):
    """``obj`` with the outermost objects (the document, or each item of a top list) noted."""
    def one(o):
        notes: dict[str, str] = {}
        out = _clean(o, (), notes)
        if notes and isinstance(out, dict):
            out[NONFINITE_KEY] = notes
        return out
    if isinstance(obj, (list, tuple)):
        return [one(o) for o in obj]
    return one(obj)


def dumps(obj, *, indent: int | None = None, sort_keys: bool = False,
          separators: tuple[str, str] | None = None) -> str:
    """Return ``obj`` as strict JSON text (no NaN or infinity; see the module's note).

    Parameters
    ----------
    obj : JSON-like
        Dicts, lists, strings, numbers (numpy's included), booleans, None.
    indent : int, optional
        As :func:`json.dumps`.
    sort_keys : bool
        As :func:`json.dumps`.
    separators : (str, str), optional
        As :func:`json.dumps`.

    Examples
    --------
    >>> dumps({"a": float("nan"), "b": [1.0, float("-inf")]})
    '{"a": null, "b": [1.0, null], "nonfinite": {"/a": "nan", "/b/1": "-inf"}}'
    >>> loads(dumps({"b": [1.0, float("-inf")]}))
    {'b': [1.0, -inf]}
    """
    return json.dumps(_strict(obj), indent=indent, sort_keys=sort_keys,
                      separators=separators, allow_nan=False)


def _restore(doc):
    if not isinstance(doc, dict) or not isinstance(doc.get(NONFINITE_KEY), dict):
        return doc
    notes = doc.pop(NONFINITE_KEY)
    for pointer, kind in notes.items():
        parts = [p.replace("~1", "/").replace("~0", "~") for p in pointer.split("/")[1:]]
        if not parts or kind not in _KIND:
            continue
        holder = doc
        try:
            for p in parts[:-1]:
                holder = holder[int(p)] if isinstance(holder, list) else holder[p]
            last = int(parts[-1]) if isinstance(holder, list) else parts[-1]
            if holder[last] is None:
                holder[last] = _KIND[kind]
        except (KeyError, IndexError, ValueError, TypeError):
            continue  # a document edited by hand: leave what is there
    return doc


def loads(text: str | bytes):
    """Parse JSON written by :func:`dumps`, putting the noted non-finite numbers back.

    Parameters
    ----------
    text : str or bytes
        The document. Bare ``NaN``/``Infinity`` (files written by older versions) are
        still read.
    """
    doc = json.loads(text)
    if isinstance(doc, list):
        return [_restore(d) for d in doc]
    return _restore(doc)


def write_json(path: str | Path, obj, *, indent: int | None = 1,
               sort_keys: bool = False) -> Path:
    """Write ``obj`` to ``path`` as strict JSON, atomically (:func:`atomic_write`).

    Parameters
    ----------
    path : str or Path
        The file; its folder is created if missing.
    obj : JSON-like
        The document.
    indent : int, optional
        Indentation (None: one line).
    sort_keys : bool
        Sort object keys.

    Returns
    -------
    Path
        ``path``.
    """
    return atomic_write(path, dumps(obj, indent=indent, sort_keys=sort_keys) + "\n")


def read_json(path: str | Path):
    """Read a JSON file gielis wrote (:func:`loads`).

    Parameters
    ----------
    path : str or Path
        The file.
    """
    return loads(Path(path).read_text(encoding="utf-8"))
