"""The measure step of file scoring: which measures apply to files, and running them.

A *scorer* is any picklable function ``scorer(mesh, names, **render_opts) -> (scores,
reasons)``; :func:`aesthetics.files.score_files` takes one so the batch machinery can be
tested with a stand-in, and the default one below runs the registry's measures with the
process's cached renderer (one per worker, DESIGN.md).
"""

from __future__ import annotations

import math

import trimesh

from .registry import Measure, NotApplicable, default_names, measures

__all__ = ["file_measures", "output_names", "registry_scorer", "RENDER_SIZE", "RENDER_VIEWS"]

#: Rendering settings for view-based measures: the ones DESIGN.md measured (42 views, 128 px).
RENDER_SIZE = 128
RENDER_VIEWS = "icosphere-42"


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
    """Score ``mesh`` with the named registry measures.

    Views are rendered once, only if some measure needs them, with the process's cached
    renderer (:func:`render.get_renderer`). A measure that does not apply, or fails on this
    mesh, gives NaN for each of its outputs with the reason, so one odd file never loses the
    other scores.
    """
    reg = measures()
    chosen = [reg[n] for n in names]
    viewset = None
    if any("views" in m.needs for m in chosen):
        import render  # imported here: it picks the OpenGL platform, workers only need it now

        viewset = render.get_renderer(size, views).render(mesh, channels=("silhouette", "depth"))
    scores: dict[str, float] = {}
    reasons: dict[str, str] = {}
    inputs = {"mesh": mesh, "views": viewset, "genome": None}
    for m in chosen:
        _run_one(m, inputs, scores, reasons)
    return scores, reasons


def _run_one(m: Measure, inputs: dict, scores: dict, reasons: dict) -> None:
    try:
        value = m.func(**{k: inputs[k] for k in m.needs})
    except NotApplicable as e:
        _all_nan(m, str(e), scores, reasons)
        return
    except Exception as e:  # a measure failing on one file must not stop the batch
        _all_nan(m, f"{m.name} failed: {type(e).__name__}: {_one_line(e)}", scores, reasons)
        return
    values = value if isinstance(value, dict) else {m.outputs[0]: value}
    for o in m.outputs:
        v = values.get(o, math.nan)
        scores[o] = float(v) if v is not None else math.nan
        if math.isnan(scores[o]):
            reasons.setdefault(o, f"{m.name} gave no value")


def _all_nan(m: Measure, reason: str, scores: dict, reasons: dict) -> None:
    for o in m.outputs:
        scores[o] = math.nan
        reasons[o] = reason


def _one_line(e: BaseException) -> str:
    text = str(e).strip()
    return text.splitlines()[0][:200] if text else type(e).__name__
