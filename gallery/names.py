"""Safe file names for pages and assets: slugs a browser and a file system both accept."""

from __future__ import annotations

import hashlib
import re

__all__ = ["slug"]

_UNSAFE = re.compile(r"[^a-z0-9]+")


def slug(label: str, key: str | None = None, *, length: int = 32) -> str:
    """Return a lowercase ``[a-z0-9-]`` name for ``label``, unique by a hash of ``key``.

    The hash keeps two labels that slugify alike (``a b.stl``, ``a_b.stl``) apart, and a
    label made only of odd characters (``<img src=x onerror=alert(1)>``) still gets a name.

    Examples
    --------
    >>> slug("<img src=x onerror=alert(1)>.stl", "k")[:24]
    'img-src-x-onerror-alert-'
    >>> slug("A b", "1") != slug("a-b", "2")
    True
    """
    base = _UNSAFE.sub("-", label.lower()).strip("-")[:length].strip("-") or "shape"
    digest = hashlib.sha1((key if key is not None else label).encode("utf-8")).hexdigest()
    return f"{base}-{digest[:8]}"
