"""Lineage: the run store records each child's parents; shape pages link them."""

from __future__ import annotations

import re


def test_every_child_has_parents_from_the_generation_before(run_dir):
    from gielis.evolve.store import STORE_NAME, RunStore

    with RunStore(run_dir / STORE_NAME) as st:
        rows = st.evaluations()
    by_gen: dict[int, set] = {}
    for r in rows:
        by_gen.setdefault(r["generation"], set()).add(r["key"])
    assert all(r["parents"] is None for r in rows if r["generation"] == 0)
    children = [r for r in rows if r["generation"] > 0]
    assert children and all(r["parents"] for r in children)
    for r in children:
        # NSGA-II mates the survivors, which were all evaluated in earlier generations.
        earlier = set().union(*(by_gen[g] for g in by_gen if g < r["generation"]))
        assert set(r["parents"]) <= earlier, r
        assert 1 <= len(r["parents"]) <= 2   # SBX: two parents (one when they are equal)


def test_shape_pages_link_parents_and_children(run_gallery):
    pages = {p.stem: p.read_text() for p in (run_gallery / "shapes").glob("*.html")}
    linked = 0
    for slug, html in pages.items():
        fam = re.search(r'<div class="family">(.*?)</div>\s*\n', html, re.S)
        if not fam:
            continue
        for target in re.findall(r'href="([^"]+)\.html"', fam.group(1)):
            assert target in pages
            # the link is mutual: a parent's page lists the child and back
            assert f'href="{slug}.html"' in pages[target]
            linked += 1
    assert linked > 0
