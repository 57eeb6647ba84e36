"""The per-process renderer: one OpenGL context, two passes, the mesh swapped per candidate."""

from __future__ import annotations

import atexit
import math
import os

import cv2
import numpy as np

from gielis.shapes.geometry import edge_cross

from .backend import load_pyrender
from .camera import CAMERA_DISTANCE, default_up, look_at_poses
from .colorpass import ColorPass, Light
from .errors import RenderError
from .framing import framing
from .tiled import TileContext
from .viewpoints import DEFAULT_VIEWS, viewpoints
from .viewset import ViewSet

__all__ = ["Renderer", "get_renderer", "CHANNELS", "PROJECTIONS", "PICTURE_MARGIN"]

CHANNELS = ("silhouette", "depth", "color", "normals")
PROJECTIONS = ("orthographic", "perspective")

#: Near and far planes around the unit sphere seen from CAMERA_DISTANCE, with slack so the
#: sphere's nearest and farthest points are never clipped.
_ZNEAR, _ZFAR = 0.5, 3.5
#: Larger framebuffers gain nothing and cost memory; more views are drawn in batches.
_MAX_BUFFER = 4096
#: Colour views are drawn at this multiple of the size and averaged down: OSMesa offers no
#: multisampling, and people notice jagged edges.
_COLOR_SUPERSAMPLE = 2

#: Border for pictures people look at, so shapes do not touch their frame.
PICTURE_MARGIN = 0.08

_BACKGROUND = (0.94, 0.94, 0.95)
_BASE_COLOR = (0.78, 0.42, 0.26)
_AMBIENT = (0.12, 0.12, 0.14)
_ROUGHNESS = 0.55
#: Lights ride on the camera so every view is lit alike: a warm key from the upper left, a
#: cool fill from the right and a rim from behind (camera space: x right, y up, z to viewer).
_LIGHTS = (
    Light((-0.7, 0.8, 1.0), (1.0, 0.96, 0.90), 2.4),
    Light((1.0, -0.2, 0.5), (0.80, 0.88, 1.0), 0.8),
    Light((0.2, 1.0, -0.9), (1.0, 1.0, 1.0), 1.4),
)


