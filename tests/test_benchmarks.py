"""Every benchmark still runs: ``benchmarks/bench_*.py --quick`` ends cleanly and prints its
figures. Nothing here reads a timing (speed is measured by the benchmarks, never asserted).

These run in ``make test`` (not marked slow): each ``--quick`` is the smallest run that still
goes through the benchmark's fast path and its baseline in one process (seconds each; 90 s
for all of them on the 2-core machine at load 3-5, benchmarks/RESULTS.md). Keep a new
benchmark's ``--quick`` that small.

Bug guarded: a benchmark rotting unseen (an import that no longer exists, a renamed option,
a helper it calls changed under it), found only when someone next measures.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = sorted((ROOT / "benchmarks").glob("bench_*.py"))
#: A figure: a number with a unit or a ratio after it ("12.3 ms", "4.1x", "38 %", "2.0/s").
FIGURE = re.compile(r"\d(\.\d+)?\s*(x\b|%|ms\b|s\b|/s\b|MB\b|eval/s|cand/s|files/s|evaluations/s)")


def test_the_benchmarks_are_found():
    assert len(BENCHMARKS) >= 14


#: Benchmarks whose --quick is known to fail, with the reason (xfail, not strict). Empty:
#: bench_interactive's "worker crashed (killed by SIGKILL)" was the submit thread ending
#: when idle (fixed in parallel/executor.py, tests/parallel/test_submit.py), and
#: bench_soak's one -11 after its resumed export (2026-12-18 19:05) did not recur in 49
#: resumes since (benchmarks/RESULTS.md); its children now print their stacks if it does.
_BROKEN: dict[str, str] = {}


@pytest.mark.parametrize("bench", [
    pytest.param(b, marks=pytest.mark.xfail(reason=_BROKEN[b.stem], strict=False))
    if b.stem in _BROKEN else b for b in BENCHMARKS], ids=lambda p: p.stem)
def test_quick_mode_runs_and_prints_its_figures(bench, tmp_path):
    p = subprocess.run([sys.executable, str(bench), "--quick"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=900,
                       env={**os.environ, "PYTHONDONTWRITEBYTECODE": "1"})
    assert p.returncode == 0, f"{bench.name} --quick failed:\n{p.stdout[-2000:]}{p.stderr[-3000:]}"
    assert FIGURE.search(p.stdout), f"{bench.name} --quick printed no figure:\n{p.stdout[-2000:]}"
