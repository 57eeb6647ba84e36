"""Every default measure tells random genomes of each kind apart: over a handful of random
supershapes (paper 001's ranges) and random donuts, each output of the default set takes
more than one value. A measure constant over a kind costs time on every candidate and says
nothing about it.

Bug guarded: a measure that returns the same number for every shape of a kind (a cached
value reused, an input ignored, a property every shape of the kind has by construction),
unseen because each test looks at one hand-picked shape.
"""

import math

import numpy as np
import pytest

import gielis.aesthetics as aesthetics
from gielis import InvalidShape, space

#: Outputs known to be constant over a kind, each with why (none is hidden here).
KINDS = ("0-20", "0-60", "0-240", "donut")
#: the mesher builds closed, consistently wound, one-part meshes of positive volume: the
#: print checks' file flags hold for every genome by construction (they are for files)
#: (printable_basic is those together)
_BY_CONSTRUCTION = ("watertight", "winding_consistent", "volume_positive", "parts",
                    "printable_basic")
CONSTANT = {
    *((k, o) for k in KINDS for o in _BY_CONSTRUCTION),
    # (stable varies for every kind: a shape falls over when its first layer lays nothing,
    # too narrow for a nozzle's line where it touches the plate, which some of each
    # kind's six genomes are)
    # every spherical product is mirror-symmetric about z = 0 and its m-fold planes
    # (|cos|, |sin| are even): the best axis always scores 1 (issue 30)
    # and so is the donut about its own mid-plane
    *((k, "axis_symmetry") for k in KINDS),
}


def _scores(kind: str, n: int = 6) -> list[dict]:
    sp = space(kind)
    rng = np.random.default_rng(11)
    out = []
    while len(out) < n:
        g = sp.sample(rng)
        try:
            mesh = sp.shape(g).mesh(48)
        except InvalidShape:
            continue
        out.append(aesthetics.score(mesh, genome=g))
    return out


@pytest.mark.parametrize("kind", KINDS)
def test_every_default_measure_varies_over_random_genomes(kind):
    # Most random donuts need supports (PrusaSlicer lays 14-20 % of three of this seed's
    # first eight): twelve are drawn so that one that prints is among them.
    scores = _scores(kind, 12 if kind == "donut" else 6)
    flat, varied = [], []
    for name in aesthetics.DEFAULT:
        for o in aesthetics.get(name).outputs:
            vals = [s[o] for s in scores if math.isfinite(s[o])]
            if len(vals) < 2:
                continue  # not applicable to this kind (NaN with a reason)
            (varied if max(vals) - min(vals) > 1e-9 else flat).append(o)
    known = {o for k, o in CONSTANT if k == kind}
    assert set(flat) == known, f"constant over {kind}: {sorted(set(flat) - known)}; " \
        f"varies though listed constant: {sorted(known - set(flat))}"
    assert len(varied) >= 10
