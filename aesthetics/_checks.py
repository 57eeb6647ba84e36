"""Input checks shared by the measures; each raises a ValueError naming what it got."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import trimesh

from .registry import NotApplicable

__all__ = ["check_mesh", "check_views", "gene", "check_probabilities"]


def check_mesh(mesh) -> trimesh.Trimesh:
    """``mesh`` as a non-empty Trimesh with finite vertices."""
    if mesh is None:
        raise NotApplicable("no mesh given")
    if not isinstance(mesh, trimesh.Trimesh):
        raise ValueError(f"mesh must be a trimesh.Trimesh, got {type(mesh).__name__}")
    if len(mesh.faces) == 0:
        raise NotApplicable("the mesh has no faces")
    if not np.all(np.isfinite(mesh.vertices)):
        raise ValueError("mesh has non-finite vertex coordinates")
    return mesh


def check_views(views):
    """Check ``views`` is a ViewSet-like object with an (N, H, W) silhouette stack, N >= 2."""
    if views is None:
        raise NotApplicable("no views given")
    sil = getattr(views, "silhouette", None)
    if sil is None or np.ndim(sil) != 3:
        raise ValueError(f"views.silhouette must be an (N, H, W) array, got "
                         f"{None if sil is None else np.shape(sil)}")
    n, h, w = sil.shape
    if h != w:
        raise ValueError(f"views must be square, got {h}x{w}")
    if n < 2:
        raise NotApplicable(f"{n} view(s): comparing views needs at least 2")
    return views


def gene(genome: Mapping | None, name: str, default: float | None = None) -> float:
    """Return the finite gene ``name`` from ``genome``; NotApplicable when there is none."""
    if genome is None:
        raise NotApplicable("no genome given (a formula measure needs the genes)")
    if name not in genome:
        if default is not None:
            return float(default)
        raise NotApplicable(f"the genome has no gene {name!r}")
    v = float(genome[name])
    if not np.isfinite(v):
        raise ValueError(f"gene {name}={v} is not finite")
    return v


def check_probabilities(p: np.ndarray) -> np.ndarray:
    """``p`` as a 1-D float array of non-negative weights summing to 1."""
    p = np.asarray(p, dtype=np.float64)
    if p.ndim != 1 or p.size == 0:
        raise ValueError(f"histogram must be a non-empty 1-D array, got shape {p.shape}")
    if np.any(p < 0) or not np.all(np.isfinite(p)):
        raise ValueError("histogram counts must be finite and non-negative")
    total = p.sum()
    if total <= 0:
        raise ValueError("histogram is empty (all counts are 0)")
    return p / total
