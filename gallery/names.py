"""Safe file names for pages and assets: slugs a browser and a file system both accept."""

from __future__ import annotations

import hashlib
import re

__all__ = ["slug", "shape_name", "shape_names"]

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


# Two short word lists: 64 x 64 = 4096 names, enough that a gallery of hundreds rarely
# repeats one (a repeat gets a numeral, see shape_names).
_FIRST = ("Amber", "Ash", "Azure", "Bold", "Brass", "Bright", "Calm", "Cedar", "Clay",
          "Cobalt", "Copper", "Coral", "Crisp", "Dawn", "Deep", "Dusk", "Early", "Ember",
          "Fern", "Flint", "Frost", "Gentle", "Gilded", "Glass", "Golden", "Granite",
          "Hazel", "Honey", "Ivory", "Jade", "Keen", "Lilac", "Linen", "Lunar", "Maple",
          "Marble", "Mellow", "Misty", "Moss", "Noble", "Ochre", "Olive", "Onyx", "Opal",
          "Pearl", "Pine", "Plum", "Quiet", "Rapid", "Rose", "Ruby", "Russet", "Sage",
          "Sandy", "Silver", "Slate", "Solar", "Steel", "Swift", "Tawny", "Teal", "Velvet",
          "Willow", "Wild")
_SECOND = ("Acorn", "Anchor", "Arch", "Bead", "Bell", "Bloom", "Bud", "Button", "Cairn",
           "Cap", "Comet", "Cone", "Coral", "Crown", "Cup", "Dome", "Drop", "Drum", "Egg",
           "Fan", "Fig", "Flare", "Gem", "Globe", "Gourd", "Helm", "Hive", "Horn", "Husk",
           "Jar", "Kite", "Knot", "Lantern", "Leaf", "Lotus", "Moon", "Nut", "Orb",
           "Pebble", "Petal", "Pod", "Prism", "Quill", "Reef", "Ring", "Rose", "Seed",
           "Shell", "Spark", "Spire", "Spool", "Star", "Stone", "Thistle", "Top", "Tulip",
           "Urchin", "Urn", "Vase", "Wave", "Wheel", "Whorl", "Wing", "Yarrow")


def shape_name(key: str) -> str:
    """Return a short readable name for a shape, the same for the same genome everywhere.

    Two words picked by a hash of the genome's key (:func:`gielis.shapes.spaces.genome_key`),
    so a shape keeps its name across galleries, runs and rebuilds.

    Parameters
    ----------
    key : str
        The genome key (or any stable text naming the shape).

    Examples
    --------
    >>> shape_name("6,5,10,10,4,10,10,10") == shape_name("6,5,10,10,4,10,10,10")
    True
    >>> len(shape_name("x").split())
    2
    """
    h = int(hashlib.sha1(key.encode("utf-8")).hexdigest()[:8], 16)
    return f"{_FIRST[h % len(_FIRST)]} {_SECOND[(h // len(_FIRST)) % len(_SECOND)]}"


def shape_names(keys: list[str]) -> list[str]:
    """:func:`shape_name` of each key, a repeated name (another genome) numbered II, III...

    Parameters
    ----------
    keys : list of str
        Genome keys, in the gallery's order (the first holder keeps the plain name).
    """
    seen: dict[str, int] = {}
    out = []
    for k in keys:
        n = shape_name(k)
        seen[n] = seen.get(n, 0) + 1
        out.append(n if seen[n] == 1 else f"{n} {_roman(seen[n])}")
    return out


def _roman(n: int) -> str:
    return {2: "II", 3: "III", 4: "IV", 5: "V"}.get(n, str(n))
