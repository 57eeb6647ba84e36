"""gallery.render_jobs.run_jobs: every job reported once, in order, even one that kills its
worker."""

import os

import pytest

from gielis.gallery.render_jobs import CRASH_REASON, run_jobs


def dies_for_b(job):
    """A job that dies the way a segfault in a C library would, for the shape "b"."""
    if job["slug"] == "b":
        os._exit(11)
    return {"slug": job["slug"], "error": None, "printability": None, "fingerprint": None,
            "seconds": 0.0}


@pytest.mark.slow
def test_a_job_that_kills_its_worker_fails_alone_and_the_gallery_goes_on():
    jobs = [{"slug": s} for s in "abcde"]
    seen = []
    out = list(run_jobs(jobs, workers=2, task=dies_for_b,
                        progress=lambda d, n: seen.append((d, n))))
    assert [r["slug"] for r in out] == list("abcde")
    assert out[1]["error"] == f"{CRASH_REASON} (exit code 11)"
    assert all(r["error"] is None for i, r in enumerate(out) if i != 1)
    assert seen == [(d, 5) for d in range(1, 6)]


def test_strip_tiles_differ_for_a_symmetric_shape_and_come_at_two_densities(tmp_path):
    """The cube preset has 4-fold symmetry about its axis: no two tiles may be alike."""
    import numpy as np
    from PIL import Image

    import gielis
    from gielis.gallery.render_jobs import (
        STRIP_DENSITIES,
        STRIP_SIZE,
        STRIP_VIEWS,
        _strip,
        tile_name,
    )

    _strip(gielis.preset("cube").mesh(48), tmp_path, "cube")
    for k in STRIP_DENSITIES:
        tiles = [np.asarray(Image.open(tmp_path / tile_name("cube", i, k)).convert("L"),
                            dtype=float) for i in range(len(STRIP_VIEWS))]
        assert all(t.shape == (STRIP_SIZE * k, STRIP_SIZE * k) for t in tiles)
        for i in range(len(tiles)):
            for j in range(i + 1, len(tiles)):
                # Pixels that differ by more than a shade: well over a tenth of the picture.
                assert (np.abs(tiles[i] - tiles[j]) > 8).mean() > 0.1, (i, j)
