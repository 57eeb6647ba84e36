"""The measure step of file scoring: which measures apply to files, and running them.

A *scorer* is any picklable function ``scorer(mesh, names, **render_opts) -> (scores,
reasons)``; :func:`gielis.filescore.batch.score_files` takes one so the batch machinery can be
tested with a stand-in, and the default one below runs the registry's measures with the
process's cached renderer (one per worker).
"""

from __future__ import annotations

import math

import numpy as np
import trimesh

import gielis.aesthetics as aesthetics
from gielis.aesthetics import render_views
from gielis.aesthetics.registry import default_names, measures

__all__ = ["file_measures", "output_names", "registry_scorer", "RENDER_SIZE", "RENDER_VIEWS",
           "MIN_COVERAGE", "BLANK_VIEWS", "view_coverage", "blank_views_reason"]

#: Rendering settings for view-based measures: those of aesthetics.score (64 views, 128 px).
from gielis.aesthetics.scoring import VIEW_SET as RENDER_VIEWS  # noqa: E402
from gielis.aesthetics.scoring import VIEW_SIZE as RENDER_SIZE  # noqa: E402


def file_measures(names: list[str] | tuple[str, ...] | None = None) -> tuple[str, ...]:
    """Return the measure names to score files with, checked.

    ``None`` gives the default set less the measures that need a genome: a file has none,
    so they could only ever be NaN.

    Raises
    ------
    ValueError
        For an unknown name, or one that needs a genome, naming the usable ones.
    """
    reg = measures()
    usable = [n for n, m in reg.items() if "genome" not in m.needs]
    if names is None:
        return tuple(n for n in default_names() if n in usable)
    out = []
    for n in names:
        # An output name (normal_hist_dfn) stands for the measure that yields it.
        n = next((m.name for m in reg.values() if n in m.outputs), n) if n not in reg else n
        if n not in reg:
            raise ValueError(f"unknown measure {n!r}; for files use one of {', '.join(usable)}")
        if n not in usable:
            raise ValueError(f"measure {n!r} needs a genome (formula genes), which a mesh file "
                             f"does not have; for files use one of {', '.join(usable)}")
        if n not in out:
            out.append(n)
    if not out:
        raise ValueError("no measures given")
    return tuple(out)


def output_names(names: tuple[str, ...]) -> tuple[str, ...]:
    """Return the flat score names the measures ``names`` yield, in order.

    Parameters
    ----------
    names : tuple of str
        Registry measure names.
    """
    reg = measures()
    return tuple(o for n in names for o in reg[n].outputs)


#: A mesh whose views cover less than this fraction of their pixels (median of the views)
#: is "nearly blank": a needle, a flat sliver seen edge-on, or small parts far apart, all
#: framed to fit the unit sphere. Image measures read such views as featureless (view
#: complexity 0, mirror symmetry 1, as a perfect sphere would score), so they get NaN with
#: :data:`BLANK_VIEWS` as the reason. At 128 px and 42 views a sphere covers 77 %, a 100:1
#: rod 1.4 %, a 300:1 rod 0 % (thinner than a pixel).
MIN_COVERAGE = 0.005

#: The start of the reason given to view-based scores of nearly blank views.
BLANK_VIEWS = "views are nearly blank"


def view_coverage(silhouette) -> float:
    """Median fraction of each view's pixels the shape covers, in [0, 1].

    Parameters
    ----------
    silhouette : (N, H, W) bool array
        The views' coverage masks (``ViewSet.silhouette``).
    """
    sil = silhouette.reshape(len(silhouette), -1)
    return float(np.median(sil.mean(axis=1))) if len(sil) else 0.0


def blank_views_reason(coverage: float, n_views: int) -> str | None:
    """Say why views are too blank to measure, or return None when they are fine.

    Parameters
    ----------
    coverage : float
        :func:`view_coverage` of the views.
    n_views : int
        How many views there are (for the message).
    """
    if coverage >= MIN_COVERAGE:
        return None
    return (f"{BLANK_VIEWS}: the shape covers {100 * coverage:.3g} % of a view's pixels "
            f"(median of {n_views} views; needs {100 * MIN_COVERAGE:.1f} %) - a needle, a "
            "flat sliver or parts far apart; view-based scores would read nothing as "
            "perfection")


def registry_scorer(mesh: trimesh.Trimesh, names: tuple[str, ...], *,
                    size: int = RENDER_SIZE, views: str = RENDER_VIEWS
                    ) -> tuple[dict[str, float], dict[str, str]]:
    """Score ``mesh`` with the named measures through :func:`aesthetics.score`.

    Views are rendered once, only if some measure needs them, with the process's cached
    renderer (:func:`render.get_renderer`). A measure that does not apply gives NaN with
    the reason; one that fails on this mesh does too (it is re-run alone to find which), so
    one odd file never loses the other scores. View-based measures give NaN with a
    :data:`BLANK_VIEWS` reason when the shape covers too few pixels (:data:`MIN_COVERAGE`).

    Parameters
    ----------
    mesh : trimesh.Trimesh
    names : tuple of str
        Registry measure names (checked by :func:`file_measures`).
    size, views : int, str
        Render settings for the view-based measures.
    """
    reg = measures()
    scores: dict[str, float] = {}
    reasons: dict[str, str] = {}
    # Rendered only if a measure needs views. A user's file may be open or badly wound:
    # back faces are culled only when it is closed.
    viewset = render_views(mesh, names, size=size, views=views, cull="if-closed")
    if viewset is not None:
        blank = blank_views_reason(view_coverage(viewset.silhouette), viewset.n_views)
        if blank is not None:
            for n in names:
                if "views" in reg[n].needs:
                    scores.update({o: math.nan for o in reg[n].outputs})
                    reasons.update({o: blank for o in reg[n].outputs})
            names = tuple(n for n in names if "views" not in reg[n].needs)
            viewset = None
    if not names:
        return scores, reasons
    try:
        s = aesthetics.score(mesh, views=viewset, measures=list(names), explain=True)
        return {**scores, **s}, {**reasons, **s.reasons}
    except Exception:  # noqa: BLE001  (isolate the failing measure below)
        pass
    for n in names:
        try:
            s = aesthetics.score(mesh, views=viewset, measures=[n], explain=True)
            scores.update(s)
            reasons.update(s.reasons)
        except Exception as e:  # noqa: BLE001  (one measure failing must not stop a batch)
            for o in reg[n].outputs:
                scores[o] = math.nan
                reasons[o] = f"{n} failed: {type(e).__name__}: {_one_line(e)}"
    return scores, reasons





def _one_line(e: BaseException) -> str:
    text = str(e).strip()
    return text.splitlines()[0][:200] if text else type(e).__name__
