"""Pictures for people: contact sheets of a ViewSet and turntable sprites."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .framing import framing
from .renderer import PICTURE_MARGIN, get_renderer
from .viewpoints import view_captions
from .viewset import ViewSet

__all__ = ["contact_sheet", "compare_sheet", "sheet", "turntable", "save_png", "depth_to_rgb",
           "silhouette_to_rgb"]

#: The sheet's background matches the colour renders' background, so tiles do not show seams.
BACKGROUND = np.array([240, 240, 242], dtype=np.uint8)
_INK = np.array([52, 58, 72], dtype=np.float32)


def depth_to_rgb(depth: np.ndarray) -> np.ndarray:
    """Depth views as pictures: near surfaces light and warm, far ones dark, background plain.

    The range is fixed by the framing (depths lie in [1, 3]), not stretched per view, so
    brightness means the same distance in every tile.
    """
    import matplotlib  # heavy (~0.3 s): only depth pictures need its colour map

    t = np.clip((3.0 - depth) / 2.0, 0.0, 1.0)  # 1 = nearest possible point
    rgb = (matplotlib.colormaps["magma"](0.15 + 0.8 * t)[..., :3] * 255).astype(np.uint8)
    rgb[depth <= 0] = BACKGROUND
    return rgb


def silhouette_to_rgb(silhouette: np.ndarray) -> np.ndarray:
    """Silhouettes as dark ink on the sheet's background."""
    rgb = np.empty((*silhouette.shape, 3), dtype=np.uint8)
    rgb[...] = BACKGROUND
    rgb[silhouette] = _INK.astype(np.uint8)
    return rgb


def _channel_images(viewset: ViewSet, channel: str) -> np.ndarray:
    if channel == "color":
        if viewset.color is None:
            raise ValueError("this ViewSet has no colour: render it with channels=('color',)")
        return viewset.color
    if channel == "depth":
        if viewset.depth is None:
            raise ValueError("this ViewSet has no depth: render it with channels=('depth',)")
        return depth_to_rgb(viewset.depth)
    if channel == "silhouette":
        return silhouette_to_rgb(viewset.silhouette)
    if channel == "normals":
        if viewset.normals is None:
            raise ValueError("this ViewSet has no normals: render it with channels=('normals',)")
        rgb = ((viewset.normals * 0.5 + 0.5) * 255).astype(np.uint8)
        rgb[~viewset.silhouette] = BACKGROUND
        return rgb
    raise ValueError(f"unknown channel {channel!r}; choose color, depth, silhouette or normals")


