"""Deliberately broken copies of core functions: each must make at least one test fail.

Each mutant replaces one exact piece of code (found exactly once) with a plausible bug,
runs the tests that guard it, and puts the code back (also on Ctrl-C). A mutant whose tests
still pass "survived": the tests cannot see that bug. Exit code 1 if any survived.

Run from the repository root, with nothing else running from this checkout (the mutants are
written into the working tree, which the editable install imports)::

    .venv/bin/python scripts/mutation_check.py            # every mutant
    .venv/bin/python scripts/mutation_check.py mirror taste   # those whose name has a word
    .venv/bin/python scripts/mutation_check.py --list
    .venv/bin/python scripts/mutation_check.py --baseline   # first: do the tests pass as is?

Tests run with ``--runxfail``: an xfail mark would read a killing failure as expected.
``--baseline`` first runs the chosen mutants' tests on the code as it is; they must pass,
or every mutant would be "killed" by a test that fails anyway. 10 s to 3 min a mutant
(the taste one is the longest), about 25 minutes for all on the 2-core machine; not part
of ``make test``.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: name: (file, the code, the bug, the tests that must fail, what the bug is); the code and
#: the bug may be tuples of pieces, each replaced by its partner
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
    "mds-sum": (
        "aesthetics/complexity.py", "    return float(np.sqrt(np.clip(ev, 0, None).sum() / n))\n",
        "    return float(dist.sum())\n",
        ["tests/aesthetics/test_complexity.py::test_distance_helpers"],
        "the MDS spread replaced by the sum of the distances (positive, as the old test asked)"),
    "mds-centring": (
        "aesthetics/complexity.py", "    b = -0.5 * j @ (dist**2) @ j\n",
        "    b = -0.5 * (dist**2)\n",
        ["tests/aesthetics/test_complexity.py::test_distance_helpers"],
        "the squared distances not double-centred before the eigenvalues"),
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
        ["tests/papers/test_experiments.py::test_each_claim_is_judged_by_the_sign_the_paper_states"],
        "a claim the paper states as negative judged as if positive"),
    "moea-overlap": (
        "papers/moea_settings.py", "ci[2] >= shares[best][1])", "ci[0] >= shares[best][1])",
        ["tests/papers/test_experiments.py::"
             "test_moea_verdict_says_not_decided_when_the_top_intervals_overlap"],
        "a rival's interval taken to overlap the best one's only when its mean does"),
    "claims-radius-sign": (
        "papers/sweep_report.py", "verdict(lrr, expect_positive=False)", "verdict(lrr)",
        ["tests/papers/test_experiments.py::test_each_claim_is_judged_by_the_sign_the_paper_states"],
        "the range sweep's radius claim (stated negative) judged as a positive one"),
    "sheet-channel": (
        "render/pictures.py", "        return depth_to_rgb(viewset.depth)\n",
        "        return silhouette_to_rgb(viewset.silhouette)\n",
        ["tests/render/test_cli_render.py::test_file_sheets"],
        "a depth sheet drawn as silhouettes (the channel flag ignored)"),
    "sheet-order": (
        "render/pictures.py", "        sheet[y : y + h, x : x + w] = images[i]\n",
        "        sheet[y : y + h, x : x + w] = images[n - 1 - i]\n",
        ["tests/render/test_cli_render.py::test_file_sheets"],
        "the sheet's tiles in reverse view order (not under their captions)"),
    "silhouette-inverted": (
        "render/pictures.py", "    rgb[silhouette] = _INK.astype(np.uint8)\n",
        "    rgb[~silhouette] = _INK.astype(np.uint8)\n",
        ["tests/render/test_cli_render.py::test_file_sheets"],
        "the silhouette mask inverted: the background inked, the shape left blank"),
    "sheet-blank": (
        "render/pictures.py", "        return viewset.color\n",
        "        return np.full_like(viewset.color, BACKGROUND)\n",
        ["tests/render/test_cli_render.py::test_through_the_main_cli"],
        "a blank colour sheet written with exit code 0"),
    "render-size-floor": (
        "cli/render.py", "    renderer = render.Renderer(args.size, views,",
        "    renderer = render.Renderer(max(args.size, 32), views,",
        ["tests/render/test_cli_render.py::test_through_the_main_cli"],
        "the --size asked for not the size drawn (a 32 px floor)"),
    "taste-objective-measures": (
        "evolve/objectives.py", "            return self.derive(measures)\n",
        "            return self.derive({})\n",
        ["tests/interactive/test_cli.py::test_rater_run_then_evolve_against_its_taste"],
        "a taste objective computed without the shape's measures (one value for all)"),
    "dask-killed-batch-lost": (
        "parallel/dask.py",
        ('"distributed.scheduler.allowed-failures": 1}',
         "                    values = self._one_by_one(fn, ctx, items[s:e], on_crash, tag, s)"),
        ('"distributed.scheduler.allowed-failures": 0}',
         "                    values = [on_crash(i, 'its worker died') for i in items[s:e]]"),
        ["tests/parallel/test_dask.py::"
             "test_killing_a_worker_mid_map_loses_nothing_and_repeats_nothing"],
        "the items of a batch whose worker was killed reported crashed, not run again"),
    "dask-overlap": (
        "parallel/dask.py", "            return [(s, min(n, s + size)) for s in range(0, n, size)]",
        "            return [(max(0, s - 1), min(n, s + size)) for s in range(0, n, size)]",
        ["tests/parallel/test_dask.py::"
             "test_killing_a_worker_mid_map_loses_nothing_and_repeats_nothing"],
        "batches overlapping by one item: an item finished twice"),
    "next-partly-rated": (
        "interactive/session.py", "        if missing:\n",
        "        if len(missing) == len(self.shapes):\n",
        ["tests/interactive/test_server_edges.py::test_a_next_with_one_shape_unrated_is_refused",
         "tests/interactive/test_server_refuses.py"],
        "'Next' taken once any shape of the generation is rated"),
    "next-unrated": (
        "interactive/session.py", "        if missing:\n", "        if False:\n",
        ["tests/interactive/test_server_refuses.py::"
             "test_next_before_every_shape_is_rated_is_refused"],
        "'Next' taken with no shape rated (the order-dependent test's own bug)"),
    "concurrent-ratings": (
        "interactive/server.py", "ThreadPoolExecutor(1, thread_name_prefix",
        "ThreadPoolExecutor(4, thread_name_prefix",
        ["tests/interactive/test_server_edges.py::test_ratings_sent_at_once_are_all_stored"],
        "the session's calls on 4 threads, not the one that owns its SQLite store"),
    "turntable-index": (
        "interactive/session.py",
        'not 0 <= idx < len(self.shapes) or not self.shapes[idx]["valid"]',
        'not 0 <= idx <= len(self.shapes) or not self.shapes[idx]["valid"]',
        ["tests/interactive/test_server_edges.py::test_a_turntable_for_no_shape_is_refused"],
        "a turntable index one past the last shape let through (an IndexError)"),
    "csp-header": (
        "interactive/server.py", "script-src 'self' 'unsafe-inline';",
        "script-src 'self' 'unsafe-inline' https://cdn.jsdelivr.net;",
        ["tests/interactive/test_server_edges.py::test_the_page_has_a_content_security_policy"],
        "the rating page's policy letting scripts come from a CDN"),
    "resume-damaged-config": (
        "evolve/runner.py",
        "    except (ValueError, TypeError, KeyError, AttributeError, OSError) as e:",
        "    except (ValueError, OSError) as e:",
        ["tests/evolve/test_resume_damaged.py"],
        "a config.json without its config or with a bad value resumed as a traceback"),
    "simplify-winding": (
        "filescore/load.py", "    out = trimesh.Trimesh(pts, faces, process=False)\n",
        "    out = trimesh.Trimesh(pts, faces[:, ::-1], process=False)\n",
        ["tests/aesthetics/test_invariance.py::"
             "test_scores_after_max_triangles_simplification_match_the_original"],
        "the --max-triangles simplified mesh scored with its faces turned inside out"),
    "paper001-typo": (
        "shapes/presets.py", "(5, 11, 7.1, 8.3, 6.1,", "(5, 11, 7.1, 3.8, 6.1,",
        ["tests/papers/test_paper001_tables.py"],
        "a gene of paper 001's Table I mistyped in its preset (n12 = 8.3 entered as 3.8)"),
    "measure-constant": (
        "aesthetics/symmetry.py", "np.array([0.0, np.pi / m])", "np.array([0.0, 4 * np.pi / m])",
        ["tests/aesthetics/test_defaults_vary.py"],
        "formula_symmetry's S read a whole period (4π/m) on, where it equals R: always 1"),
    "table-columns": (
        "filescore/table.py",
        "            cells = [_fmt(r.scores.get(n)) for n in score_names]\n",
        "            cells = [_fmt(r.scores.get(n)) for n in sorted(score_names)]\n",
        ["tests/cli/test_cli_score.py::test_the_table_shows_the_values_the_json_holds_best_first"],
        "the score table's cells in another order than its headers"),
    "table-sort-direction": (
        "filescore/table.py", "        return 0, v\n", "        return 0, -v\n",
        ["tests/cli/test_cli_score.py::test_the_table_shows_the_values_the_json_holds_best_first"],
        "the score table sorting a minimized score high first"),
    "gallery-values": (
        "gallery/scores_source.py", "measures={k: float(v) for k, v in r.scores.items()}",
        "measures={k: round(float(v), 2) for k, v in r.scores.items()}",
        ["tests/gallery/test_site.py::test_scores_gallery_tables_show_the_values_the_json_holds"],
        "a scores gallery showing the JSON's values rounded to 2 decimals"),
}


def _pytest(tests) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider",
                           "--no-header", "--runxfail", *tests], cwd=ROOT, capture_output=True,
                          text=True)


def _failures(p: subprocess.CompletedProcess) -> list[str]:
    # the short summary's lines (not captured log lines, which may start with ERROR too)
    return re.findall(r"^(?:FAILED|ERROR) (tests/.+?)(?: - .*)?$", p.stdout, re.MULTILINE)


def baseline(names) -> bool:
    """Run the tests of ``names`` on the code as it is; True when they all pass."""
    tests = list(dict.fromkeys(t for n in names for t in MUTANTS[n][3]))
    t0 = time.perf_counter()
    p = _pytest(tests)
    print(f"baseline: {len(tests)} test targets {'pass' if p.returncode == 0 else 'FAIL'} "
          f"({time.perf_counter() - t0:.0f} s)"
          + "".join(f"\n         {f}" for f in _failures(p)), flush=True)
    return p.returncode == 0


def run_mutant(name: str) -> tuple[bool, float, str]:
    """Apply one mutant, run its tests, restore the file.

    Returns (whether a test failed, seconds, the first failing test).
    """
    rel, code, bug, tests, _ = MUTANTS[name]
    path = ROOT / rel
    original = mutated = path.read_text()
    codes, bugs = ((code,), (bug,)) if isinstance(code, str) else (code, bug)
    for c, b in zip(codes, bugs, strict=True):
        if original.count(c) != 1:
            raise SystemExit(f"{name}: the code to mutate is not found exactly once in {rel} "
                             f"(it changed): update MUTANTS ({c!r})")
        mutated = mutated.replace(c, b)
    t0 = time.perf_counter()
    try:
        path.write_text(mutated)
        p = _pytest(tests)
    finally:
        path.write_text(original)
    # a test failed (1), not a collection error or no test run (2, 4, 5): the test saw it
    failed = _failures(p)
    return p.returncode == 1, time.perf_counter() - t0, failed[0] if failed else ""


def main(argv=None) -> int:
    """Run the mutants named on the command line (all by default); 1 if any survived."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("words", nargs="*", help="run only mutants whose name holds one of these")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--baseline", action="store_true",
                    help="first check that the mutants' tests pass on the code as it is")
    args = ap.parse_args(argv)
    names = [n for n in MUTANTS if not args.words or any(w in n for w in args.words)]
    if args.list or not names:
        for n in MUTANTS:
            print(f"{n:<24} {MUTANTS[n][0]}: {MUTANTS[n][4]}")
        return 0 if names or args.list else 2
    if args.baseline and not baseline(names):
        print("the tests fail without a mutant: fix them first (a kill would mean nothing)")
        return 2
    survived = []
    for n in names:
        killed, secs, by = run_mutant(n)
        print(f"{'killed  ' if killed else 'SURVIVED'} {n:<24} {secs:5.0f} s  {MUTANTS[n][4]}"
              + (f"\n         by {by}" if by else ""), flush=True)
        if not killed:
            survived.append(n)
    print(f"{len(names) - len(survived)} of {len(names)} mutants killed"
          + (f"; survived: {', '.join(survived)}" if survived else ""))
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
