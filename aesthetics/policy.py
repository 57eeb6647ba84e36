"""The one scoring function, :func:`score_shape`, and the frozen policy it scores under.

A generated candidate (evolution), a rated shape (interactive runs), a gallery card and a
user's mesh file are all scored by :func:`score_shape`. What may differ between them is
written down once, as the fields of a :class:`ScoringPolicy`; the two policies in use,
:data:`POLICY_CANDIDATE` and :data:`POLICY_FILE`, differ only in the fields whose reasons
the class docstring gives. A test scores genomes as candidates, exports them to STL and
scores the files with ``gielis score``: the values agree within each measure's tolerance
(tests/aesthetics/test_policy.py).

What every policy shares, because no kind of shape is better served otherwise:

- **Failure isolation is per measure.** A measure that raises on one odd shape gives NaN
  for its outputs with the error as the reason; the other measures keep their values. (A
  candidate whose objective is NaN is infeasible with that reason; a file keeps its other
  scores.)
- **Nearly blank views** (the shape covers under ``min_coverage`` of a view's pixels, the
  median of the views) make every view-based measure NaN with a :data:`BLANK_VIEWS`
  reason: such views read as featureless, which view complexity and mirror symmetry would
  score as a perfect sphere does, so a needle would win an evolution and rank first among
  files.
- **Culling back faces only when the mesh is closed** (``cull="if-closed"``): culling an
  open or badly wound mesh drops the faces seen through its holes. Generated meshes are
  closed except an open donut (a twist that is not a whole number), which is the case the
  rule is for.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from gielis.shapes.errors import ParameterError
from gielis.shapes.io import scale_for_print
from gielis.shapes.printsize import PRINT_SIZE_MM, UNITS
from gielis.shapes.readers import weld
from gielis.shapes.sampling import mesh_for

from .registry import Measure
from .scoring import VIEW_SET, VIEW_SIZE, Scores, _requested, render_views, score

__all__ = ["ScoringPolicy", "POLICY_CANDIDATE", "POLICY_FILE", "score_shape", "shape_mesh",
           "MIN_COVERAGE", "BLANK_VIEWS", "view_coverage", "blank_views_reason",
           "MESH_SOURCES"]

#: A mesh whose views cover less than this fraction of their pixels (median of the views)
#: is "nearly blank": a needle, a flat sliver seen edge-on, or small parts far apart, all
#: framed to fit the unit sphere. At 128 px a sphere covers 77 % of a view, a 100:1 rod
#: 1.4 %, a 300:1 rod 0 % (thinner than a pixel).
MIN_COVERAGE = 0.005

#: The start of the reason given to view-based scores of nearly blank views.
BLANK_VIEWS = "views are nearly blank"

#: Where a policy's mesh comes from: ``"render"``, a genome's one mesh
#: (:func:`gielis.shapes.mesh_for`); ``"file"``, the mesh a
#: user's file holds, as loaded and welded (``gielis.filescore.prepare_mesh``).
MESH_SOURCES = ("render", "file")


@dataclass(frozen=True)
class ScoringPolicy:
    """How a shape is scored: every choice :func:`score_shape` makes, in one frozen value.

    Use :data:`POLICY_CANDIDATE` or :data:`POLICY_FILE`, or
    ``dataclasses.replace(policy, ...)`` for a run's or a call's own render settings and
    print size. The fields where the two policies differ, and why:

    ``size_mm``, ``units``
        A generated shape has no size (a supershape spans about two model units), so its
        print checks run with its longest side at :data:`~gielis.shapes.printsize.PRINT_SIZE_MM`,
        the size it is exported and downloaded at. A user's file has a size, its
        coordinates in its own units (millimetres unless told), so it is checked as it is.
    ``mesh``
        A candidate is meshed from its genome on the render grid; a file is its own mesh.

    Parameters
    ----------
    name : str
        What the policy is for (``"candidate"``, ``"file"``), for messages and records.
    view_size : int
        Pixels on a side of each view the view-based measures read.
    view_set : str
        The viewpoint set (:data:`gielis.render.VIEWPOINT_SETS`).
    cull : bool or "if-closed"
        Back-face culling of the views (module docstring).
    min_coverage : float
        The blank-view rule (module docstring); 0 turns it off.
    size_mm : float or None
        Print checks with the longest side at this many mm; None: at the mesh's own size.
    units : str
        The unit of the mesh's coordinates when ``size_mm`` is None (one of
        :data:`gielis.shapes.printsize.UNITS`).
    mesh : str
        Where the mesh comes from (:data:`MESH_SOURCES`).

    Raises
    ------
    gielis.shapes.ParameterError
        For a field out of its range, naming it.

    Examples
    --------
    >>> POLICY_FILE.size_mm is None, POLICY_CANDIDATE.size_mm
    (True, 60.0)
    >>> [f.name for f in dataclasses.fields(ScoringPolicy)
    ...  if getattr(POLICY_FILE, f.name) != getattr(POLICY_CANDIDATE, f.name)]
    ['name', 'size_mm', 'mesh']
    """

    name: str
    view_size: int = VIEW_SIZE
    view_set: str = VIEW_SET
    cull: bool | str = "if-closed"
    min_coverage: float = MIN_COVERAGE
    size_mm: float | None = PRINT_SIZE_MM
    units: str = "mm"
    mesh: str = "render"

    def __post_init__(self):
        if isinstance(self.view_size, bool) or int(self.view_size) != self.view_size \
                or self.view_size < 8:
            raise ParameterError(f"view_size={self.view_size!r} must be a whole number >= 8")
        if self.cull not in (True, False, "if-closed"):
            raise ParameterError(f"cull={self.cull!r} must be True, False or 'if-closed'")
        if not 0 <= self.min_coverage < 1:
            raise ParameterError(f"min_coverage={self.min_coverage!r} must be in [0, 1)")
        if self.size_mm is not None and not (math.isfinite(self.size_mm) and self.size_mm > 0):
            raise ParameterError(f"size_mm={self.size_mm!r} must be a positive length or None")
        if self.units not in UNITS:
            raise ParameterError(f"units={self.units!r} must be one of {', '.join(UNITS)}")
        if self.mesh not in MESH_SOURCES:
            raise ParameterError(f"mesh={self.mesh!r} must be one of {MESH_SOURCES}")

    def replace(self, **changes) -> ScoringPolicy:
        """Return a copy with ``changes`` (``dataclasses.replace``, checked again)."""
        return dataclasses.replace(self, **changes)

    @property
    def print_options(self) -> dict:
        """``size_mm`` and ``units`` as :func:`gielis.aesthetics.printability` takes them."""
        return {"size_mm": self.size_mm, "units": self.units}


#: Generated shapes: evolution's candidates, interactive runs' rated shapes, run galleries.
POLICY_CANDIDATE = ScoringPolicy("candidate")
#: A user's mesh file, checked for printing at its own size (``gielis score``).
POLICY_FILE = ScoringPolicy("file", size_mm=None, mesh="file")


def view_coverage(silhouette) -> float:
    """Median fraction of each view's pixels the shape covers, in [0, 1].

    Parameters
    ----------
    silhouette : (N, H, W) bool array
        The views' coverage masks (``ViewSet.silhouette``).
    """
    sil = silhouette.reshape(len(silhouette), -1)
    return float(np.median(sil.mean(axis=1))) if len(sil) else 0.0


def blank_views_reason(coverage: float, n_views: int,
                       min_coverage: float = MIN_COVERAGE) -> str | None:
    """Say why views are too blank to measure, or return None when they are fine.

    Parameters
    ----------
    coverage : float
        :func:`view_coverage` of the views.
    n_views : int
        How many views there are (for the message).
    min_coverage : float
        The least coverage that is not blank (:attr:`ScoringPolicy.min_coverage`).
    """
    if coverage >= min_coverage:
        return None
    return (f"{BLANK_VIEWS}: the shape covers {100 * coverage:.3g} % of a view's pixels "
            f"(median of {n_views} views; needs {100 * min_coverage:.1f} %) - a needle, a "
            "flat sliver or parts far apart; view-based scores would read nothing as "
            "perfection")


def shape_mesh(shape, policy: ScoringPolicy = POLICY_CANDIDATE, resolution: int = 0):
    """Mesh a generated shape as ``policy`` scores it: as the file it exports to holds it.

    The genome is meshed as its one mesh (:func:`gielis.shapes.mesh_for`), scaled to the
    print size (longest side ``policy.size_mm``, centred, standing on z = 0:
    :func:`gielis.shapes.io.scale_for_print`), its coordinates rounded to float32 (what an
    STL stores) and its corners welded as loading the file welds them
    (:func:`gielis.shapes.readers.weld`). So the candidate and
    its exported file are one mesh and score alike; and a genome whose radius collapses
    somewhere (a ring of the grid at one point) is scored as the file it prints as, whose
    surface is not a closed manifold there, rather than as a grid that is closed only by
    its vertex numbering.

    Parameters
    ----------
    shape : gielis.Supershape or gielis.Donut
        The shape (``space.shape(genome)``).
    policy : ScoringPolicy
        Its ``mesh`` must be ``"render"`` (a file's mesh is the file's) and its
        ``size_mm`` a length.
    resolution : int
        0: the genome's one mesh; N > 0 a fixed N x N grid (a donut always has its own).

    Raises
    ------
    ParameterError
        For a policy whose mesh is a file's, or without a print size.
    gielis.shapes.GielisError
        When the genome cannot be meshed.

    Examples
    --------
    >>> from gielis import preset
    >>> m = shape_mesh(preset("cube"))
    >>> round(float(m.extents.max()), 3), m.vertices.dtype, m.is_watertight
    (60.0, dtype('float64'), True)
    """
    if policy.mesh != "render" or policy.size_mm is None:
        raise ParameterError(f"policy {policy.name!r} scores a file's own mesh "
                             f"(mesh={policy.mesh!r}, size_mm={policy.size_mm!r}); there is "
                             "no genome to mesh")
    mesh = mesh_for(shape, resolution=resolution)  # the one mesh: rendered, checked, printed
    printed = scale_for_print(mesh, policy.size_mm)  # a new mesh: its vertices are ours
    printed.vertices = np.asarray(printed.vertices, dtype=np.float32).astype(np.float64)
    return weld(printed)


def _takes_print_size(m: Measure) -> bool:
    params = inspect.signature(m.func).parameters
    return "size_mm" in params and "units" in params


def _one_line(e: BaseException) -> str:
    text = str(e).strip()
    return text.splitlines()[0][:200] if text else type(e).__name__


def score_shape(mesh, *, genome: Mapping[str, float] | None = None,
                measures: Iterable[str] | str | None = None,
                policy: ScoringPolicy = POLICY_CANDIDATE, views=None,
                options: Mapping[str, Mapping] | None = None,
                gate: Iterable[str] = ()) -> Scores:
    """Score one shape under ``policy``: the function every scoring path calls.

    Views are rendered once (with the process's renderer), only when a measure needs them,
    at the policy's view set, size and culling; nearly blank views make the view-based
    measures NaN; the measures that take a print size (``print_checks``,
    ``thinnest_wall``) get the policy's; each measure runs alone, so one that fails gives
    NaN with the error as its reason and the others keep their values (module docstring).

    Parameters
    ----------
    mesh : trimesh.Trimesh or None
        The shape (None: only the genome measures can be scored).
    genome : mapping, optional
        The genes, for the formula-based measures (NaN without).
    measures : iterable of str or str, optional
        Registry or output names, as for :func:`gielis.aesthetics.score` (default: the
        default set).
    policy : ScoringPolicy
        :data:`POLICY_CANDIDATE` (default) or :data:`POLICY_FILE`, or a copy of one.
    views : gielis.render.ViewSet, optional
        Views already rendered with the policy's settings (rendered here when needed).
    options : mapping, optional
        More keyword options per measure; they win over the policy's print size.
    gate : iterable of str, optional
        Outputs the shape must pass (>= 1), as a run's ``require``: the measures giving
        them are scored first, and when one fails the others are not scored (NaN, with
        the reason ``not scored: required print_ok is 0``) and no views are drawn. A run
        treats such a shape as infeasible whatever its other values, so they would be
        drawn for nothing (most of a random first generation fails the print checks).

    Returns
    -------
    Scores
        Every output of the measures, in request order; ``reasons`` holds one entry per
        NaN output.

    Raises
    ------
    ValueError
        For an unknown measure name, or options for a measure not requested.

    Examples
    --------
    >>> import trimesh
    >>> s = score_shape(trimesh.creation.box(), measures=["axis_symmetry", "paper_fitness"],
    ...                 policy=POLICY_FILE)
    >>> s["axis_symmetry"] > 0.99, sorted(s.reasons)
    (True, ['paper_fitness'])
    """
    chosen, options = _requested(measures, options)
    out = Scores()
    gate = tuple(gate)
    first = [m for m in chosen if set(m.outputs) & set(gate) and "views" not in m.needs]
    if first:
        _score_each(first, mesh, None, None, genome, policy, options, out)
        failed = [o for o in gate if o in out and not out[o] >= 1]
        if failed:
            why = f"not scored: required {failed[0]} is {out[failed[0]]:g}"
            for m in chosen:
                if m not in first:
                    out.update({o: math.nan for o in m.outputs})
                    out.reasons.update({o: why for o in m.outputs})
            return _in_order(out, chosen)
    rest = [m for m in chosen if m not in first]
    if views is None:
        views = render_views(mesh,
                             [m.name for m in rest], size=policy.view_size,
                             views=policy.view_set, cull=policy.cull)
    blank = None if views is None else blank_views_reason(
        view_coverage(views.silhouette), views.n_views, policy.min_coverage)
    _score_each(rest, mesh, views, blank, genome, policy, options, out)
    return _in_order(out, chosen) if first else out


def _in_order(out: Scores, chosen) -> Scores:
    """``out`` with its outputs in the order of the ``chosen`` measures."""
    ordered = {o: out[o] for m in chosen for o in m.outputs if o in out}
    ordered.update((k, v) for k, v in out.items() if k not in ordered)
    return Scores(ordered, reasons=out.reasons)


def _score_each(chosen, mesh, views, blank, genome, policy, options, out: Scores) -> None:
    """Score each measure alone into ``out`` (see :func:`score_shape`)."""
    for m in chosen:
        if blank is not None and "views" in m.needs:
            out.update({o: math.nan for o in m.outputs})
            out.reasons.update({o: blank for o in m.outputs})
            continue
        opts = {**(policy.print_options if _takes_print_size(m) else {}),
                **options.get(m.name, {})}
        try:
            s = score(mesh, views=views, genome=genome, measures=[m.name], explain=True,
                      options={m.name: opts} if opts else None)
        except Exception as e:  # noqa: BLE001  (one measure failing on one odd shape loses only its own values)
            out.update({o: math.nan for o in m.outputs})
            out.reasons.update({o: f"{m.name} failed: {type(e).__name__}: {_one_line(e)}"
                                for o in m.outputs})
            continue
        out.update(s)
        out.reasons.update(s.reasons)
