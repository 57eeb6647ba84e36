"""The layer raster and the supports a slicer lays (gielis.aesthetics.layers)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from trimesh.creation import box, icosphere

from gielis.aesthetics import layers
from gielis.aesthetics.layers import layer_raster, support_laid_mm3


def _raster(mesh, up=(0, 0, 1), **kw):
    return layer_raster(np.asarray(mesh.vertices), np.asarray(mesh.faces), up, **kw)


def _table(height: float, top: float = 30.0, post: float = 6.0):
    """A ``top`` mm square slab 4 mm thick on a ``post`` mm square post ``height`` tall."""
    leg = box(extents=(post, post, height))
    leg.apply_translation((0, 0, height / 2))
    slab = box(extents=(top, top, 4))
    slab.apply_translation((0, 0, height + 1.9))  # sunk 0.1 mm into the post: one part
    return trimesh.util.concatenate([leg, slab])


@pytest.mark.parametrize("up", [(0, 0, 1), (0, -1, 0), (1, 0, 0), (0, 0, -1)])
def test_the_raster_of_a_box_holds_its_volume_in_every_orientation(up):
    b = box(extents=(20, 12, 8))
    b.apply_translation((3.3, -1.7, 5.1))
    inside = _raster(b, up)
    cells = inside.sum() * layers.PITCH_MM ** 2 * layers.LAYER_MM
    assert cells == pytest.approx(20 * 12 * 8, rel=0.02)


def test_overlapping_shells_rasterize_as_their_union():
    a, b = box(extents=(10, 10, 10)), box(extents=(10, 10, 10))
    b.apply_translation((5, 0, 0))
    inside = _raster(trimesh.util.concatenate([a, b]))
    assert inside.sum() * layers.PITCH_MM ** 2 * layers.LAYER_MM == pytest.approx(1500, rel=0.03)


def test_a_box_on_the_plate_needs_no_support():
    assert support_laid_mm3(_raster(box(extents=(20, 20, 20)))) == 0.0


def test_supports_under_a_table_grow_with_its_height_over_its_widened_top():
    low, high = (support_laid_mm3(_raster(_table(h))) for h in (20.0, 40.0))
    per_mm = (high - low) / 20.0  # one more millimetre of column under the slab
    base = layers.BASE_DENSITY
    # The column is the slab's square less the post, at least, and at most that square
    # widened by the margin on every side.
    assert base * (30 ** 2 - 6 ** 2) <= per_mm <= base * ((30 + 2 * layers.MARGIN_MM) ** 2 - 36)


def test_supports_end_on_the_part_below():
    # A slab over a floor: the columns stand on the floor, 2 mm up, not on the plate.
    table = _table(20.0, top=30.0)
    floor = box(extents=(44, 44, 2))
    floor.apply_translation((0, 0, 1))
    on_floor = trimesh.util.concatenate([table, floor])
    assert support_laid_mm3(_raster(on_floor)) < support_laid_mm3(_raster(table))


def test_a_steeper_limit_supports_more():
    sphere = _raster(icosphere(4, radius=15))
    assert support_laid_mm3(sphere, overhang_deg=30) > support_laid_mm3(sphere) > \
        support_laid_mm3(sphere, overhang_deg=70)


def test_a_downward_tip_in_the_air_gets_a_column():
    # A post with an arm hanging down and out from its top: every face of the arm is
    # steeper than 45 degrees, but its lowest end starts in the air, an island.
    post = box(extents=(6, 6, 30))
    post.apply_translation((0, 0, 15))
    arm = box(extents=(25, 4, 4))
    arm.apply_translation((12.5, 0, 0))
    arm.apply_transform(trimesh.transformations.rotation_matrix(math.radians(60), (0, 1, 0)))
    arm.apply_translation((1, 0, 28))
    lone = support_laid_mm3(_raster(trimesh.util.concatenate([post, arm])))
    # at least a margin-wide column from the plate to the arm's end (~6 mm up)
    assert lone >= layers.BASE_DENSITY * (2 * layers.MARGIN_MM) ** 2 * 5
