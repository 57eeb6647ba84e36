"""View-based shape complexity after Saleem et al.: a shape is complex when its views differ.

The idea (a shape is complex when its views are unlike each other; the sphere, with
identical views, is the simplest) is Saleem et al.'s (2011); they, and Wang et al.
(MPI-I-2008-4-002), compare silhouettes/contours of the views by view similarity and lay
the views out by similarity structure analysis / multidimensional scaling. The per-view
descriptor here (angular Fourier spectra of a tilt map) and the mean pairwise distance
are ours; the silhouette-based reading is kept as ``descriptor="silhouette"``.
"""

from __future__ import annotations

import numpy as np

from ._checks import check_views
from .features import tilt_map
from .polar import _BINNING_SIZE, angular_spectrum, polar_stack
from .registry import register

__all__ = ["view_complexity", "view_descriptors", "pairwise_distances", "mds_spread"]


def view_descriptors(views, descriptor: str = "tilt") -> np.ndarray:
    """Roll-invariant descriptor of each view: angular spectra of its tilt map.

    The tilt map (:func:`aesthetics.features.tilt_map`: 0 facing the camera, → 1 at the
    outline and occluding contours) holds the silhouette and how the surface turns inside
    it. It is averaged into 16 rings x 64 sectors about the image centre (the shape's
    framing centre) and each ring's angular profile reduced to the magnitudes of its
    Fourier harmonics 0-12 (:func:`aesthetics.polar.angular_spectrum`). A roll of the camera
    shifts the profiles circularly and leaves the magnitudes unchanged; so does the mirror
    image.

    Parameters
    ----------
    views : render.ViewSet
        The views (``depth`` needed for the tilt map).
    descriptor : {"tilt", "silhouette"}
        ``"silhouette"`` takes the same spectra of the bare silhouettes instead.

    Returns
    -------
    (N, 208) float32
    """
    views = check_views(views)
    if descriptor == "silhouette":
        return angular_spectrum(polar_stack(np.asarray(views.silhouette)))
    if descriptor != "tilt":
        raise ValueError(f"descriptor must be 'tilt' or 'silhouette', got {descriptor!r}")
    h = np.shape(views.silhouette)[1]
    # polar_stack averages 2 x 2 blocks first above 64 px; tilt_map does it while in cache
    half = 2 if h > _BINNING_SIZE and h % 2 == 0 else 1
    return angular_spectrum(polar_stack(tilt_map(views, downsample=half)))


def pairwise_distances(desc: np.ndarray) -> np.ndarray:
    """All-pairs L2 distances between the rows of ``desc``, as one matrix product.

    Parameters
    ----------
    desc : (N, K) array_like
        One descriptor per row.

    Returns
    -------
    (N, N) float64
    """
    d = np.asarray(desc, dtype=np.float64)
    g = d @ d.T
    sq = np.diag(g)
    return np.sqrt(np.maximum(sq[:, None] + sq[None, :] - 2.0 * g, 0.0))


def mds_spread(dist: np.ndarray, n_components: int = 3) -> float:
    """Spread of the views in a classical-MDS embedding of their distance matrix.

    The RMS distance of the embedded points from their centroid, from the ``n_components``
    largest eigenvalues of the double-centred squared-distance matrix.

    Parameters
    ----------
    dist : (N, N) array
        Symmetric distances.
    n_components : int
        Dimensions of the embedding.

    Returns
    -------
    float
    """
    n = dist.shape[0]
    j = np.eye(n) - 1.0 / n
    b = -0.5 * j @ (dist**2) @ j
    ev = np.linalg.eigvalsh(b)[::-1][:n_components]
    return float(np.sqrt(np.clip(ev, 0, None).sum() / n))


@register("view_complexity", direction="maximize", range=(0.0, np.inf), needs=("views",),
          default=True)
