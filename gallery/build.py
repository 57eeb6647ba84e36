"""The two builders: a gallery of a run folder and a gallery of scored files."""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable, Iterable
from pathlib import Path

import numpy as np

from gielis.evolve.fit import Fit
from gielis.evolve.runner import ORIGINAL_NAME
from gielis.filescore.load import prepare_mesh
from gielis.render.pictures import compare_sheet, save_png
from gielis.shapes.errors import GielisError

from .entries import Entry
from .plots import pair_plots
from .render_jobs import progress_line, run_jobs
from .run_source import DOWNLOAD_MB, MAX_DOWNLOADS, keep_downloads_within, load_run
from .scores_source import load_scores
from .site import axis_labels, write_site

__all__ = ["build_run_gallery", "build_scores_gallery", "BuildReport", "GalleryExists"]


class GalleryExists(GielisError):
    """``out_dir`` is not empty and ``force`` is False (or it holds something else).

    Attributes
    ----------
    path : str
        The folder.
    is_gallery : bool
        True when it holds a gallery (``force=True`` replaces it); False when it holds
        other files, which are never replaced.
    """

    def __init__(self, path, *, is_gallery: bool):
        what = ("holds a gallery: build with force=True to replace it" if is_gallery else
                "holds other files (no index.html): only a gallery is ever replaced")
        super().__init__(f"{path} already exists and {what}, or choose another folder")
        self.path, self.is_gallery = str(path), is_gallery


class BuildReport(dict):
    """What a build did: ``index`` (path), ``shapes``, ``failed``, ``seconds`` per phase.

    It is path-like too: ``Path(report)`` is the gallery's ``index.html``, so callers that
    only want the page to open can treat the builders as returning its path.
    """

    def __fspath__(self) -> str:
        return str(self["index"])


def _render(entries: list[Entry], out: Path, *, workers: int, downloads: bool,
            progress: Callable[[int, int], None] | None) -> list[str]:
    jobs = [{"slug": e.slug, "source": e.source, "out": str(out), "featured": e.featured,
             "reuse": e.reuse, "printability": e.printability is None,
             "downloads": downloads and e.download, "size_mm": e.download_mm}
            for e in entries]
    by_slug = {e.slug: e for e in entries}
    problems = []
    for res in run_jobs(jobs, workers=workers, progress=progress):
        e = by_slug[res["slug"]]
        if res["error"]:
            problems.append(f"{e.title}: {res['error']}")
            e.featured = False
        if res["printability"] is not None:
            e.printability = res["printability"]
        e.fingerprint = res["fingerprint"]
        e.look = res.get("look")
        if e.download_mm is None and (e.printability or {}).get("size_mm"):
            e.download_mm = max(e.printability["size_mm"])
        if not downloads:
            e.download = False
    _mark_duplicates(entries)
    return problems


def _mark_duplicates(entries: list[Entry]) -> None:
    """Point each entry whose surface an earlier one already drew at that one (``same_as``).

    Genomes differing only in genes that change nothing (n11-n13 when m1 = 0, ...) draw
    the same surface: the gallery shows the first and marks the others.
    """
    first: dict[str, str] = {}
    for e in entries:
        if e.fingerprint is None:
            continue
        e.same_as = first.setdefault(e.fingerprint, e.slug)
        if e.same_as == e.slug:
            e.same_as = None


#: Two shapes whose pictures' small grey copies differ by less than this on average (0-1
#: of the grey scale) look alike on a card: the later is folded behind the earlier.
FOLD_TOLERANCE = 0.012


def prints(e: Entry) -> bool | None:
    """Whether the shape passes the print checks (None: not checked)."""
    return None if not e.printability else bool(e.printability.get("ok"))


def fold_near_duplicates(entries: list[Entry], tolerance: float = FOLD_TOLERANCE) -> int:
    """Fold each shape that looks like an earlier card behind it; returns how many.

    Same surfaces (``same_as``) fold always; others when their pictures' grey copies
    (``look``) differ by less than ``tolerance`` on average, and both are in the final set
    or both not, and both print or both do not (a fold never hides a better badge).

    Parameters
    ----------
    entries : list of Entry
        In the order the gallery lists them (the first of a group keeps its card).
    tolerance : float
        See :data:`FOLD_TOLERANCE`.
    """
    by_slug = {e.slug: e for e in entries}
    leaders: list[tuple[Entry, np.ndarray]] = []
    folded = 0
    for e in entries:
        e.fold_into, e.folded = None, []
    for e in entries:
        look = np.asarray(e.look, dtype=float) if e.look else None
        target = by_slug.get(e.same_as) if e.same_as else None
        if target is None and look is not None:
            for lead, lv in leaders:
                if (lead.final == e.final and prints(lead) == prints(e)
                        and lv.shape == look.shape
                        and float(np.abs(lv - look).mean()) < tolerance):
                    target = lead
                    break
        while target is not None and target.fold_into:
            target = by_slug[target.fold_into]
        if target is not None and target is not e:
            e.fold_into = target.slug
            target.folded.append(e.slug)
            folded += 1
        elif look is not None:
            leaders.append((e, look))
    return folded