class Renderer:
    """Offscreen multi-view renderer; make one per process and reuse it.

    Parameters
    ----------
    size : int
        Width and height of each view in pixels.
    views : str or (N, 3) array
        A viewpoint-set name (see :func:`render.viewpoints`) or unit directions.
    projection : {"orthographic", "perspective"}
        Orthographic views show the unit bounding sphere edge to edge; perspective views see it
        from the same distance (2) with a 60 degree field of view that just holds it.
    cull : bool
        Skip back faces in the depth pass (1.5x faster here). Exact for closed meshes of
        consistent winding, like every supershape; an open or badly wound file can lose
        faces, so callers scoring arbitrary files pass ``cull=False`` (to ``render`` too).
    margin : float
        Extra border around the unit sphere, as a fraction of its radius (0 for measures; the
        pictures use a little so shapes do not touch the frame).

    Examples
    --------
    >>> import trimesh
    >>> with Renderer(size=32, views="dodecahedron-20") as r:
    ...     vs = r.render(trimesh.creation.icosphere())
    >>> vs.silhouette.shape
    (20, 32, 32)
    """

    def __init__(
        self,
        size: int = 128,
        views: str | np.ndarray = DEFAULT_VIEWS,
        projection: str = "orthographic",
        *,
        margin: float = 0.0,
        cull: bool = True,
    ):
        if projection not in PROJECTIONS:
            raise ValueError(f"unknown projection {projection!r}; choose one of {PROJECTIONS}")
        size = int(size)
        if not 1 <= size <= _MAX_BUFFER // _COLOR_SUPERSAMPLE:
            raise ValueError(f"size must be in 1..{_MAX_BUFFER // _COLOR_SUPERSAMPLE}, got {size}")
        self.size = size
        self.projection = projection
        self.margin = float(margin)
        self.cull = bool(cull)
        self.views_name = views if isinstance(views, str) else "custom"
        self.directions = viewpoints(views) if isinstance(views, str) else _as_directions(views)
        self.up = default_up(self.directions)
        self._poses = look_at_poses(self.directions, self.up)

        self._pr = load_pyrender()
        n = len(self.directions)
        cols = max(1, min(math.ceil(math.sqrt(n)), _MAX_BUFFER // size))
        rows = max(1, min(math.ceil(n / cols), _MAX_BUFFER // size))
        big = _COLOR_SUPERSAMPLE * size
        self._ctx = TileContext(max(cols * size, big), max(rows * size, big))
        self._camera = self._make_camera()
        self._color = None  # the lit pass, made when colour is first asked for
        self._color_mesh = False  # whether it holds the current mesh
        self._own_mvps = self._mvps(self._poses)
        self.renders = 0

    # -- camera -------------------------------------------------------------------------
    def _make_camera(self):
        pr = self._pr
        if self.projection == "orthographic":
            mag = 1.0 + self.margin
            return pr.OrthographicCamera(xmag=mag, ymag=mag, znear=_ZNEAR, zfar=_ZFAR)
        half = math.atan(math.tan(math.asin(1.0 / CAMERA_DISTANCE)) * (1.0 + self.margin))
        return pr.PerspectiveCamera(yfov=2 * half, aspectRatio=1.0, znear=_ZNEAR, zfar=_ZFAR)

    def _set_mesh(self, mesh, frame=None) -> tuple[np.ndarray, float]:
        """Frame ``mesh`` and hand it to the depth pass; the colour pass takes it on demand."""
        vertices = np.asarray(mesh.vertices, dtype=np.float64)
        faces = np.asarray(mesh.faces, dtype=np.int64)
        if frame is None:
            centre, radius = framing(vertices, faces)
        else:
            centre, radius = np.asarray(frame[0], dtype=np.float64), float(frame[1])
        self._v = ((vertices - centre) / radius).astype(np.float32)
        self._f = faces.astype(np.uint32)
        self._ctx.make_current()
        self._ctx.depth.upload(self._v, self._f)
        self._color_mesh = False
        return centre, radius

    # -- drawing ------------------------------------------------------------------------
    def _layout(self, n: int, tile: int):
        """Tile rectangles (x, y, w, h from the bottom-left) in batches that fit the buffer."""
        cols, rows = self._ctx.width // tile, self._ctx.height // tile
        per_batch = cols * rows
        for start in range(0, n, per_batch):
            count = min(per_batch, n - start)
            rects = [((i % cols) * tile, (i // cols) * tile, tile, tile) for i in range(count)]
            yield start, rects, cols, math.ceil(count / cols)

    def _mvps(self, poses: np.ndarray) -> np.ndarray:
        """Projection x view matrix of every camera pose, (N, 4, 4)."""
        P = self._camera.get_projection_matrix(self.size, self.size)
        return P @ np.linalg.inv(poses)

    def _draw_depth(self, mvps: np.ndarray, cull: bool) -> np.ndarray:
        """Window depth of every view, (N, size, size), top row first."""
        ctx, tile = self._ctx, self.size
        ctx.make_current()
        out = []
        for start, rects, cols, rows in self._layout(len(mvps), tile):
            ctx.depth.draw(mvps[start : start + len(rects)], rects, cull)
            d = ctx.depth.read(cols * tile, rows * tile)  # reused: _untile copies it
            out.append(_untile(d, tile, cols, rows)[: len(rects)])
        return out[0] if len(out) == 1 else np.concatenate(out)

    def _draw_color(self, poses: np.ndarray, tile: int) -> np.ndarray:
        """Lit colour of every view, (N, tile, tile, 3) uint8, by the colour pass."""
        ctx = self._ctx
        ctx.make_current()
        if self._color is None:
            self._color = ColorPass(ctx.width, ctx.height, base=_BASE_COLOR, ambient=_AMBIENT,
                                    roughness=_ROUGHNESS, lights=_LIGHTS,
                                    background=_BACKGROUND)
        if not self._color_mesh:
            self._color.upload(self._v, _vertex_normals(self._v, self._f), self._f)
            self._color_mesh = True
        views = np.linalg.inv(poses)
        mvps = self._camera.get_projection_matrix(tile, tile) @ views
        out = []
        for start, rects, cols, rows in self._layout(len(poses), tile):
            k = len(rects)
            self._color.draw(mvps[start : start + k], views[start : start + k], rects)
            c = self._color.read(cols * tile, rows * tile)
            out.append(_untile(c, tile, cols, rows)[:k])
        return np.concatenate(out)

    def _window_to_distance(self, window: np.ndarray) -> np.ndarray:
        """OpenGL window depth in [0, 1] -> distance from the camera plane; 0 for background.

        Works in place on ``window`` (float32 is enough: the depth buffer holds 24 bits).
        """
        n, f = np.float32(_ZNEAR), np.float32(_ZFAR)
        covered = window < 1.0
        dist = window
        if self.projection == "orthographic":  # orthographic depth is linear
            dist *= f - n
            dist += n
        else:  # 2nf / (f + n - (2w - 1)(f - n))
            dist *= -2 * (f - n)
            dist += 2 * f
            np.divide(2 * n * f, dist, out=dist)
        dist *= covered
        return dist

    def render(
        self,
        mesh,
        channels=("silhouette", "depth"),
        *,
        directions: np.ndarray | None = None,
        up: np.ndarray | None = None,
        cull: bool | None = None,
        frame: tuple | None = None,
    ) -> ViewSet:
        """Render one mesh from every viewpoint.

        Parameters
        ----------
        mesh : trimesh.Trimesh
            Any triangle mesh (``.vertices``, ``.faces``); it is centred on its area-weighted
            surface centroid and scaled so its farthest vertex lies on the unit sphere.
        channels : sequence of str
            Any of ``"silhouette"``, ``"depth"``, ``"color"``, ``"normals"``. The silhouette is
            always returned. Colour (lit, for people) costs several times a depth view.
        directions, up : (M, 3), optional
            Views other than the renderer's own for this call (turntables, close-ups).
        cull : bool, optional
            Override the renderer's back-face culling for this call.
        frame : (centre, radius), optional
            Frame the mesh on this centre and radius instead of its own, so that two meshes
            (an object and its fit) are drawn at one scale; the views' ``meta`` says which.

        Returns
        -------
        ViewSet

        Raises
        ------
        ValueError
            For an empty mesh, non-finite vertices or an unknown channel.
        """
        if self.closed:
            raise RenderError("this Renderer is closed; make a new one (or use get_renderer)")
        channels = tuple(channels)
        unknown = [c for c in channels if c not in CHANNELS]
        if unknown:
            raise ValueError(f"unknown channel(s) {unknown}; choose from {CHANNELS}")
        if directions is None:
            dirs, ups, poses, mvps = self.directions, self.up, self._poses, self._own_mvps
        else:
            dirs = _as_directions(directions)
            ups = default_up(dirs) if up is None else np.asarray(up, dtype=np.float64)
            poses = look_at_poses(dirs, ups)
            ups = poses[:, :3, 1].copy()
            mvps = self._mvps(poses)
        want_color = "color" in channels
        centre, radius = self._set_mesh(mesh, frame)

        cull = self.cull if cull is None else bool(cull)
        depth = self._window_to_distance(self._draw_depth(mvps, cull))
        self.renders += 1
        color = normals = None
        if want_color:
            ss = _COLOR_SUPERSAMPLE
            big = self._draw_color(poses, ss * self.size)
            color = _downsample(big, ss)
        if "normals" in channels:
            normals = _normals_from_depth(depth, self._pixel_size())
        return ViewSet(
            directions=dirs.copy(),
            silhouette=depth > 0,
            depth=depth if "depth" in channels else None,
            color=color,
            normals=normals,
            up=ups.copy(),
            projection=self.projection,
            meta={"centre": centre, "radius": radius, "views": self.views_name,
                  "margin": self.margin},
        )

    def _pixel_size(self) -> float:
        return 2.0 * (1.0 + self.margin) / self.size

    # -- introspection and lifetime -----------------------------------------------------
    @property
    def program_cache_size(self) -> int:
        """Count the shader programs this renderer holds.

        The depth pass's, and the colour pass's once colour was asked for. Both are
        compiled once; nothing is compiled per render.
        """
        return 1 + (self._color is not None)

    @property
    def closed(self) -> bool:
        """True once :meth:`close` has freed the context."""
        return self._ctx is None

    def close(self) -> None:
        """Free the OpenGL context; the renderer cannot be used afterwards."""
        if self._ctx is not None:
            if self._color is not None:
                self._ctx.make_current()
                self._color.delete()
                self._color = None
            self._ctx.close()
            self._ctx = None

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


_CACHE: dict[tuple, Renderer] = {}
_CACHE_PID: int | None = None


def get_renderer(
    size: int = 128, views: str = DEFAULT_VIEWS, projection: str = "orthographic",
    *, margin: float = 0.0,
) -> Renderer:
    """Return the process's renderer for these settings, created on first use and kept.

    Worker processes call this instead of building a renderer per task: creating one takes
    tens of milliseconds and each context holds memory until closed.

    Parameters
    ----------
    size : int
        Image side in pixels.
    views : str
        A viewpoint-set name (:func:`viewpoints`).
    projection : str
        ``orthographic`` or ``perspective``.
    margin : float
        Extra room around the framed mesh, as a fraction of its bounding radius.

    Returns
    -------
    Renderer
        The same object for the same settings within one process.
    """
    global _CACHE_PID
    if _CACHE and _CACHE_PID != os.getpid():
        # Forked from a process holding OSMesa contexts: using them deadlocks.
        raise RenderError(
            "render.get_renderer called in a forked process; start workers with the "
            "'spawn' multiprocessing context"
        )
    _CACHE_PID = os.getpid()
    key = (int(size), views, projection, float(margin))
    if key in _CACHE and _CACHE[key].closed:
        del _CACHE[key]
    if key not in _CACHE:
        if not _CACHE:
            atexit.register(_close_all)
        _CACHE[key] = Renderer(size, views, projection, margin=margin)
    return _CACHE[key]


def _close_all() -> None:
    for r in _CACHE.values():
        try:
            r.close()
        except Exception:  # noqa: BLE001  at exit the GL library may already be gone
            pass
    _CACHE.clear()


def _as_directions(directions) -> np.ndarray:
    d = np.asarray(directions, dtype=np.float64)
    if d.ndim != 2 or d.shape[1] != 3 or len(d) == 0 or not np.isfinite(d).all():
        raise ValueError(f"directions must be a finite (N, 3) array, got shape {d.shape}")
    norm = np.linalg.norm(d, axis=1, keepdims=True)
    if (norm == 0).any():
        raise ValueError("directions must be non-zero vectors")
    return d / norm


def _untile(buf: np.ndarray, tile: int, cols: int, rows: int) -> np.ndarray:
    """Bottom-up buffer of rows x cols tiles -> (rows*cols, tile, tile, ...) top-down images.

    Flipping the whole buffer turns each tile top-down and reverses the tile rows; undoing the
    latter is another view, so the only copy is the final reshape.
    """
    rest = buf.shape[2:]
    t = buf[::-1].reshape(rows, tile, cols, tile, *rest)[::-1].swapaxes(1, 2)
    return t.reshape(rows * cols, tile, tile, *rest)


def _downsample(images: np.ndarray, factor: int) -> np.ndarray:
    """(N, 2h, 2h, 3) uint8 -> (N, h, h, 3): the mean of each 2 x 2 block, rounded half up.

    OpenCV's area resampling of bytes gives exactly ``(sum + 2) >> 2`` for a factor of 2,
    the only factor used (``_COLOR_SUPERSAMPLE``).
    """
    if factor != 2:
        raise ValueError(f"colour supersampling factor {factor} is not 2")
    n, big = images.shape[:2]
    h = big // factor
    tall = np.ascontiguousarray(images).reshape(n * big, big, 3)
    return cv2.resize(tall, (h, n * h), interpolation=cv2.INTER_AREA).reshape(n, h, h, 3)


def _vertex_normals(v: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (smooth shading for the colour channel)."""
    fn = edge_cross(v, faces)[3]
    idx = faces.reshape(-1)
    # bincount per axis: np.add.at does the same scatter-add 5-10x slower
    vn = np.stack([np.bincount(idx, weights=np.repeat(fn[:, k], 3), minlength=len(v))
                   for k in range(3)], axis=1)
    norm = np.linalg.norm(vn, axis=1, keepdims=True)
    vn = np.divide(vn, norm, out=np.zeros_like(vn), where=norm > 0)
    return vn.astype(np.float32)


def _normals_from_depth(depth: np.ndarray, pixel: float) -> np.ndarray:
    """Camera-space unit normals estimated from depth gradients (x right, y up, z to camera).

    An estimate: exact inside smooth regions, rough on creases and silhouette edges.
    """
    covered = depth > 0
    d = depth.astype(np.float64)
    gy, gx = np.gradient(d, pixel, axis=(1, 2))
    # Depth grows away from the camera; image rows run downwards, camera y upwards.
    n = np.stack([gx, -gy, np.ones_like(d)], axis=-1)
    edge = covered & ~(np.roll(covered, 1, 1) & np.roll(covered, -1, 1)
                       & np.roll(covered, 1, 2) & np.roll(covered, -1, 2))
    n[edge] = (0.0, 0.0, 1.0)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    n[~covered] = 0.0
    return n.astype(np.float32)
