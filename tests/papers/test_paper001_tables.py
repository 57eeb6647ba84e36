"""The 25 genomes of paper 001's Tables I-V, read from the paper's own text, are the presets
the code holds (``range20-run1`` ... ``range240-run5``) — a check of the transcription that
does not go through the code's copy.

``paper001_tables.txt`` beside this file is the excerpt of the paper's text
(shared/papers/001_*.txt, §IV) that holds the tables, committed so the test runs where the
shared folder is not there. When the shared copy is there, the excerpt must match it.

Bug guarded: a mistyped gene in a preset (n12 = 8.3 entered as 3.8), genes swapped (the
paper lists m1, m2, n11, ... — not the genome's order), or runs of one table shifted.
"""

import re
from pathlib import Path

from gielis.papers.paper001 import RANGES, TABLES, paper_table
from gielis.shapes.presets import PRESETS

HERE = Path(__file__).resolve().parent
EXCERPT = HERE / "paper001_tables.txt"
#: The shared papers folder where this checkout has one above it (not on CI).
SHARED = next((p / "shared" / "papers" for p in HERE.parents
               if (p / "shared" / "papers").is_dir()), None)
_GENE = re.compile(r"(m_1|m_2|n_\{1,1\}|n_\{1,2\}|n_\{1,3\}|n_\{2,1\}|n_\{2,2\}|n_\{2,3\})"
                   r"\s*=\s*([0-9]+(?:\.[0-9]+)?)")
_NAME = {"m_1": "m1", "m_2": "m2", "n_{1,1}": "n11", "n_{1,2}": "n12", "n_{1,3}": "n13",
         "n_{2,1}": "n21", "n_{2,2}": "n22", "n_{2,3}": "n23"}


def _tables(text: str) -> dict[int, dict[int, dict[str, float]]]:
    """{range: {run: genome}} as the paper's text prints them."""
    out: dict[int, dict[int, dict[str, float]]] = {}
    hi = None
    for line in text.splitlines():
        m = re.match(r"Table ([IV]+)\. Results Obtained from \{0,(\d+)\}", line)
        if m:
            hi = int(m.group(2))
            out[hi] = {}
            continue
        m = re.match(r"(\d)\t", line)
        if m and hi is not None:
            genes = {_NAME[g]: float(v) for g, v in _GENE.findall(line)}
            assert len(genes) == 8, line
            out[hi][int(m.group(1))] = genes
    return out


def test_the_excerpt_is_the_paper_s_text():
    """Where the shared papers are (a developer's checkout), the excerpt is their text; on
    CI they are not, and the committed excerpt is what the other tests read."""
    lines = [x for x in EXCERPT.read_text().splitlines() if not x.startswith("#")]
    assert lines[0].startswith("Table I.") and len(lines) == 35
    for paper in sorted(SHARED.glob("001_*.txt")) if SHARED else []:
        text = [x for x in paper.read_text().splitlines() if x.strip()]
        start = text.index(lines[0])
        assert text[start:start + len(lines)] == lines


def test_every_table_genome_is_the_preset():
    tables = _tables(EXCERPT.read_text())
    assert sorted(tables) == sorted(RANGES)
    for hi, runs in tables.items():
        assert sorted(runs) == [1, 2, 3, 4, 5], hi
        for run, genes in runs.items():
            preset = {k: float(v) for k, v in PRESETS[f"range{hi}-run{run}"][0].items()}
            assert preset == genes, (hi, run, preset, genes)
        assert [{k: float(v) for k, v in g.items()} for g in paper_table(hi)] == \
            [runs[k] for k in range(1, 6)]


def test_the_table_numerals_are_the_paper_s():
    text = EXCERPT.read_text()
    for hi, numeral in TABLES.items():
        assert f"Table {numeral}. Results Obtained from {{0,{hi}}}" in text