def _prepare_out(out_dir, force: bool) -> Path:
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise GielisError(f"{out} exists and is not a folder; give a folder for the gallery")
    if out.is_dir() and any(out.iterdir()):
        is_gallery = (out / "index.html").is_file()
        if not force or not is_gallery:
            raise GalleryExists(out, is_gallery=is_gallery)
        for sub in ("img", "files", "shapes", "static", "meshes"):
            shutil.rmtree(out / sub, ignore_errors=True)
    for sub in ("img", "files", "shapes", "static", "meshes"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    return out


def _stderr_progress() -> Callable[[int, int], None]:
    return progress_line(sys.stderr)


def build_run_gallery(run_dir: str | Path, out_dir: str | Path, *, workers: int = 2,
                      max_shapes: int = 500, per_objective: int = 10, turntables: int = 30,
                      downloads: bool = True, max_downloads: int = MAX_DOWNLOADS,
                      download_mb: float = DOWNLOAD_MB, force: bool = False,
                      progress: Callable[[int, int], None] | None | bool = True
                      ) -> BuildReport:
    """Write a static gallery of a ``gielis evolve`` run folder into ``out_dir``.

    Parameters
    ----------
    run_dir : path
        The run folder (``config.json``, ``run.sqlite``, ``summary.json``, ``best/``).
    out_dir : path
        The gallery folder; created if missing. Open ``out_dir/index.html`` from disk.
    workers : int
        Spawned worker processes for the pictures (1: render in this process).
    max_shapes, per_objective, turntables : int
        Which shapes get pages, and which get turntables: see :mod:`gallery.run_source`.
    downloads : bool
        Give the final set 3MF downloads (copied from ``best/``).
    max_downloads, download_mb : int, float
        At most this many of them, best first, and only while their files together fit
        in this many megabytes (the rest keep the command and the 3D view).
    force : bool
        Replace the gallery already in ``out_dir`` (else a non-empty folder is refused).
    progress : callable or bool
        ``progress(done, total)``; True prints a line on stderr, False nothing.

    Returns
    -------
    BuildReport
    """
    t0 = time.perf_counter()
    entries, info = load_run(run_dir, max_shapes=max_shapes, per_objective=per_objective,
                             turntables=turntables, max_downloads=max_downloads,
                             download_mb=download_mb)
    for note in info["notes"]:  # an older run's genomes outside today's bounds
        print(f"gielis gallery: {note}", file=sys.stderr)
    out = _prepare_out(out_dir, force)
    t1 = time.perf_counter()
    problems = _render(entries, out, workers=workers, downloads=downloads,
                       progress=_stderr_progress() if progress is True else progress or None)
    keep_downloads_within(entries, out / "files", download_mb)
    # Printable shapes first (a run made without a print constraint holds both); the
    # order within each stays the run's (final set first, best first).
    entries.sort(key=lambda e: prints(e) is False)
    fold_near_duplicates(entries)
    t2 = time.perf_counter()
    cfg = info["config"]
    objectives = [o for o in info["objectives"]]
    measure_names = list(dict.fromkeys(objectives + [k for e in entries for k in e.measures]))
    plots = (pair_plots(entries, objectives, labels=axis_labels(objectives, info["directions"]))
             if len(objectives) >= 2 else [])
    t3 = time.perf_counter()
    facts = [("algorithm", cfg.get("algorithm", "?")), ("genome", info["kind"]),
             ("range", cfg.get("range", "—") if info["kind"] != "donut" else "—"),
             ("generations", info["generations"] or "—"), ("population", cfg.get("pop", "—")),
             ("evaluations", info["evaluations"]), ("infeasible", info["infeasible"]),
             ("final set", info["final"]), ("shown", info["shown"]), ("seed", cfg.get("seed"))]
    lede = (f"Shapes evolved with {cfg.get('algorithm', '?')} towards "
            f"{', '.join(objectives) or 'its objectives'}. The final set (the best "
            "trade-offs found) comes first; open a shape to turn it in 3D, download it or "
            "make it yourself.")
    gens = sorted({e.generation for e in entries if e.generation is not None})
    original = _original(Path(run_dir), out)
    index = write_site(out, entries, title=f"Run {info['name']}", lede=lede, facts=facts,
                       columns=measure_names, plots=plots, generations=gens,
                       table_title="Shapes of the run", featured=info["featured"],
                       space_label=None if info["kind"] == "donut" else cfg.get("range"),
                       objectives=objectives, history=info["history"],
                       directions=info["directions"], taste=info.get("taste"),
                       about=f"{info['shown']} shapes · {cfg.get('algorithm', '?')} · "
                             f"{info['generations'] or '—'} generations",
                       original=original)
    t4 = time.perf_counter()
    return BuildReport(index=index, shapes=len(entries), failed=problems,
                       seconds={"read": t1 - t0, "render": t2 - t1, "plots": t3 - t2,
                                "pages": t4 - t3, "total": t4 - t0})


def _original(run_dir: Path, out: Path) -> dict | None:
    """Picture a seeded run's object above the shape fitted to it, for the index."""
    own = run_dir / ORIGINAL_NAME
    if not own.is_file():
        return None
    fit = Fit.read(own)
    fitted = fit.mesh(128)
    try:
        obj, _, _ = prepare_mesh(fit.source)
        what = f"{Path(fit.source).name} (top row) and the supershape fitted to it"
    except GielisError:  # the object's file has moved since the fit: show the fit alone
        obj, what = fitted, f"the supershape fitted to {Path(fit.source).name} (moved since)"
    image, iou = compare_sheet(obj, fitted, labels=("object", "fit"))
    save_png(out / "img" / "original.png", image, colors=256)
    genes = ", ".join(f"{k}={v:g}" for k, v in fit.genome.items())
    caption = (f"{what}, from the same views: Chamfer distance {fit.chamfer:.3g} "
               f"({100 * fit.chamfer_relative:.1f} % of the object's diagonal), silhouettes "
               f"agree by IoU {iou.mean():.2f} on average. The run started around its genes "
               f"({genes}); distance_to_original says how far each shape has gone.")
    return {"img": "img/original.png", "caption": caption,
            "alt": f"{Path(fit.source).name} and its fitted supershape from 12 views"}


def build_scores_gallery(source: str | Path | Iterable, out_dir: str | Path, *,
                         workers: int = 2, sort: str | None = None, turntables: int = 30,
                         downloads: bool = True, force: bool = False,
                         progress: Callable[[int, int], None] | None | bool = True
                         ) -> BuildReport:
    """Write a static gallery of scored files: the ranking, each file's page, the failures.

    Parameters
    ----------
    source : path or iterable
        A ``gielis score --json`` file, or the records themselves (``FileResult`` objects
        or their dicts), as ``gielis score --gallery`` passes them.
    out_dir : path
        The gallery folder; created if missing.
    workers : int
        Spawned worker processes for the pictures (1: render in this process).
    sort : str, optional
        The score that ranks the files (default: the batch's first score).
    turntables : int
        How many of the top-ranked files get the four-view strip.
    downloads : bool
        Write a 3MF file for every scored file, at the size its print check read it at
        (its own size, in the batch's units).
    force : bool
        Replace the gallery already in ``out_dir`` (else a non-empty folder is refused).
    progress : callable or bool
        ``progress(done, total)``; True prints a line on stderr, False nothing.
    """
    t0 = time.perf_counter()
    entries, failed, info = load_scores(source, sort=sort, turntables=turntables)
    for e in entries:
        e.download = True
        if e.printability and e.printability.get("size_mm"):
            e.download_mm = max(e.printability["size_mm"])
    out = _prepare_out(out_dir, force)
    t1 = time.perf_counter()
    problems = _render(entries, out, workers=workers, downloads=downloads,
                       progress=_stderr_progress() if progress is True else progress or None)
    fold_near_duplicates(entries)
    t2 = time.perf_counter()
    names = list(dict.fromkeys(k for e in entries for k in e.measures))
    sort_name = info["sort"]
    if sort_name in names:
        names.remove(sort_name)
        names.insert(0, sort_name)
    facts = [("files", info["files"]), ("scored", info["scored"]), ("failed", info["failed"]),
             ("ranked by", sort_name or "—")]
    lede = (f"{info['scored']} scored files, ranked by {sort_name or 'their first score'} "
            "(best first). Open a file to turn it in 3D and read its scores."
            + (f" {info['failed']} files could not be scored; they are listed below."
               if info["failed"] else ""))
    index = write_site(out, entries, title="Scored files", lede=lede, facts=facts,
                       about=f"{info['scored']} files · ranked by {sort_name or '—'}",
                       columns=names, plots=[], failed=failed, ranked=True,
                       table_title="Ranking", featured=info["featured"])
    t3 = time.perf_counter()
    return BuildReport(index=index, shapes=len(entries), failed=problems,
                       seconds={"read": t1 - t0, "render": t2 - t1, "pages": t3 - t2,
                                "total": t3 - t0})