def view_complexity(views, *, descriptor: str = "tilt") -> float:
    """How unlike each other the views are: Saleem et al.'s idea, our tilt-map descriptor.

    The idea is Saleem et al.'s (2011): a shape is complex when its views are dissimilar,
    and the sphere, whose views are identical, is the simplest. They, and Wang et al.
    (MPI-I-2008-4-002), compare the views' silhouettes/contours by view similarity and
    analyse the similarities by similarity structure analysis / multidimensional scaling.
    What is ours: each view is reduced to :func:`view_descriptors` (angular Fourier
    spectra of its tilt map, invariant to the camera's roll) and the complexity is the
    mean L2 distance over all pairs of views. The views are framed to the unit bounding
    sphere, so it is invariant to translation and uniform scale, and to rotation up to the
    sampling of view directions.

    Why the tilt map and not the silhouette (means over 8 poses, fibonacci-42, 128 px):
    the silhouette spectra give sphere 0.003, ellipsoid 1:1:2 0.349, cube preset 0.341,
    box 0.371, star 0.360, failing ellipsoid < cube (a cube's face-on and corner-on
    outlines hardly differ once the roll is factored out); the tilt map, which also sees
    how the surface turns inside the outline, gives 0.003, 0.319, 0.376, 0.394, 0.380.
    The silhouette reading stays available as ``descriptor="silhouette"``. An MDS spread
    of the same distances (an earlier second output) put the star below the cube in every
    pose tested and was dropped.

    Rotation: over 8 poses (the original and 7 random rotations) the largest deviation
    from the mean is 0.5 % (ellipsoid), 3.8 % (star), 4.3 % (cube preset, box) with 42
    Fibonacci views: sphere < ellipsoid < cube preset and box holds in every pose, but the
    cube preset and the star differ by only 1-2 %, so cube < star holds in 5 of 8. With
    :func:`score`'s fibonacci-64 views (1.5 x the rendering cost of 42,
    benchmarks/RESULTS.md) the deviations drop to 0.4-2.0 % and sphere < ellipsoid <
    cube < star holds in all 8 poses (fibonacci-100: 0.4-1.8 %, 2.4 x the cost). Stated
    tolerances (tests/aesthetics/test_invariance.py, absolute): translation, scale,
    vertex and face order 0.004; rotation and resolution 32 / 64 / 96 of a supershape
    0.03.

    Parameters
    ----------
    views : render.ViewSet
        The views, with ``depth`` for the tilt map.
    descriptor : {"tilt", "silhouette"}
        The per-view descriptor (keyword); ``"silhouette"`` is the silhouette reading.

    What it does and does not capture: it measures how much the outline (and the tilt
    inside it) changes from one view to another, not how much detail the surface holds.
    A shape that looks different from different sides scores high even when it is plain:
    on real models a flat disc, a tray and a cube rank above a bunny, a cow and a teapot,
    whose many small features look alike from every side. For surface detail use
    ``intricacy`` (total absolute curvature, :mod:`aesthetics.detail`).

    Returns
    -------
    float
        ``>= 0`` (in practice below 1); ≈ 0 for a sphere; higher is more complex.

    References
    ----------
    Saleem, W., Belyaev, A., Wang, D., Seidel, H.-P. (2011). On visual complexity of 3D
    shapes. Computers & Graphics 35(3), 580-585.
    Wang, D., Belyaev, A., Saleem, W., Seidel, H.-P. (2008). Shape complexity from image
    similarity. Research report MPI-I-2008-4-002, Max-Planck-Institut für Informatik.

    Examples
    --------
    >>> import trimesh
    >>> import gielis.render as render
    >>> r = render.get_renderer(64)
    >>> ball, box = trimesh.creation.icosphere(3), trimesh.creation.box()
    >>> view_complexity(r.render(ball)) < view_complexity(r.render(box))
    True
    """
    dist = pairwise_distances(view_descriptors(views, descriptor))
    iu = np.triu_indices(dist.shape[0], 1)
    return float(dist[iu].mean())
