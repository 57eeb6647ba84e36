"""The measure step of file scoring: which measures apply to files, and running them.

A *scorer* is any picklable function ``scorer(mesh, names, **render_opts) -> (scores,
reasons)``; :func:`gielis.filescore.batch.score_files` takes one so the batch machinery can be
tested with a stand-in, and the default one below runs the registry's measures with the
process's cached renderer (one per worker, DESIGN.md).
"""

from __future__ import annotations

import math

import gielis.aesthetics as aesthetics
import trimesh
from gielis.aesthetics.meshfacts import facts
from gielis.aesthetics.registry import default_names, measures

__all__ = ["file_measures", "output_names", "registry_scorer", "RENDER_SIZE", "RENDER_VIEWS"]

#: Rendering settings for view-based measures: the ones DESIGN.md measured (42 views, 128 px).
from gielis.aesthetics.scoring import VIEW_SET as RENDER_VIEWS  # noqa: E402
from gielis.aesthetics.scoring import VIEW_SIZE as RENDER_SIZE  # noqa: E402


def file_measures(names: list[str] | tuple[str, ...] | None = None) -> tuple[str, ...]:
    """The measure names to score files with, checked.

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
    """The flat score names the measures ``names`` yield, in order."""
    reg = measures()
    return tuple(o for n in names for o in reg[n].outputs)


def registry_scorer(mesh: trimesh.Trimesh, names: tuple[str, ...], *,
                    size: int = RENDER_SIZE, views: str = RENDER_VIEWS
                    ) -> tuple[dict[str, float], dict[str, str]]:
    """Score ``mesh`` with the named measures through :func:`aesthetics.score`.

    Views are rendered once, only if some measure needs them, with the process's cached
    renderer (:func:`render.get_renderer`). A measure that does not apply gives NaN with
    the reason; one that fails on this mesh does too (it is re-run alone to find which), so
    one odd file never loses the other scores.
    """
    score = aesthetics.score
    reg = measures()
    viewset = None
    if any("views" in reg[n].needs for n in names):
        # imported here: it picks the OpenGL platform, workers only need it now
        import gielis.render as render

        # Back-face culling is exact only for a closed, consistently wound mesh; on an open
        # or badly wound file it would drop faces seen through the holes.
        # The edge facts the measures share answer it (trimesh's own checks cost 8 ms more).
        mf = facts(mesh)
        cull = bool(mf.watertight and mf.winding_consistent)
        viewset = render.get_renderer(size, views).render(mesh, channels=("silhouette", "depth"),
                                                          cull=cull)
    try:
        s = score(mesh, views=viewset, measures=list(names), explain=True)
        return dict(s), dict(s.reasons)
    except Exception:  # noqa: BLE001  (isolate the failing measure below)
        pass
    scores: dict[str, float] = {}
    reasons: dict[str, str] = {}
    for n in names:
        try:
            s = score(mesh, views=viewset, measures=[n], explain=True)
            scores.update(s)
            reasons.update(s.reasons)
        except Exception as e:  # a measure failing on one file must not stop the batch
            for o in reg[n].outputs:
                scores[o] = math.nan
                reasons[o] = f"{n} failed: {type(e).__name__}: {_one_line(e)}"
    return scores, reasons


def _one_line(e: BaseException) -> str:
    text = str(e).strip()
    return text.splitlines()[0][:200] if text else type(e).__name__
