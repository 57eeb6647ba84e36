"""``make demo``: the main job on defaults, printing where the results are.

1. Paper 001's 25 evolved shapes as printable STL;
2. contact sheets of every preset (lit views from 20 directions);
3. a short NSGA-II run over image-based measures and the formula fitness;
4. that run's HTML gallery (once the gallery package provides it).

Running it again reuses what is already there: files already written are kept (each was
written whole, atomically), a finished run is kept and an interrupted one resumed, and
the gallery is kept when it is newer than the run (else rebuilt in place).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import gielis.render as render
from gielis.evolve import RunConfig, run_evolution
from gielis.evolve.export import BEST_FILES
from gielis.evolve.store import STORE_NAME
from gielis.gallery import build_run_gallery
from gielis.shapes.errors import BusyError, GielisError
from gielis.shapes.io import export_mesh
from gielis.shapes.presets import PRESETS, preset
from gielis.shapes.printsize import PRINT_SIZE_MM
from gielis.shapes.sampling import mesh_for

OUT = Path("out/demo")
#: The demo run: small enough for a minute or two on 2 cores.
DEMO_RUN = dict(algorithm="nsga2", pop=24, generations=8, seed=1)
#: Processes drawing the gallery's pictures.
GALLERY_WORKERS = 2


def write_presets(out: Path) -> Path:
    """Paper 001's 25 evolved shapes (Tables I-V) as binary STL, 60 mm on their longest side."""
    folder = out / "presets"
    names = [n for n in PRESETS if n.startswith("range")]
    made = 0
    for i, name in enumerate(names, 1):
        path = folder / f"{name}.stl"
        if not path.is_file():  # written atomically: a file there is whole
            export_mesh(mesh_for(preset(name)), path, size_mm=PRINT_SIZE_MM)
            made += 1
        print(f"\r  presets: {i}/{len(names)} STL files", end="", flush=True)
    print(f" ({len(names) - made} kept)" if made < len(names) else "")
    return folder


def write_sheets(out: Path) -> Path:
    """Write a contact sheet (20 lit views) of every preset; returns their folder."""
    folder = out / "sheets"
    made = 0
    for i, name in enumerate(PRESETS, 1):
        path = folder / f"{name}.png"
        if not path.is_file():  # written atomically, as above
            r = render.get_renderer(160, "dodecahedron-20", margin=0.06)
            vs = r.render(mesh_for(preset(name)), ("color",))
            render.save_png(path, render.contact_sheet(vs, "color", columns=5))
            made += 1
        print(f"\r  contact sheets: {i}/{len(PRESETS)}", end="", flush=True)
    print(f" ({len(PRESETS) - made} kept)" if made < len(PRESETS) else "")
    return folder


def run_demo_evolution(out: Path) -> Path:
    """Run the demo evolution (NSGA-II on the defaults) into ``out``; returns its folder."""
    run_dir = out / "run"
    done = (run_dir / "summary.json").exists()
    if done:
        print(f"  evolution: reusing the finished run in {run_dir}")
        return run_dir
    resume = (run_dir / STORE_NAME).exists()
    cfg = RunConfig(**{"workers": os.cpu_count() or 1, **DEMO_RUN})
    print(f"  evolution: NSGA-II, pop {cfg.pop}, {cfg.generations} generations, objectives "
          f"{', '.join(cfg.objectives)}, requiring {', '.join(cfg.require) or 'nothing'}"
          + (" (resuming)" if resume else ""))
    run_evolution(cfg, run_dir, resume=resume, progress=lambda s: print("    " + s, flush=True))
    return run_dir


def write_gallery(run_dir: Path, out: Path) -> Path:
    """Build the run's gallery under ``out`` (kept if newer than the run); returns its index."""
    index = out / "gallery" / "index.html"
    if index.is_file() and index.stat().st_mtime >= (run_dir / "summary.json").stat().st_mtime:
        print(f"  gallery: keeping {index.parent} (newer than the run)")
        return index
    # A gallery there from an earlier run is replaced (force=True replaces only a gallery).
    return Path(build_run_gallery(run_dir, out / "gallery", workers=GALLERY_WORKERS,
                                  force=index.is_file()))


def main(argv: list[str] | None = None) -> int:
    """Run ``make demo``: presets, sheets, an evolution and its gallery.

    Parameters
    ----------
    argv : list of str, optional
        ``--out DIR`` (default ``out/demo``).

    Returns
    -------
    int
        0 when done; 1 (with one line on stderr) when something a user can fix failed,
        2 when another process is writing the demo's run.
    """
    ap = argparse.ArgumentParser(prog="python -m gielis.cli.demo", description=__doc__)
    ap.add_argument("--out", type=Path, default=OUT, help=f"output folder (default {OUT})")
    args = ap.parse_args(argv)
    try:
        return _demo(args.out)
    except BusyError as e:
        print(f"gielis demo: {e}", file=sys.stderr)
        return 2
    except GielisError as e:
        print(f"gielis demo: error: {e}", file=sys.stderr)
        return 1


def _demo(out: Path) -> int:
    t0 = time.perf_counter()
    print("gielis demo")
    presets_dir = write_presets(out)
    sheets = write_sheets(out)
    run_dir = run_demo_evolution(out)
    site = write_gallery(run_dir, out)
    print(f"Done in {time.perf_counter() - t0:.0f} s. Results:")
    print(f"  paper 001 presets (STL, 60 mm): {presets_dir.resolve()}")
    print(f"  contact sheets (PNG):           {sheets.resolve()}")
    print(f"  evolution run:                  {run_dir.resolve()}  (gielis show {run_dir})")
    print(f"  best shapes (PNG, front.json; STL and 3MF of the first {BEST_FILES}): "
          f"{(run_dir / 'best').resolve()}")
    if site is not None:
        index = site / "index.html" if site.is_dir() else site
        print(f"  gallery:                        {index.resolve()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
