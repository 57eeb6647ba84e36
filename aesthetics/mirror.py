"""Mirror symmetry of the rendered silhouettes: each view against its own reflection.

Ours: paper 000 (§3.2) asks for symmetry as an aesthetic objective and Bergen & Ross
(2013) measure it on the model; neither gives this image-based reading.
"""

from __future__ import annotations

import numpy as np

from ._checks import check_views
from .polar import N_ANGLES, polar_stack
from .registry import register

__all__ = ["mirror_symmetry", "view_mirror_symmetry"]


def view_mirror_symmetry(views) -> np.ndarray:
    """Best-axis mirror symmetry of each view's silhouette, in [0, 1].

    In polar coordinates about the image centre (:func:`aesthetics.polar.polar_stack`,
    16 rings x 64 sectors), reflecting about the axis at angle α maps the angle a to
    2α - a, so the overlap of a view with its reflection for every axis at once is a
    circular self-convolution along the angle, done by FFT for all views and rings
    together. A view scores the best overlap over the 64 axes, area-weighted over the
    rings and divided by the view's own energy: 1 for a silhouette with a mirror axis
    through the centre. Independent of the camera's roll.

    Parameters
    ----------
    views : render.ViewSet
        The views (silhouettes).

    Returns
    -------
    (N,) float64
    """
    views = check_views(views)
    p = polar_stack(np.asarray(views.silhouette)).astype(np.float64)
    nr = p.shape[1]
    edges = np.arange(nr + 1) / nr
    ring = (edges[1:] ** 2 - edges[:-1] ** 2)[None, :, None]
    f = np.fft.rfft(p, axis=-1)
    conv = np.fft.irfft(f * f, n=N_ANGLES, axis=-1)  # conv[s] = Σ_a p[a] p[s - a]
    overlap = (conv * ring).sum(axis=1)  # (N, A): one value per reflection axis
    energy = (p * p * ring).sum(axis=(1, 2))
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(energy > 0, overlap.max(axis=1) / energy, 1.0)
    return np.clip(s, 0.0, 1.0)


@register("mirror_symmetry", direction="maximize", range=(0.0, 1.0), needs=("views",),
          default=True)
def mirror_symmetry(views) -> float:
    """Ours: each silhouette against its best mirror image, averaged over the views.

    Our own measure. What it takes from where: symmetry as an aesthetic objective from
    paper 000 §3.2 (which scores it from the superformula, see ``formula_symmetry``) and
    from Bergen & Ross (2013) (who score it from the model's vertices along an axis, see
    ``axis_symmetry``); the reading — the overlap of each rendered silhouette with its
    mirror image about the best axis through the framing centre
    (:func:`view_mirror_symmetry`), averaged over the views — is ours, as is the polar
    FFT that finds the best axis for all views at once.

    A shape with a mirror plane shows a symmetric outline from every direction in that
    plane; shapes symmetric about several planes (spheres, ellipsoids, boxes) come close to
    1 from most directions, lopsided ones score clearly less. The image centre is the
    shape's framing centre, which lies on any mirror plane of the shape. Stated tolerances
    (tests/aesthetics/test_invariance.py, absolute): translation, scale, vertex and face
    order 0.003; rotation and resolution 32 / 64 / 96 of a supershape 0.01.

    Parameters
    ----------
    views : render.ViewSet
        The views (silhouettes).

    Returns
    -------
    float
        In [0, 1]; 1 for a sphere; higher is more symmetric.

    References
    ----------
    Paper 000 §3.2 (symmetry as an aesthetic objective). Bergen, S., Ross, B. J. (2013),
    Aesthetic 3D model evolution, GPEM 14(3), 339-367 (symmetry measures of 3D models).

    Examples
    --------
    >>> import trimesh
    >>> import gielis.render as render
    >>> r = render.get_renderer(64)
    >>> chiral = trimesh.util.concatenate([  # three bars along x, y, z of different lengths
    ...     trimesh.creation.box(extents=e).apply_translation(t) for e, t in [
    ...         ((2, .5, .5), (.75, 0, 0)), ((.5, 1.5, .5), (0, .5, 0)),
    ...         ((.5, .5, 1), (0, 0, .5))]])
    >>> mirror_symmetry(r.render(chiral)) < mirror_symmetry(r.render(trimesh.creation.box()))
    True
    """
    return float(view_mirror_symmetry(views).mean())
