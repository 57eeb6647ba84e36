"""``gielis render``: contact sheets and turntable sprites of a mesh file or a preset."""

from __future__ import annotations

import argparse
import sys

from gielis.shapes.errors import GielisError, ParameterError

__all__ = ["DEFAULT_VIEWS", "add_parser", "run"]

_VIEW_SETS = {"20": "dodecahedron-20", "42": "icosphere-42", "162": "icosphere-162"}
#: The sheet's default: 12 views no two of which are mirror images or antipodes (see
#: gielis.render.DISTINCT_12); the measures keep their own set.
DEFAULT_VIEWS = "distinct-12"

_EXAMPLES = """examples:
  gielis render --preset star -o star.png            # 12 distinct views, captioned
  gielis render shape.stl -o sheet.png --channel depth --views 42 --size 128
  gielis render --preset heart -o heart-spin.png --turntable 24 --size 256

exit status: 0 written; 1 failed, or written but nearly blank (the shape covers too few
pixels to be seen: a needle, a sliver, or parts far apart; a warning says so); 2 bad
arguments.
"""


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``render`` sub-parser to ``subparsers`` (from ``add_subparsers``)."""
    p = subparsers.add_parser(
        "render",
        help="render a mesh file or preset as a contact sheet or turntable PNG",
        description="Render a mesh from many viewpoints into one PNG: a contact sheet of all\n"
        "views, each captioned with where it looks from (azimuth from +x towards +y and\n"
        "elevation, in degrees; +z is up), or with --turntable N, N frames around the\n"
        "vertical axis side by side (the frame width is stored in the PNG's 'frame_width'\n"
        "text chunk).",
        epilog=_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("file", nargs="?", help="mesh file (STL, OBJ, PLY, 3MF, ...)")
    src.add_argument("--preset", metavar="NAME", help="a named shape (see 'gielis presets')")
    p.add_argument("-o", "--output", required=True, metavar="PNG", help="PNG file to write")
    p.add_argument("--views", default=DEFAULT_VIEWS, metavar="N|NAME",
                   help=f"viewpoints (default {DEFAULT_VIEWS}: front, top and ten more, no "
                   "two of them mirror images or opposite each other, every side seen); "
                   "20, 42, 162 (regular sets over the whole sphere: opposite views are "
                   "mirror images of each other's outline), any other count N "
                   "(fibonacci-N, evenly spread), or a set name")
    p.add_argument("--size", type=int, default=256, metavar="PX",
                   help="pixels per view or frame (default 256)")
    p.add_argument("--channel", choices=("color", "depth", "silhouette", "normals"),
                   default="color", help="what the sheet shows (default color)")
    p.add_argument("--turntable", type=int, metavar="N",
                   help="write N colour frames around the vertical axis as one sprite")
    p.add_argument("--resolution", type=int, default=128, metavar="N",
                   help="mesh resolution for --preset (default 128)")
    p.set_defaults(func=run)
    return p


def _fail(message: str, code: int) -> int:
    print(f"gielis render: error: {message}", file=sys.stderr)
    return code


def _load(args):
    # the shapes pull in numpy and trimesh: loaded when a command runs, not for --help
    from gielis.shapes import load_mesh, preset

    if args.preset:
        return preset(args.preset).mesh(args.resolution), args.preset
    return load_mesh(args.file), args.file


def run(args: argparse.Namespace) -> int:
    """Render as the arguments say; returns the exit code (0 ok, 1 failure, 2 bad arguments)."""
    try:
        return _run(args)
    except (ParameterError, ValueError) as e:
        if getattr(args, "traceback", False):
            raise
        return _fail(str(e), 2 if isinstance(e, ParameterError) or _is_arg_error(e) else 1)
    except (GielisError, OSError) as e:
        if getattr(args, "traceback", False):
            raise
        return _fail(str(e), 1)


def _is_arg_error(e: Exception) -> bool:
    return isinstance(e, _ArgError)


class _ArgError(ValueError):
    """A bad option value: exit code 2."""


def _run(args) -> int:
    views = str(args.views)
    # 20, 42 and 162 name the regular sets; any other count is spread evenly (Fibonacci)
    views = _VIEW_SETS.get(views, f"fibonacci-{views}" if views.isdigit() else views)
    if not 8 <= args.size <= 1024:
        raise _ArgError(f"--size must be between 8 and 1024 pixels, got {args.size}")
    if args.turntable is not None and not 1 <= args.turntable <= 360:
        raise _ArgError(f"--turntable must be between 1 and 360 frames, got {args.turntable}")
    if not str(args.output).lower().endswith(".png"):
        raise _ArgError(f"-o/--output must name a .png file, got {args.output!r}")
    import gielis.render as render  # lazy: it picks the OpenGL platform on import
    try:
        render.viewpoints(views)
    except ValueError as e:
        raise _ArgError(f"--views: {e}") from None
    mesh, source = _load(args)
    # Files may be open or badly wound: draw back faces too so no face goes missing.
    cull = bool(args.preset)
    renderer = render.Renderer(args.size, views, margin=render.PICTURE_MARGIN, cull=cull)
    with renderer:
        if args.turntable:
            sprite, frame = render.turntable(mesh, args.turntable, args.size, renderer=renderer)
            text = {"frame_width": frame, "frame_height": frame, "frames": args.turntable,
                    "source": source}
            render.save_png(args.output, sprite, text)
            print(f"wrote {args.output}: {args.turntable} frames of {frame}x{frame} px")
            return _blank_check(args, renderer.render(mesh, ("silhouette",)))
        channels = ("silhouette", "depth") + ((args.channel,) if args.channel in
                                               ("color", "normals") else ())
        vs = renderer.render(mesh, channels)
        captions = render.view_captions(vs.directions)
        sheet = render.contact_sheet(vs, args.channel, captions=captions)
        render.save_png(args.output, sheet, {"views": views, "channel": args.channel,
                                             "tile": args.size, "source": source,
                                             "captions": " | ".join(captions)})
    print(f"wrote {args.output}: {vs.n_views} {args.channel} views of {args.size} px")
    return _blank_check(args, vs)


def _blank_check(args, vs) -> int:
    """Exit 1 with a warning when the shape covers too few pixels to be seen."""
    # lazy: gielis.filescore pulls in the measures, which `gielis --help` must not wait for
    from gielis.filescore.scorer import blank_views_reason, view_coverage

    reason = blank_views_reason(view_coverage(vs.silhouette), vs.n_views)
    if reason is None:
        return 0
    print(f"gielis render: warning: {args.output}: {reason}", file=sys.stderr)
    return 1
