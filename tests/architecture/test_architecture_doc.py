"""docs/ARCHITECTURE.md states numbers the code decides; each is read back from the code.

Bug guarded: the document going stale ("42 views" while the measures render 64; a package
added without its floor in the table; a floor changed in one place), which misleads every
reader who trusts it.
"""

import re
from pathlib import Path

import gielis
from gielis.aesthetics.scoring import VIEW_SET, VIEW_SIZE
from gielis.render.viewpoints import viewpoints

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "ARCHITECTURE.md").read_text()


def test_the_floor_table_is_the_code_s():
    rows = re.findall(r"^\| (\d+) \| `gielis\.(\w+)` \(`(\w+)/`\) \|", DOC, re.M)
    assert rows, "no floor table found in docs/ARCHITECTURE.md"
    assert {name: int(floor) for floor, name, _ in rows} == gielis.FLOORS
    assert all(name == folder for _, name, folder in rows)  # each package is its folder


def test_the_view_count_and_size_are_the_code_s():
    m = re.search(r"The measures use (\d+) Fibonacci-sphere directions at (\d+) px", DOC)
    assert m, "docs/ARCHITECTURE.md no longer states the measures' views"
    assert VIEW_SET.startswith("fibonacci-")
    assert int(m.group(1)) == len(viewpoints(VIEW_SET))
    assert int(m.group(2)) == VIEW_SIZE


def test_every_gielis_name_the_doc_uses_exists():
    named = set(re.findall(r"`gielis\.(\w+)`", DOC))
    assert named <= set(gielis.__all__), named - set(gielis.__all__)
    assert all(getattr(gielis, n) is not None for n in named)
