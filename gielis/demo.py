"""``make demo``: the main job on defaults, printing where the results are."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .io import export_mesh
from .presets import PRESETS, preset

OUT = Path("out/demo")


def write_presets(out: Path) -> Path:
    """Paper 001's 25 evolved shapes (Tables I-V) as binary STL, 60 mm on their longest side."""
    folder = out / "presets"
    names = [n for n in PRESETS if n.startswith("range")]
    for i, name in enumerate(names, 1):
        export_mesh(preset(name).mesh(128), folder / f"{name}.stl", size_mm=60)
        print(f"\r  presets: {i}/{len(names)} STL files", end="", flush=True)
    print()
    return folder


def main(argv: list[str] | None = None) -> int:
    t0 = time.perf_counter()
    print("gielis demo")
    folder = write_presets(OUT)
    print(f"Done in {time.perf_counter() - t0:.1f} s.")
    print(f"Paper 001 presets (STL, 60 mm): {folder.resolve()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
