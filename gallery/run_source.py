"""The shapes of a run folder a gallery shows, and which of them get the full treatment.

Which shapes get pages: every feasible distinct genome the run evaluated, in this order
of priority, up to ``max_shapes``:

1. the final (Pareto) set from ``summary.json`` (or the last checkpoint's front);
2. the best ``per_objective`` shapes of each objective;
3. the rest, newest generation first (the last generations hold the refined shapes).

Each gets a page with its picture, a 3D view, its measures, parameters, printability and
the command that makes it. The final set's pictures are copied from the run's ``best/``
(nothing is drawn twice), and its first shapes, best first, get a 3MF download (copied
from ``best/`` too) while the files fit in ``download_mb`` megabytes. The first
``turntables`` of them in that order (the final set and the per-objective bests first)
also get the four-view strip. Infeasible genomes are counted, not shown. Where the run
store recorded each child's parents, pages link parents and children.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from gielis.evolve.store import STORE_NAME, RunStore
from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import read_json
from gielis.shapes.printsize import PRINT_SIZE_MM
from gielis.shapes.spaces import below_exponent_bound, genome_key

from .entries import Entry
from .names import shape_names, slug

__all__ = ["load_run", "keep_downloads_within", "objective_directions", "RunInfo",
           "MAX_DOWNLOADS", "DOWNLOAD_MB"]


class RunInfo(dict):
    """What the index says about the run: its config, counts and objective names."""


def _finite(v) -> bool:
    return isinstance(v, int | float) and math.isfinite(v)


#: Final-set shapes that get a 3MF download in the gallery, best first; the others keep
#: their "make it yourself" command and 3D view (a 3-objective front can hold many more
#: shapes than a population, and each 3MF is up to a megabyte and a half).
MAX_DOWNLOADS = 24
#: Megabytes of 3MF downloads a run's gallery holds at most: the first of the final set,
#: best first, whose files together fit (the demo run's gallery stays near 25 MB).
DOWNLOAD_MB = 8.0


def load_run(run_dir: str | Path, *, max_shapes: int = 500, per_objective: int = 10,
             turntables: int = 30, max_downloads: int = MAX_DOWNLOADS,
             download_mb: float = DOWNLOAD_MB) -> tuple[list[Entry], RunInfo]:
    """Read a run folder into gallery entries (see the module docstring for the choice).

    Parameters
    ----------
    run_dir : path
        The run folder.
    max_shapes, per_objective, turntables : int
        Which shapes get pages, and which get turntables (see the module docstring).
    max_downloads : int
        At most this many of the final set (best first) get a 3MF download...
    download_mb : float
        ...and only while their ``best/`` files together fit in this many megabytes
        (a shape whose ``best/`` lacks its 3MF gets one made; the builder checks the
        budget again then, see :func:`keep_downloads_within`).

    Raises
    ------
    ParameterError
        When the folder is not a run folder (no ``config.json`` or ``run.sqlite``).
    """
    run_dir = Path(run_dir)
    cfg_path, db_path = run_dir / "config.json", run_dir / STORE_NAME
    if not cfg_path.is_file() or not db_path.is_file():
        raise ParameterError(f"{run_dir} is not a run folder (it needs config.json and "
                             f"{STORE_NAME}, as 'gielis evolve' writes)")
    try:
        doc = read_json(cfg_path)
        cfg = doc["config"]
    except (ValueError, KeyError) as e:
        raise ParameterError(f"{cfg_path}: not a run config ({e})") from None
    # An interactive run keeps the objectives as given (faces:min) in objective_specs; an
    # evolve run keeps them so in objectives. The gallery reads each direction from them.
    objectives, directions = objective_directions(cfg.get("objective_specs")
                                                  or cfg.get("objectives") or [])
    kind = cfg.get("genome", "supershape")
    space_name = "donut" if kind == "donut" else cfg.get("range", "0-60")
    resolution = int(cfg.get("resolution") or 0)  # 0: per genome (gielis.shapes.mesh_for)
    summary = {}
    if (run_dir / "summary.json").is_file():
        summary = read_json(run_dir / "summary.json")

    store = RunStore(db_path)
    try:
        rows = store.evaluations()
        history = store.summaries()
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
    slug_of: dict[str, str] = {}
    finals: list[tuple[int, Entry]] = []
    names = shape_names(order)
    for n, k in enumerate(order):
        r = by_key[k]
        # the run's one mesh per genome, as the runner exported best/ (0: per genome)
        res = resolution
        e = Entry(slug=slug(f"g{r['generation']}-{r['idx']}", k), title=names[n],
                  position=f"generation {r['generation']} · #{r['idx']}",
                  source=("genome", space_name, r["genome"], res),
                  measures={m: (math.nan if v is None else float(v))
                            for m, v in r["measures"].items()},
                  reasons=dict(r["reasons"] or {}), genome=dict(r["genome"]),
                  genome_kind=kind, generation=r["generation"], featured=n < turntables,
                  download_mm=PRINT_SIZE_MM)
        if k in final_keys:
            _mark_final(e, final_keys[k], best)
            finals.append((final_keys[k], e))
        entries.append(e)
        slug_of[k] = e.slug
    sliced = _sliced(best)
    for rank, e in finals:  # gielis evolve --slicer wrote PrusaSlicer's fields there
        e.slicer = sliced.get(rank) or e.slicer
    _choose_downloads(finals, best, max_downloads, download_mb * 1e6)
    _link_lineage(entries, rows, slug_of)
    here = run_dir.resolve()
    # A folder called just "run" (make demo's out/demo/run) reads better with its parent.
    name = f"{here.parent.name}/{here.name}" if here.name in ("run", "runs") else here.name
    info = RunInfo(name=name, config=cfg, objectives=objectives, directions=directions,
                   evaluations=len(rows), distinct=len(by_key) + infeasible,
                   infeasible=infeasible, generations=summary.get("generations"),
                   final=len(final_keys), shown=len(entries),
                   featured=sum(e.featured for e in entries), kind=kind,
                   taste=summary.get("taste") or None,
                   history=[{"generation": h["generation"], "hv": h.get("hv"),
                             "best": h.get("best") or {}} for h in history])
    old = below_exponent_bound((r["genome"] for r in rows), str(run_dir))
    info["notes"] = [old] if old else []
    return entries, info


def objective_directions(specs) -> tuple[list[str], dict[str, str]]:
    """Return the run's objective names and the direction each was given (``faces:min``).

    Parameters
    ----------
    specs : list of str
        The objectives as the run was told them: a measure output, optionally with
        ``:max`` or ``:min`` (other ``KIND:ARGUMENT`` objectives keep their whole name).

    Returns
    -------
    names : list of str
        The output names the run's measures are stored under.
    directions : dict of str to str
        ``"maximize"`` or ``"minimize"`` for the objectives given a direction.

    Examples
    --------
    >>> objective_directions(["rating", "faces:min"])
    (['rating', 'faces'], {'faces': 'minimize'})
    """
    names, directions = [], {}
    for spec in specs:
        name, _, way = str(spec).partition(":")
        if way in ("max", "min"):
            directions[name] = "maximize" if way == "max" else "minimize"
        else:
            name = str(spec)
        names.append(name)
    return names, directions


def _mark_final(e: Entry, i: int, best: Path) -> None:
    """Mark a final-set entry (its position says so) and reuse its ``best/`` picture."""
    e.final = True
    e.position = f"final set #{i} · generation {e.generation}"
    if (best / f"{i:02d}.png").is_file():
        e.reuse["thumb"] = str(best / f"{i:02d}.png")


def _choose_downloads(finals: list[tuple[int, Entry]], best: Path, most: int,
                      budget: float) -> None:
    """Give the final set's first shapes, best first, 3MF downloads while they fit.

    A shape whose ``best/`` holds its 3MF reuses it and counts its size; one without (a
    run exported with fewer files, or none) gets one made by the gallery, which then
    checks the budget with the made file's size (:func:`keep_downloads_within`).
    """
    spent = 0
    for i, e in sorted(finals, key=lambda p: p[0]):
        path = best / f"{i:02d}.3mf"
        size = path.stat().st_size if path.is_file() else 0
        if i >= most or spent + size > budget:
            break
        spent += size
        e.download = True
        if path.is_file():
            e.reuse["3mf"] = str(path)


def keep_downloads_within(entries: list[Entry], files: Path, budget_mb: float) -> int:
    """Delete the downloads past the budget: those in ``files`` fit, best first, in order.

    Parameters
    ----------
    entries : list of Entry
        The gallery's shapes; the final set first, best first (as :func:`load_run`
        orders them).
    files : Path
        The gallery's ``files/`` folder.
    budget_mb : float
        Megabytes the downloads may hold together.

    Returns
    -------
    int
        The bytes of the downloads kept.
    """
    spent, full = 0, False
    for e in entries:
        path = files / f"{e.slug}.3mf"
        if not e.download or not path.is_file():
            continue
        size = path.stat().st_size
        full = full or spent + size > budget_mb * 1e6
        if full:
            path.unlink()
            e.download = False
        else:
            spent += size
    return spent


def _link_lineage(entries: list[Entry], rows: list[dict], slug_of: dict) -> None:
    """Fill ``parents``/``children`` from the store's ``parents`` (genome keys), if any."""
    entry_of = {e.slug: e for e in entries}
    for r in rows:
        child = slug_of.get(r["key"])
        for pk in r.get("parents") or []:
            parent = slug_of.get(pk)
            if child and parent and parent != child:
                if parent not in entry_of[child].parents:
                    entry_of[child].parents.append(parent)
                if child not in entry_of[parent].children:
                    entry_of[parent].children.append(child)


def _sliced(best: Path) -> dict[int, dict]:
    """Return the ``slicer_*`` fields of best/front.json by rank (``gielis evolve --slicer``)."""
    try:
        doc = json.loads((best / "front.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return {int(m["rank"]): m["slicer"] for m in doc
            if isinstance(m, dict) and m.get("slicer") and "rank" in m}
