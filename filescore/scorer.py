"""The measure step of file scoring: which measures apply to files, and running them.

A *scorer* is any picklable function ``scorer(mesh, names, policy=) -> (scores,
reasons)``; :func:`gielis.filescore.batch.score_files` takes one so the batch machinery can be
tested with a stand-in, and the default one below is :func:`gielis.aesthetics.score_shape`
under the file policy (:data:`gielis.aesthetics.POLICY_FILE`), rendering with the process's
cached renderer (one per worker).
"""

from __future__ import annotations

import trimesh

from gielis.aesthetics import POLICY_FILE, ScoringPolicy, score_shape
from gielis.aesthetics.policy import BLANK_VIEWS, MIN_COVERAGE, blank_views_reason, view_coverage
from gielis.aesthetics.registry import default_names, measures, output_index

__all__ = ["file_measures", "output_names", "registry_scorer", "RENDER_SIZE", "RENDER_VIEWS",
           "MIN_COVERAGE", "BLANK_VIEWS", "view_coverage", "blank_views_reason"]

#: Rendering settings for view-based measures: the file policy's (64 views, 128 px).
RENDER_SIZE = POLICY_FILE.view_size
RENDER_VIEWS = POLICY_FILE.view_set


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
        n = n if n in reg else getattr(output_index().get(n), "name", n)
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


def registry_scorer(mesh: trimesh.Trimesh, names: tuple[str, ...], *,
                    policy: ScoringPolicy = POLICY_FILE
                    ) -> tuple[dict[str, float], dict[str, str]]:
    """Score ``mesh`` with the named measures: :func:`gielis.aesthetics.score_shape`.

    Under :data:`gielis.aesthetics.POLICY_FILE` (or a copy with the call's render settings
    and print size): views rendered once, only if some measure needs them, back faces
    culled only when the mesh is closed; a measure that does not apply or fails on this
    mesh gives NaN with the reason, so one odd file never loses the other scores; nearly
    blank views give the view-based measures NaN with a :data:`BLANK_VIEWS` reason.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    names : tuple of str
        Registry measure names (checked by :func:`file_measures`).
    policy : ScoringPolicy
        The file policy, or a copy of it.
    """
    s = score_shape(mesh, measures=list(names), policy=policy)
    return dict(s), dict(s.reasons)
