"""The shapes of a run folder a gallery shows, and which of them get the full treatment.

Which shapes get pages: every feasible distinct genome the run evaluated, in this order
of priority, up to ``max_shapes``:

1. the final (Pareto) set from ``summary.json`` (or the last checkpoint's front);
2. the best ``per_objective`` shapes of each objective;
3. the rest, newest generation first (the last generations hold the refined shapes).

Each gets a page with its measures, parameters, printability and STL/3MF downloads. The
first ``turntables`` of them in that order (so the final set and the per-objective bests
first) also get the multi-view strip and the draggable turntable, which cost about 1 s
of rendering each; the others show their lit view. Infeasible genomes are counted, not
shown.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from gielis.shapes.errors import ParameterError
from gielis.shapes.spaces import genome_key

from .entries import Entry
from .names import slug

__all__ = ["load_run", "RunInfo"]


class RunInfo(dict):
    """What the index says about the run: its config, counts and objective names."""


def _finite(v) -> bool:
    return isinstance(v, int | float) and math.isfinite(v)


def load_run(run_dir: str | Path, *, max_shapes: int = 500, per_objective: int = 10,
             turntables: int = 30) -> tuple[list[Entry], RunInfo]:
    """Read a run folder into gallery entries (see the module docstring for the choice).

    Raises
    ------
    ParameterError
        When the folder is not a run folder (no ``config.json`` or ``run.sqlite``).
    """
    from gielis.evolve.store import STORE_NAME, RunStore

    run_dir = Path(run_dir)
    cfg_path, db_path = run_dir / "config.json", run_dir / STORE_NAME
    if not cfg_path.is_file() or not db_path.is_file():
        raise ParameterError(f"{run_dir} is not a run folder (it needs config.json and "
                             f"{STORE_NAME}, as 'gielis evolve' writes)")
    try:
        doc = json.loads(cfg_path.read_text())
        cfg = doc["config"]
    except (ValueError, KeyError) as e:
        raise ParameterError(f"{cfg_path}: not a run config ({e})") from None
    objectives = list(cfg.get("objectives") or [])
    kind = cfg.get("genome", "supershape")
    space_name = "donut" if kind == "donut" else cfg.get("range", "0-60")
    resolution = int(cfg.get("resolution") or 64)
    summary = {}
    if (run_dir / "summary.json").is_file():
        summary = json.loads((run_dir / "summary.json").read_text())

    store = RunStore(db_path)
    try:
        rows = store.evaluations()
    finally:
        store.db.close()
    by_key: dict[str, dict] = {}
    infeasible = 0
    for r in rows:
        if r["objectives"] is None or not r["valid"]:
            if r["key"] not in by_key:
                infeasible += 1
            continue
        by_key.setdefault(r["key"], r)  # the generation that first made it
    front = summary.get("front") or []
    final_keys = {}
    for i, member in enumerate(front):
        final_keys[genome_key(member["genome"])] = i

    order: list[str] = [k for k in final_keys if k in by_key]
    for j, _ in enumerate(objectives):
        ranked = sorted((k for k, r in by_key.items() if _finite(r["objectives"][j])),
                        key=lambda k, j=j: by_key[k]["objectives"][j])
        order += ranked[:per_objective]
    order += sorted(by_key, key=lambda k: (-by_key[k]["generation"], by_key[k]["idx"]))
    order = list(dict.fromkeys(order))[:max_shapes]

    entries = []
    best = run_dir / "best"
    for n, k in enumerate(order):
        r = by_key[k]
        e = Entry(slug=slug(f"g{r['generation']}-{r['idx']}", k),
                  title=f"generation {r['generation']} · #{r['idx']}",
                  source=("genome", space_name, r["genome"], max(resolution, 64)),
                  measures={m: (math.nan if v is None else float(v))
                            for m, v in r["measures"].items()},
                  reasons=dict(r["reasons"] or {}), genome=dict(r["genome"]),
                  genome_kind=kind, generation=r["generation"], featured=n < turntables)
        if k in final_keys:
            i = final_keys[k]
            e.final = True
            e.title = f"final set #{i} · generation {r['generation']}"
            stem = f"{i:02d}"
            for name, path in (("thumb", best / f"{stem}.png"),
                               ("turntable", best / f"{stem}-turntable.png"),
                               ("stl", best / f"{stem}.stl"), ("3mf", best / f"{stem}.3mf")):
                if path.is_file():
                    e.reuse[name] = str(path)
        entries.append(e)
    info = RunInfo(name=run_dir.resolve().name, config=cfg, objectives=objectives,
                   evaluations=len(rows), distinct=len(by_key) + infeasible,
                   infeasible=infeasible, generations=summary.get("generations"),
                   final=len(final_keys), shown=len(entries),
                   featured=sum(e.featured for e in entries), kind=kind)
    return entries, info
