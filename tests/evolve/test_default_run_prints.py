"""A default ``gielis evolve`` gives makers only shapes that print, as they download them.

The default run (NSGA-II, pop 40, 25 generations, ``--require print_ok``) with every final
shape written as STL and 3MF (``--best-files`` over the set's size) and sliced
(``--slicer``): every downloaded file passes the print checks again from scratch (read
from disk, checked at its own size in mm), and PrusaSlicer slices every STL without
supports, laying the filament and the print time a card shows.

Bug guarded: the print verdict computed on an internal mesh while the files differ (the
one-mesh issue), and fast checks that pass what the slicer refuses: on 2026-12-24 the
default run's final set was refused 7 times in 10 ("There is an object with no
extrusions in the first layer": shapes standing on knife-edge slivers whose hull the
stability check took for a foot), and support columns were measured in the mesh's units.
"""

import json
import shutil

import pytest
import trimesh

from gielis.aesthetics.printability import printability
from gielis.cli.main import main

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(shutil.which("prusa-slicer") is None,
                                 reason="prusa-slicer is missing: install Debian's "
                                 "prusa-slicer (make test does as root)")]


def test_every_final_shape_of_a_default_run_prints_from_its_files(tmp_path):
    run = tmp_path / "run"
    assert main(["evolve", "--run", str(run), "--slicer", "--best-files", "100000"]) == 0
    front = json.loads((run / "best" / "front.json").read_text())
    assert len(front) >= 10
    for row in front:
        for kind in ("stl", "3mf"):
            mesh = trimesh.load_mesh(run / "best" / row["files"][kind], force="mesh")
            r = printability(mesh, size_mm=None)
            assert r["ok"], (row["rank"], kind, r["badges"])
        s = row["slicer"]
        assert s["slicer_ok"], (row["rank"], s["slicer_message"])
        assert s["slicer_support_cm3"] is None  # sliced without supports
        assert s["slicer_minutes"] > 0 and s["slicer_filament_g"] > 0
