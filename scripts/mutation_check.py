"""Deliberately broken copies of core functions: each must make at least one test fail.

Each mutant replaces one exact piece of code (found exactly once) with a plausible bug,
runs the tests that guard it, and puts the code back (also on Ctrl-C). A mutant whose tests
still pass "survived": the tests cannot see that bug. Exit code 1 if any survived.

Run from the repository root, with nothing else running from this checkout (the mutants are
written into the working tree, which the editable install imports)::

    .venv/bin/python scripts/mutation_check.py            # every mutant
    .venv/bin/python scripts/mutation_check.py mirror taste   # those whose name has a word
    .venv/bin/python scripts/mutation_check.py --list

About a minute a mutant on the 2-core machine; not part of ``make test``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: name: (file, the code, the bug, the tests that must fail, what the bug is)
MUTANTS = {
    "sort-direction": (
        "gallery/scores_source.py", "        return (0, v)\n", "        return (0, -v)\n",
        ["tests/gallery/test_sorting.py"],
        "a minimized score ranked like a maximized one (worst file first)"),
    "sort-target": (
        "gallery/scores_source.py", "return (0, abs(v - (target or 0.0)))",
        "return (0, v)", ["tests/gallery/test_sorting.py"],
        "a target score ranked by its value, not its distance from the target"),
    "pareto-front": (
        "papers/moea_settings.py", "NonDominatedSorting().do(-allp,",
        "NonDominatedSorting().do(allp,",
        ["tests/papers/test_experiments.py::test_merged_front_counts_against_a_hand_made_front"],
        "the merged front of maximized objectives taken as if minimized"),
    "histogram-entropy": (
        "aesthetics/distribution.py", "/ np.log(p.size))))", "/ np.log(nz.size))))",
        ["tests/aesthetics/test_distribution.py", "tests/aesthetics/test_histograms.py"],
        "entropy normalised by the non-empty bins instead of all bins"),
    "print-threshold": (
        "aesthetics/printability.py", "OVERHANG_DEG = 45.0", "OVERHANG_DEG = 60.0",
        ["tests/aesthetics/test_printability.py"],
        "the overhang limit read as 60° (supports missed under 45°-60° faces)"),
    "mirror-best-axis": (
        "aesthetics/mirror.py", "overlap.max(axis=1) / energy", "overlap.mean(axis=1) / energy",
        ["tests/aesthetics/test_mirror.py::test_symmetric_shapes_near_one"],
        "the mean over reflection axes instead of the best one"),
    "mirror-rotation": (
        "aesthetics/mirror.py", "np.fft.irfft(f * f,", "np.fft.irfft(f * np.conj(f),",
        ["tests/aesthetics/test_mirror.py::test_symmetric_shapes_near_one"],
        "rotational self-overlap (a -> a + α) read as reflection (a -> 2α - a)"),
    "axis-symmetry-norm": (
        "aesthetics/symmetry.py", "1.0 - w / (2.0 * e_abs)", "1.0 - w / (4.0 * e_abs)",
        ["tests/aesthetics/test_symmetry.py::test_axis_symmetry_of_mirror_symmetric_supershapes"],
        "the Wasserstein loss halved (W / 4E|t|)"),
    "mds-order": (
        "aesthetics/complexity.py", "np.linalg.eigvalsh(b)[::-1][:n_components]",
        "np.linalg.eigvalsh(b)[:n_components]",
        ["tests/aesthetics/test_complexity.py::test_distance_helpers"],
        "the smallest MDS eigenvalues kept instead of the largest"),
    "score-outputs": (
        "aesthetics/scoring.py", "            v = float(vals[o])\n",
        "            v = float(vals[sorted(m.outputs)[0]])\n",
        ["tests/aesthetics/test_score.py::test_default_score_is_flat_floats"],
        "every output of a multi-output measure given its first output's value"),
    "taste-missing": (
        "interactive/taste.py", 'SimpleImputer(strategy="median"', 'SimpleImputer(strategy="mean"',
        ["tests/interactive/test_taste.py::test_missing_measures_do_not_break_it"],
        "missing measures filled with the mean, not the median the module states"),
    "stale-next": (
        "interactive/server.py",
        "    if isinstance(generation, bool) or generation != session.generation:\n",
        "    if isinstance(generation, bool) or generation > session.generation:\n",
        ["tests/interactive/test_server_edges.py"],
        "a Next naming an older generation (a double click) advancing again"),
    "resume-damaged-store": (
        "evolve/runner.py", "    check_store(run_dir / STORE_NAME)\n", "",
        ["tests/evolve/test_resume_damaged.py"],
        "a damaged run.sqlite resumed (an empty one silently starts over)"),
    "verdict-sign": (
        "papers/sweep_report.py",
        "    if not expect_positive:\n        est, lo, hi = -est, -hi, -lo\n", "",
        ["tests/papers/test_experiments.py::"
             "test_range_sweep_numbers_are_finite_and_claims_are_judged"],
        "a claim the paper states as negative judged as if positive (about 10 minutes)"),
}


def run_mutant(name: str) -> tuple[bool, float]:
    """Apply one mutant, run its tests, restore the file; True when a test failed."""
    rel, code, bug, tests, _ = MUTANTS[name]
    path = ROOT / rel
    original = path.read_text()
    if original.count(code) != 1:
        raise SystemExit(f"{name}: the code to mutate is not found exactly once in {rel} "
                         "(it changed): update MUTANTS")
    t0 = time.perf_counter()
    try:
        path.write_text(original.replace(code, bug))
        p = subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
                            "--no-header", *tests], cwd=ROOT, capture_output=True, text=True)
    finally:
        path.write_text(original)
    return p.returncode == 1, time.perf_counter() - t0


def main(argv=None) -> int:
    """Run the mutants named on the command line (all by default); 1 if any survived."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("words", nargs="*", help="run only mutants whose name holds one of these")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    args = ap.parse_args(argv)
    names = [n for n in MUTANTS if not args.words or any(w in n for w in args.words)]
    if args.list or not names:
        for n in MUTANTS:
            print(f"{n:<22} {MUTANTS[n][0]}: {MUTANTS[n][4]}")
        return 0 if names or args.list else 2
    survived = []
    for n in names:
        killed, secs = run_mutant(n)
        print(f"{'killed  ' if killed else 'SURVIVED'} {n:<22} {secs:5.0f} s  {MUTANTS[n][4]}",
              flush=True)
        if not killed:
            survived.append(n)
    print(f"{len(names) - len(survived)} of {len(names)} mutants killed"
          + (f"; survived: {', '.join(survived)}" if survived else ""))
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