def contact_sheet(
    viewset: ViewSet,
    channel: str = "color",
    *,
    columns: int | None = None,
    gap: int = 6,
    captions: bool | list[str] = False,
) -> np.ndarray:
    """All views of a ViewSet laid out in a grid, as one RGB image.

    Parameters
    ----------
    viewset : ViewSet
    channel : {"color", "depth", "silhouette", "normals"}
    columns : int, optional
        Tiles per row; about square when omitted.
    gap : int
        Pixels of background between and around tiles.
    captions : bool or list of str
        True: a line under each tile saying where it looks from (:func:`view_captions`:
        ``"az 35° el 40°"``, ``"front: az 0° el 0°"``); or one text per view.

    Returns
    -------
    (H, W, 3) uint8
    """
    images = _channel_images(viewset, channel)
    n, h, w = images.shape[:3]
    texts = view_captions(viewset.directions) if captions is True else list(captions or [])
    if texts and len(texts) != n:
        raise ValueError(f"{len(texts)} captions for {n} views: give one per view")
    font = _caption_font(texts, w) if texts else None
    strip = font.size + max(4, font.size // 2) if font else 0
    cols = columns or math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    sheet = np.empty((rows * (h + strip + gap) + gap, cols * (w + gap) + gap, 3), dtype=np.uint8)
    sheet[...] = BACKGROUND
    for i in range(n):
        r, c = divmod(i, cols)
        y, x = gap + r * (h + strip + gap), gap + c * (w + gap)
        sheet[y : y + h, x : x + w] = images[i]
    if font:
        _draw_captions(sheet, texts, font, cols, (w, h, strip, gap))
    return sheet


def compare_sheet(
    first,
    second,
    *,
    size: int = 160,
    views: str = "distinct-12",
    labels: tuple[str, str] = ("object", "fit"),
    cull: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Two meshes from the same views at one scale, a row each, and their silhouettes' IoU.

    Both are framed on the first mesh's centre and bounding radius (grown to hold the
    second), so a difference in size shows as one.

    Parameters
    ----------
    first, second : trimesh.Trimesh
        The meshes, in the same coordinates (an object and the shape fitted to it).
    size : int
        Pixels on a side of each view.
    views : str
        A viewpoint set name.
    labels : (str, str)
        What each row is, written under its views.
    cull : bool
        Back-face culling (off by default: a user's file may be open or badly wound).

    Returns
    -------
    sheet : (H, W, 3) uint8
        The first mesh's views above the second's; captions give the view and, on the
        second row, the silhouettes' intersection over union in that view.
    iou : ndarray (n_views,)
        Intersection over union of the two silhouettes per view (1: the same outline).
    """
    c1, r1 = framing(np.asarray(first.vertices, float), np.asarray(first.faces))
    r2 = float(np.linalg.norm(np.asarray(second.vertices, float) - c1, axis=1).max())
    frame = (c1, max(r1, r2))
    r = get_renderer(size, views, margin=PICTURE_MARGIN)
    a = r.render(first, ("silhouette", "depth", "color"), cull=cull, frame=frame)
    b = r.render(second, ("silhouette", "depth", "color"), cull=cull, frame=frame)
    inter = np.logical_and(a.silhouette, b.silhouette).sum(axis=(1, 2))
    union = np.logical_or(a.silhouette, b.silhouette).sum(axis=(1, 2))
    iou = np.where(union > 0, inter / np.maximum(union, 1), 1.0)
    where = view_captions(a.directions)
    top = contact_sheet(a, "color", columns=6,
                        captions=[f"{labels[0]} · {w.split(':')[0]}" for w in where])
    low = contact_sheet(b, "color", columns=6,
                        captions=[f"{labels[1]} · IoU {v:.2f}" for v in iou])
    return np.concatenate([top, low], axis=0), iou


def _caption_font(texts: list[str], width: int):
    """Pillow's built-in font at about a sixteenth of the tile, shrunk until texts fit."""
    # Pillow is loaded only by the processes that make pictures
    from PIL import ImageFont

    size = max(10, min(28, width // 16))
    while True:
        font = ImageFont.load_default(size=size)
        if size <= 8 or max(font.getlength(t) for t in texts) <= width - 2:
            return font
        size -= 1


def _draw_captions(sheet: np.ndarray, texts: list[str], font, cols: int, geometry) -> None:
    """Write each text centred in the strip under its tile, in place."""
    from PIL import Image, ImageDraw  # (as in _caption_font)

    w, h, strip, gap = geometry
    img = Image.fromarray(sheet)
    draw = ImageDraw.Draw(img)
    ink = tuple(int(v) for v in _INK)
    for i, text in enumerate(texts):
        r, c = divmod(i, cols)
        x = gap + c * (w + gap) + w / 2
        y = gap + r * (h + strip + gap) + h + strip / 2
        draw.text((x, y), text, fill=ink, font=font, anchor="mm")
    sheet[...] = np.asarray(img)


def sheet(
    mesh,
    channel: str = "color",
    *,
    size: int = 192,
    views: str = "icosphere-42",
    cull: bool = True,
) -> np.ndarray:
    """Render a contact sheet of a mesh in one call (for demos and galleries).

    Uses the process's cached renderer for ``size``/``views`` with the picture margin. Pass
    ``cull=False`` for files that may be open or badly wound.

    Returns
    -------
    (H, W, 3) uint8
    """
    r = get_renderer(size, views, margin=PICTURE_MARGIN)
    extra = (channel,) if channel in ("color", "normals") else ()
    return contact_sheet(r.render(mesh, ("silhouette", "depth", *extra), cull=cull), channel)


def turntable(
    mesh,
    frames: int = 24,
    size: int = 256,
    *,
    elevation: float = 20.0,
    renderer=None,
) -> tuple[np.ndarray, int]:
    """``frames`` colour views circling the vertical (+z) axis, side by side in one sprite.

    Parameters
    ----------
    mesh : trimesh.Trimesh
    frames : int
        Number of frames; frame k looks from azimuth 360 * k / frames degrees.
    size : int
        Frame width and height in pixels.
    elevation : float
        Camera height above the equator, in degrees.
    renderer : Renderer, optional
        One to reuse (its size must equal ``size``); else the process's cached one.

    Returns
    -------
    sprite : (size, frames * size, 3) uint8
    frame_width : int
        Equal to ``size``; a viewer steps through the sprite by this many pixels.
    """
    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    r = renderer or get_renderer(size, "dodecahedron-20", margin=PICTURE_MARGIN)
    if r.size != size:
        raise ValueError(f"renderer size {r.size} does not match size {size}")
    az = 2 * np.pi * np.arange(frames) / frames
    el = np.radians(elevation)
    dirs = np.column_stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az),
                            np.full(frames, np.sin(el))])
    up = np.tile([0.0, 0.0, 1.0], (frames, 1))
    vs = r.render(mesh, ("color",), directions=dirs, up=up)
    sprite = np.concatenate(list(vs.color), axis=1)
    return sprite, size


def save_png(path, image: np.ndarray, text: dict[str, object] | None = None, *,
             colors: int | None = None) -> Path:
    """Write an RGB image as PNG, with optional text chunks (e.g. a sprite's frame width).

    Parameters
    ----------
    path : path
        The file to write.
    image : (h, w, 3) array of uint8
        The picture.
    text : dict, optional
        PNG text chunks.
    colors : int, optional
        Store an RGB picture with a palette of this many colours (median cut, no
        dithering): a lit render of one material holds a few thousand shades of one hue, and
        256 of them look the same at half the bytes. None keeps every colour.
    """
    # Pillow is loaded only by the processes that save pictures
    from PIL import Image
    from PIL.PngImagePlugin import PngInfo  # (the same)

    info = PngInfo()
    for key, value in (text or {}).items():
        info.add_text(str(key), str(value))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    picture = Image.fromarray(np.ascontiguousarray(image))
    if colors is not None and picture.mode == "RGB":
        picture = picture.quantize(colors, method=Image.Quantize.MEDIANCUT,
                                   dither=Image.Dither.NONE)
        picture.save(path, pnginfo=info, optimize=True)
    else:
        picture.save(path, pnginfo=info)
    return path
