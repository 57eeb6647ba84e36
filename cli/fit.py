"""``gielis fit``: the supershape closest to a user's object, to evolve variations from."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from gielis.shapes.errors import ParameterError

__all__ = ["add_parser", "fit_file"]

_EXAMPLES = """examples:
  gielis fit vase.stl                       # genes to fit.json, pictures to fit.png
  gielis fit vase.stl --up z -o vase.json   # the vase stands on z: keep that axis as the poles'
  gielis fit bunny.ply --range 0-20 --sheet bunny-fit.png
  gielis evolve --seed-from vase.json --require near_original   # variations that stay close

The fit is a supershape's 8 genes in the chosen number range, its placement over the object,
and how close it is: the Chamfer distance between the surfaces (in the file's units and as a
share of its bounding-box diagonal), the RMS radius difference, and each view's silhouette
agreement in the picture. An object that is not star-shaped from its centre (a mug's handle)
is fitted by its outer envelope, and the command says so.
"""

#: The shape families a fit can use (a donut's genes are paper 000's Experiment 3's).
_GENOMES = ("supershape", "donut")


def add_parser(sub) -> None:
    """Add ``fit`` to the ``gielis`` subcommands.

    Parameters
    ----------
    sub : argparse subparsers
        What ``gielis`` collects its subcommands in.
    """
    p = sub.add_parser("fit", help="find the supershape genes closest to your own object",
                       description="Fit the 8 supershape genes to a mesh file (any format "
                       "'gielis score' reads), say how close the fit is, and write the genes "
                       "for 'gielis evolve --seed-from'.",
                       epilog=_EXAMPLES, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("file", help="the object: STL, 3MF, OBJ, PLY, OFF, GLB, DAE, STEP, DXF, ...")
    p.add_argument("--genome", choices=_GENOMES, default="supershape",
                   help="shape family to fit: supershape (default; 8 genes) or donut (paper "
                   "000's torus, 10 shape genes; --range does not apply)")
    p.add_argument("--range", default="0-60", metavar="0-N",
                   help="number range of the genes: 0-20, 0-40, 0-60 (default), 0-120, 0-240")
    p.add_argument("--up", default="auto", metavar="AXIS",
                   help="the axis that becomes the shape's poles: auto (default: the best of "
                   "the three principal axes), major, middle, minor, or the file's x, y, z")
    p.add_argument("-o", "--output", default="fit.json", metavar="FILE",
                   help="where to write the fit (genes, placement, distances; default fit.json)")
    p.add_argument("--sheet", metavar="PNG",
                   help="the object and the fit from the same 12 views (default: beside "
                   "--output, as .png)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random starts (default 0)")
    p.add_argument("--json", action="store_true", help="print the fit as JSON")
    p.set_defaults(func=run_fit)


def fit_file(path, *, range: str = "0-60", up: str = "auto", seed: int = 0,
             progress: bool = True):
    """Load a user's file the way ``gielis score`` does and fit a supershape to it.

    Parameters
    ----------
    path : path
        The mesh file.
    range, up, seed
        As :func:`gielis.evolve.fit.fit_mesh` takes them.
    progress : bool
        Print each step with the time left to stderr.

    Returns
    -------
    (Fit, trimesh.Trimesh)
        The fit and the object's mesh.
    """
    # numpy, trimesh and scipy load when the command runs, not to build the parser
    from gielis.evolve.fit import fit_mesh  # (scipy)
    from gielis.filescore.load import prepare_mesh  # (trimesh)

    mesh, _notes, _ = prepare_mesh(path)
    t0 = time.perf_counter()

    def say(done, total, what):
        if not progress:
            return
        spent = time.perf_counter() - t0
        left = spent / done * (total - done) if done else 0.0
        eta = f", about {left:.0f} s left" if done < total else ""
        print(f"fit {Path(path).name}: {done}/{total} {what} ({spent:.0f} s{eta})",
              file=sys.stderr, flush=True)

    fit = fit_mesh(mesh, range=range, up=up, seed=seed, progress=say, source=str(path))
    return fit, mesh


def run_fit(args) -> int:
    """Run ``gielis fit``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed flags.
    """
    from gielis.evolve.fit import UPS  # (scipy)
    from gielis.render.pictures import compare_sheet, save_png  # (OpenGL)
    from gielis.shapes.jsonfile import dumps, write_json  # (numpy)

    if args.up not in UPS:
        raise ParameterError(f"--up {args.up!r} is not one of {', '.join(UPS)}")
    rng = "donut" if args.genome == "donut" else args.range
    fit, mesh = fit_file(args.file, range=rng, up=args.up, seed=args.seed)
    out = Path(args.output)
    sheet_path = Path(args.sheet) if args.sheet else out.with_suffix(".png")
    image, iou = compare_sheet(mesh, fit.mesh(128), labels=("object", "fit"))
    data = fit.to_dict()
    data["silhouette_iou"] = [round(float(v), 4) for v in iou]
    data["sheet"] = str(sheet_path)
    write_json(out, data, indent=2)
    save_png(sheet_path, image)
    if args.json:
        print(dumps(data, indent=2))
        return 0
    print(f"Fitted {args.file} in {fit.seconds:.1f} s (poles along its {fit.up} axis):")
    print("  genes    " + ", ".join(f"{k}={v:g}" for k, v in fit.genome.items()))
    print(f"  distance {fit.chamfer:.4g} in the file's units (Chamfer), "
          f"{100 * fit.chamfer_relative:.2f} % of its {fit.diagonal:.4g} diagonal"
          + (f"; radii within {100 * fit.radial_rms:.1f} % RMS" if fit.kind != "donut" else ""))
    print(f"  views    silhouette IoU {min(iou):.2f} to {max(iou):.2f} "
          f"(mean {sum(iou) / len(iou):.2f}) in {sheet_path}")
    if fit.kind != "donut" and not fit.star_shaped:
        print(f"  note     only {100 * fit.star_fraction:.0f} % of the rays from its centre "
              "cross the surface once: the object is not star-shaped, so a supershape can "
              "follow only its outer envelope and the fit is approximate")
    print(f"  make it  {fit.command()}")
    where = "--genome donut" if fit.kind == "donut" else f"--range {fit.range}"
    print(f"  evolve   gielis evolve --seed-from {out} {where}")
    print(f"Wrote {out} and {sheet_path}")
    return 0
