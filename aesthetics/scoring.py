"""``score``: run a set of measures on one shape, rendering its views only when needed."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

import gielis.render as render

from .meshfacts import facts
from .registry import Measure, NotApplicable, default_names, get

__all__ = ["score", "render_views", "Scores", "VIEW_SIZE", "VIEW_SET", "CHANNELS"]

#: How :func:`score` renders views it was not given: 64 views at 128 px, orthographic.
VIEW_SIZE = 128
# Fibonacci directions, not an icosphere's: those come in antipodal pairs and an
# orthographic view from -d is the mirror image of the one from d, so for mirror-invariant
# descriptors the icosphere's 42 show only 21 distinct views. 64 rather than 42: at 42,
# view_complexity moves up to 4.3 % between poses, about the gap between the cube preset
# and the star, so their documented order held in only 5 of 8 poses; at 64 the deviations
# are 0.4-2.0 % and sphere < ellipsoid < cube < star holds in every pose tested, for 1.5 x
# the rendering (benchmarks/RESULTS.md).
VIEW_SET = render.DEFAULT_VIEWS
CHANNELS = ("silhouette", "depth")


class Scores(dict):
    """A flat ``dict[str, float]`` of scores; ``reasons`` maps each NaN score to why.

    ``reasons`` is filled when :func:`score` is called with ``explain=True`` (empty
    otherwise); it holds one entry per NaN output.
    """

    def __init__(self, *args, reasons: dict[str, str] | None = None, **kw):
        super().__init__(*args, **kw)
        self.reasons: dict[str, str] = dict(reasons or {})


def _resolve(names) -> list[Measure]:
    if names is None:
        names = default_names()
    elif isinstance(names, str):
        names = [names]
    out, seen = [], set()
    for n in names:
        m = get(n)
        if m.name not in seen:
            seen.add(m.name)
            out.append(m)
    return out


def _requested(names, options) -> tuple[list[Measure], dict]:
    """Return the measures asked for and their options, checked to name only those."""
    chosen = _resolve(names)
    options = dict(options or {})
    unknown = [k for k in options if k not in {m.name for m in chosen}]
    if unknown:
        raise ValueError(f"options given for measure(s) not requested: {unknown}")
    return chosen, options


def render_views(mesh, measures: Iterable[str] | str | None = None, *, size: int = VIEW_SIZE,
                 views: str = VIEW_SET, cull: bool | str | None = None):
    """Render the views the named measures need, once; ``None`` when none needs views.

    The one place that decides whether a shape is rendered for scoring: :func:`score`,
    the evolution's evaluation and file scoring all call it. It uses the process's cached
    renderer (:func:`gielis.render.get_renderer`), so a worker process keeps one renderer.

    Parameters
    ----------
    mesh : trimesh.Trimesh or None
        The shape; ``None`` renders nothing.
    measures : iterable of str or str, optional
        Registry or output names, as for :func:`score` (default: the default set).
    size : int
        Pixels on a side of each view.
    views : str
        A viewpoint set name (:data:`gielis.render.VIEWPOINT_SETS`).
    cull : bool, "if-closed" or None
        Back-face culling; ``None`` leaves the renderer's default (on), ``"if-closed"``
        culls only a watertight, consistently wound mesh (culling an open or badly wound
        one would drop faces seen through its holes).

    Returns
    -------
    gielis.render.ViewSet or None
        Silhouette and depth views (:data:`CHANNELS`), or ``None`` when no measure needs them.
    """
    if mesh is None or not any("views" in m.needs for m in _resolve(measures)):
        return None
    if cull == "if-closed":
        # The edge facts the measures share answer it (trimesh's own checks cost 8 ms more).
        mf = facts(mesh)
        cull = bool(mf.watertight and mf.winding_consistent)
    return render.get_renderer(size, views).render(mesh, channels=CHANNELS, cull=cull)


def score(mesh, views=None, genome: Mapping[str, float] | None = None,
          measures: Iterable[str] | str | None = None, explain: bool = False,
          options: Mapping[str, Mapping] | None = None) -> Scores:
    """Score one shape with registered measures.

    Parameters
    ----------
    mesh : trimesh.Trimesh or None
        The shape. Measures that need a mesh are NaN without one.
    views : render.ViewSet, optional
        Precomputed views. When a requested measure needs views and none are given they are
        rendered once, lazily, by the process's renderer
        (``render.get_renderer(VIEW_SIZE, VIEW_SET)``: 128 px, fibonacci-64, silhouette and depth).
    genome : mapping, optional
        The genes, for the formula-based measures (NaN without).
    measures : iterable of str or str, optional
        Registry names (see :func:`aesthetics.measures`) or output names (which run their
        measure, with all its outputs); default :data:`aesthetics.DEFAULT`.
    explain : bool
        Fill ``Scores.reasons`` with the reason for each NaN.
    options : mapping, optional
        Keyword options per measure, e.g. ``{"thinnest_wall": {"size_mm": 50}}``.

    Returns
    -------
    Scores
        ``dict[str, float]`` keyed by each measure's outputs (``normal_hist_dfn``, ...), in
        request order; NaN where a measure does not apply, with ``.reasons`` (explain=True).

    Raises
    ------
    ValueError
        For an unknown measure name or malformed inputs (a measure's own checks).

    Examples
    --------
    >>> import trimesh
    >>> s = score(trimesh.creation.box(), measures=["axis_symmetry", "paper_fitness"],
    ...           explain=True)
    >>> s["axis_symmetry"] > 0.99, math.isnan(s["paper_fitness"]), sorted(s.reasons)
    (True, True, ['paper_fitness'])
    """
    chosen, options = _requested(measures, options)
    out = Scores()
    if views is None:
        views = render_views(mesh, [m.name for m in chosen])
    inputs = {"mesh": mesh, "views": views, "genome": genome}
    for m in chosen:
        try:
            if "views" in m.needs and inputs["views"] is None:
                raise NotApplicable("no views and no mesh to render them from")
            val = m.func(**{k: inputs[k] for k in m.needs}, **options.get(m.name, {}))
        except NotApplicable as exc:
            for o in m.outputs:
                out[o] = math.nan
                if explain:
                    out.reasons[o] = f"{m.name}: {exc}"
            continue
        vals = val if isinstance(val, Mapping) else {m.outputs[0]: val}
        for o in m.outputs:
            v = float(vals[o])
            out[o] = v
            if explain and math.isnan(v):
                out.reasons[o] = f"{m.name}: undefined for this input"
    return out

