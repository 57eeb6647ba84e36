"""``gielis runs`` and ``gielis show``: list run folders, print one run's summary."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import read_json

__all__ = ["add_parser", "run_status", "print_front", "HV_NOTE"]

_RUNS_EXAMPLES = """examples:
  gielis runs                 # the runs under ./runs
  gielis runs out/demo        # the runs under another folder

Status: complete (finished), or incomplete (interrupted, or still running in another
terminal): continue an incomplete run with 'gielis evolve --resume RUN'.
"""

_SHOW_EXAMPLES = """examples:
  gielis show runs/nsga2-20261212-101500-s1
  gielis show out/demo/run

hv (hypervolume) is the share of the objective space the final set dominates, up to a
reference point: it grows as the set gets better and more spread; compare it between
generations of one run, not between runs with different objectives.
"""

#: One line on what ``hv`` means, for every place that prints it.
HV_NOTE = ("hypervolume: the objective space the best set dominates, objectives rescaled to "
           "the first generation's range; higher is better, compare within one run")


def add_parser(sub) -> None:
    """Add ``runs`` and ``show`` to the ``gielis`` subcommands.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The ``gielis`` command's subparsers.
    """
    r = sub.add_parser("runs", help="list the runs under a folder",
                       description="List the run folders under a folder: algorithm, "
                       "generations done, evaluations, status and objectives.",
                       epilog=_RUNS_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    r.add_argument("folder", nargs="?", default="runs", help="where to look (default runs)")
    r.set_defaults(func=run_runs)

    s = sub.add_parser("show", help="print a run's summary and best shapes",
                       description="Print a run's configuration, progress and final set.",
                       epilog=_SHOW_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    s.add_argument("run_dir", metavar="RUN", help="a run folder (see 'gielis runs')")
    s.set_defaults(func=run_show)


def run_status(stored: str | None) -> str:
    """Return the word both ``runs`` and ``show`` print for a run's stored status.

    Parameters
    ----------
    stored : str or None
        The ``status`` the run store keeps (``complete``, ``running``, ...).

    Returns
    -------
    str
        ``complete``, or ``incomplete`` for anything else: a run marked running may have
        been killed, and both read the same from outside.
    """
    return "complete" if stored == "complete" else "incomplete"


def _run_info(run_dir: Path) -> dict:
    # The store is sqlite and json only: importing it here keeps `gielis --help` light.
    from gielis.evolve.store import STORE_NAME, RunStore

    cfg = read_json(run_dir / "config.json")["config"]
    with RunStore(run_dir / STORE_NAME) as st:
        sums = st.summaries()
        status = st.get_meta("status", "unknown")
        n = st.count()
    done = sums[-1]["generation"] if sums else 0
    return {"cfg": cfg, "done": done, "status": run_status(status), "evaluations": n,
            "last": sums[-1] if sums else None}


def run_runs(args) -> int:
    """List the runs under ``args.folder``; returns the exit status."""
    folder = Path(args.folder)
    runs = sorted(p.parent for p in folder.glob("*/config.json")) if folder.exists() else []
    if not runs:
        print(f"No runs under {folder}/ (start one with 'gielis evolve').")
        return 0
    width = max(12, *(len(r.name) for r in runs))
    print(f"{'run':<{width}} {'algorithm':<11} {'gens':>9} {'evals':>7}  status      "
          "objectives")
    for r in runs:
        try:
            info = _run_info(r)
        except (OSError, ValueError, KeyError) as e:  # a damaged folder is listed, not fatal
            print(f"{r.name:<{width}} (unreadable: {type(e).__name__})")
            continue
        c = info["cfg"]
        print(f"{r.name:<{width}} {c['algorithm']:<11} {info['done']:>4}/{c['generations']:<4} "
              f"{info['evaluations']:>7}  {info['status']:<10}  {','.join(c['objectives'])}")
    return 0


def print_front(run_dir: Path, front: list[dict], limit: int = 10) -> None:
    """Print a run's final set as a table, ``limit`` rows at most.

    Parameters
    ----------
    run_dir : Path
        The run folder (named in the footer lines).
    front : list of dict
        ``summary.json``'s ``front``: ``genome`` and ``objectives`` of each shape.
    limit : int
        Rows printed; the rest are counted.
    """
    if not front:
        print("No feasible shape in the final set: no shape it tried met the run's required "
              "checks (--require: print_ok by default for nsga2) and its constraints; run "
              "more generations or a larger --pop, or --require none.")
        return
    names = list(front[0]["objectives"])
    print(f"Final set ({len(front)} shapes), best by {names[0]} first:")
    print("  #  " + "  ".join(f"{n:>18}" for n in names) + "  genome")
    first: dict[str, int] = {}
    for i, m in enumerate(front[:limit]):
        vals = "  ".join(f"{m['objectives'][n]:>18.5g}" for n in names)
        genes = ",".join(f"{k}={v:g}" for k, v in m["genome"].items())
        # Every measure equal (renders are deterministic): the genes differ only where they
        # change nothing (n11-n13 when m1 = 0, ...), so it is the same shape.
        same = first.setdefault(json.dumps(m.get("measures") or genes, sort_keys=True), i)
        mark = f"  (same shape as #{same})" if same != i else ""
        print(f"{i:>3}  {vals}  {genes}{mark}")
    if len(front) > limit:
        print(f"  ... {len(front) - limit} more in {run_dir / 'best' / 'front.csv'}")
    best = run_dir / "best"
    if best.exists():
        print(f"STL, 3MF and PNG of each: {best.resolve()}")


def run_show(args) -> int:
    """Print one run's configuration, progress and final set; returns the exit status."""
    run_dir = Path(args.run_dir)
    if not (run_dir / "config.json").exists():
        raise ParameterError(f"{run_dir} is not a run folder (no config.json); "
                             "'gielis runs' lists the run folders")
    info = _run_info(run_dir)
    c = info["cfg"]
    print(f"Run {run_dir}")
    print(f"  algorithm   {c['algorithm']}  (pop {c['pop']}, seed {c['seed']})")
    print(f"  objectives  {', '.join(c['objectives'])}")
    if c["algorithm"] in ("ep", "paper-moea"):
        cross = (f"crossover {c.get('crossover_reading', '?')} {c['crossover_rate']}, "
                 if c["algorithm"] == "paper-moea" else "")
        rate = c["mutation_rate"] if c["algorithm"] == "paper-moea" else 1.0
        print(f"  operators   {cross}mutation {c.get('mutation_reading', '?')} "
              f"rate {rate} sigma {c['sigma']}")
    print(f"  space       {c['genome']} {c['range'] if c['genome'] == 'supershape' else ''}")
    print(f"  progress    {info['done']}/{c['generations']} generations, "
          f"{info['evaluations']} evaluations, {info['status']}")
    last = info["last"] or {}
    if last.get("best"):
        best = "  ".join(f"{k}={v:.4g}" for k, v in last["best"].items())
        print(f"  best        {best}")
    if last.get("hv") is not None:
        print(f"  hv          {last['hv']:.4g}  ({HV_NOTE})")
    if (run_dir / "summary.json").exists():
        print_front(run_dir, read_json(run_dir / "summary.json")["front"])
    else:
        print(f"Not finished: continue with gielis evolve --resume {run_dir}")
    return 0
