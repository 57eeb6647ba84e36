"""``gielis shape`` and ``gielis presets``: make one shape, list the named ones."""

from __future__ import annotations

import argparse

from gielis.shapes.errors import ParameterError
from gielis.shapes.jsonfile import dumps

__all__ = ["add_parser", "parse_params", "shape_from_args"]

_SHAPE_EXAMPLES = """examples:
  gielis shape --preset range20-run3 -o out/r20-3.stl --size-mm 60
  gielis shape --params "m1=5,n11=7.1,n12=8.3,n13=6.1,m2=11,n21=12.8,n22=4.9,n23=17.5" -o a.3mf
  gielis shape --random --range 0-60 --seed 3 -o random.stl
  gielis shape --genome donut --random --seed 1 -o donut.stl
"""

_PRESETS_EXAMPLES = """examples:
  gielis presets                                  # every name, with what it is
  gielis shape --preset range20-run3 -o r20-3.stl --size-mm 60
  gielis render --preset star -o star.png

The range* presets are paper 001's evolved shapes (Tables I-V), named by number range
and run.
"""


def add_parser(sub) -> None:
    """Add the ``shape`` and ``presets`` subcommands to ``sub`` (argparse subparsers)."""
    p = sub.add_parser("shape", help="make one superformula shape and export it",
                       description="Make one shape from a preset, given genes or a seeded "
                       "random genome; print its size and export it for printing.",
                       epilog=_SHAPE_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--preset", metavar="NAME", help="a named shape (see 'gielis presets')")
    src.add_argument("--params", metavar="G=V,...",
                     help="genes, e.g. m1=5,n11=7.1,n12=8.3,n13=6.1,m2=11,n21=12.8,...")
    src.add_argument("--random", action="store_true", help="a random genome (with --seed)")
    p.add_argument("--genome", choices=("supershape", "donut"), default="supershape",
                   help="shape family for --params/--random (default: supershape)")
    p.add_argument("--range", default="0-60", metavar="0-N",
                   help="number range for --random: 0-20, 0-40, 0-60, 0-120, 0-240 "
                   "(default 0-60)")
    p.add_argument("--seed", type=int, default=0, help="seed for --random (default 0)")
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write the mesh: .stl (binary), .3mf, .obj, .ply or .dxf")
    p.add_argument("--resolution", type=int, default=0,
                   help="grid size U = V for supershapes; default 0: the shape's one mesh, "
                   "sampled along its profiles so every chord stays within 0.2 mm of the "
                   "formula at --size-mm (as a run's best/ and gallery make it)")
    # The default is gielis.shapes.PRINT_SIZE_MM, filled in when the command runs: importing
    # it here would load numpy and trimesh for every `gielis --help`.
    p.add_argument("--size-mm", type=float, default=None,
                   help="scale the longest side to this many mm for printing and check it "
                   "for printing at that size (default 60, as the gallery's downloads)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run_shape)

    q = sub.add_parser("presets", help="list the named shapes",
                       description="List the named shapes with a one-line description.",
                       epilog=_PRESETS_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    q.set_defaults(func=run_presets)


def parse_params(text: str) -> dict[str, float]:
    """``"m1=5,n11=7.1"`` -> ``{"m1": 5.0, "n11": 7.1}``; bad items raise ParameterError."""
    out: dict[str, float] = {}
    for item in filter(None, (s.strip() for s in text.replace(";", ",").split(","))):
        if "=" not in item:
            raise ParameterError(f"--params item {item!r} is not NAME=VALUE")
        k, v = (s.strip() for s in item.split("=", 1))
        try:
            val = float(v)
        except ValueError:
            raise ParameterError(f"{k}={v!r} is not a number") from None
        if k in ("u_wrap", "v_wrap"):
            val = bool(val)
        out[k] = val
    if not out:
        raise ParameterError("--params is empty: give NAME=VALUE pairs")
    return out


def shape_from_args(args):
    """Build the shape an argument namespace names (preset, params or random)."""
    # numpy and the shapes are imported only to make a shape: `gielis --help` stays instant.
    import numpy as np

    from gielis.shapes import Donut, Supershape, preset, space  # numpy, as above

    if args.preset:
        return preset(args.preset)
    if args.params:
        params = parse_params(args.params)
        return (Donut if args.genome == "donut" else Supershape).from_dict(params)
    sp = space("donut" if args.genome == "donut" else args.range)
    return sp.shape(sp.sample(np.random.default_rng(args.seed)))


def run_shape(args) -> int:
    """Make the shape, check it for printing at its size, print the summary, export it."""
    # Heavy (trimesh, scipy, the ray engine): loaded only when the command runs.
    from gielis.aesthetics.printability import printability
    from gielis.shapes import (  # trimesh, as above
        PRINT_SIZE_MM,
        export_mesh,
        mesh_for,
        scale_for_print,
    )

    if args.resolution and args.resolution < 3:
        raise ParameterError(f"--resolution {args.resolution} is out of range: must be >= 3"
                             " (or 0: per shape)")
    if args.size_mm is None:
        args.size_mm = PRINT_SIZE_MM
    shape = shape_from_args(args)
    # the shape's one mesh (as a run's best/ and its gallery make it), at this print size;
    # a donut has its own grid
    mesh = mesh_for(shape, resolution=args.resolution, print_size_mm=args.size_mm)
    shown = scale_for_print(mesh, args.size_mm)
    report = printability(shown, size_mm=None)
    info = {
        "shape": type(shape).__name__,
        "params": shape.genome,
        "triangles": int(len(mesh.faces)),
        "watertight": bool(mesh.is_watertight),
        "volume": float(shown.volume),
        "bounding_box": [float(x) for x in shown.extents],
        "units": "mm",
        "printable": bool(report["ok"]),
        "print_verdict": report["verdict"],
        "print_checks": {k: report[k] for k in (
            "checked_at", "badges", "reasons", "orientation", "wall_mm", "support_share",
            "stable", "parts", "fits_build_volume", "nozzle_mm", "overhang_deg")},
    }
    if args.output:
        info["output"] = str(export_mesh(mesh, args.output, size_mm=args.size_mm))
    if args.json:
        print(dumps(info, indent=2))
        return 0
    print(f"{info['shape']}: {shape.describe()}")
    print(f"  triangles     {info['triangles']}")
    print(f"  watertight    {'yes' if info['watertight'] else 'no'}")
    print(f"  volume        {info['volume']:.6g} ({info['units']}^3)")
    bb = " x ".join(f"{x:.4g}" for x in info["bounding_box"])
    print(f"  bounding box  {bb} ({info['units']})")
    print(f"  printing      {info['print_verdict']}")
    for r in report["reasons"]:
        print(f"                {r}")
    if args.output:
        print(f"  wrote         {info['output']}")
    return 0


def run_presets(args) -> int:
    """List the named shapes; returns the exit status."""
    from gielis.shapes.presets import presets  # numpy: not needed to build the parser

    items = presets()
    width = max(map(len, items))
    for name, desc in items.items():
        print(f"{name:<{width}}  {desc}")
    return 0
