"""The layer raster and the supports a slicer lays (gielis.aesthetics.layers)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from trimesh.creation import box, icosphere, revolve

from gielis.aesthetics import layers
from gielis.aesthetics.layers import layer_raster, support_contacts, support_laid_mm3
from gielis.aesthetics.meshfacts import facts


def _raster(mesh, up=(0, 0, 1), **kw):
    return layer_raster(np.asarray(mesh.vertices), np.asarray(mesh.faces), up, **kw)


def _supports(mesh, slope=None, pitch=layers.PITCH_MM):
    """The supports laid under ``mesh`` standing +z up, mm³, and its contacts."""
    v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    inside = layer_raster(v, f, (0, 0, 1), pitch=pitch)
    mf = facts(mesh)
    kw = {} if slope is None else {"slope": slope}
    contacts = support_contacts(v, f, (0, 0, 1), inside.shape, pitch=pitch,
                                layer=layers.LAYER_MM, normals=mf.normals,
                                adjacency=mf.adjacency, shared=mf.shared, off=mf.off, **kw)
    return support_laid_mm3(inside, contacts, pitch=pitch), contacts


#: The support line's spacing and the base's share of the area, from the profile's
#: 0.4 mm line at 0.2 mm layers: PrusaSlicer's flow (width less the rounded sides).
SPACING = 0.4 - 0.2 * (1 - math.pi / 4)
GRID = layers.SUPPORT_SPACING_MM + SPACING
BASE = SPACING / GRID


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
    laid, contacts = _supports(box(extents=(20, 20, 20)))
    assert laid == 0.0 and not contacts.any()


def test_supports_under_a_table_grow_by_the_base_under_its_top():
    (low, _), (high, _) = (_supports(_table(h)) for h in (20.0, 40.0))
    per_mm = (high - low) / 20.0  # one more millimetre of column under the slab
    # The column: the slab's square less the post at least, and at most that square
    # stretched to the support grid's blocks on every side; its lines are BASE of the
    # area, and a sheath runs around it and around the post.
    least = BASE * (30 ** 2 - 6 ** 2) + SPACING * (4 * 30 + 4 * 6)
    most = BASE * ((30 + 2 * GRID) ** 2 - 6 ** 2) + SPACING * (4 * (30 + 2 * GRID) + 4 * 6)
    assert least <= per_mm <= most


def test_the_top_of_a_column_is_a_solid_interface():
    laid, _ = _supports(_table(20.0))
    # at least the three solid interface layers under the slab (less the post), over the
    # base of the column below them
    interface = layers.INTERFACE_LAYERS * layers.LAYER_MM * (30 ** 2 - 6 ** 2)
    assert laid >= interface + BASE * (30 ** 2 - 6 ** 2) * (20 - 1.0)


def test_supports_end_on_the_part_below():
    # A slab over a floor: the columns stand on the floor, not on the plate; a floor 8 mm
    # thicker takes 8 mm of base off each column (and the flange on the plate goes).
    table = _table(20.0, top=30.0)

    def on_floor(thick):
        floor = box(extents=(44, 44, thick))
        floor.apply_translation((0, 0, thick / 2))
        return _supports(trimesh.util.concatenate([table, floor]))[0]

    per_mm = (on_floor(2.0) - on_floor(10.0)) / 8.0
    assert BASE * (30 ** 2 - 6 ** 2) <= per_mm <= \
        BASE * ((30 + 2 * GRID) ** 2 - 6 ** 2) + SPACING * (4 * (30 + 2 * GRID) + 4 * 6)


def test_a_stricter_threshold_supports_more():
    sphere = icosphere(4, radius=15)
    assert _supports(sphere, slope=0.5)[0] > _supports(sphere)[0] > \
        _supports(sphere, slope=2.0)[0] > 0


def _frustum(sections: int):
    """A foot widening over 10 mm with every flank at 45° from vertical.

    A revolved profile's flanks lie between its corners, nearer the axis: for ``sections``
    of them the corners are spread out by 1 / cos(180° / sections), so the flanks' run is
    one millimetre a millimetre up (a square's corners then run out sqrt(2)).
    """
    k = 1.0 / math.cos(math.pi / sections)
    return revolve(np.array([(0, 0), (3 * k, 0), (13 * k, 10), (0, 10)]), sections=sections)


def test_a_45_degree_cone_stands_on_its_own_but_a_square_one_needs_its_corners_held():
    # Its flanks are within the slicer's 48.4°, but a square frustum's corners run out
    # sqrt(2) mm a millimetre up: each layer stands out there past half a perimeter.
    cone, _ = _supports(_frustum(96))
    square, contacts = _supports(_frustum(4))
    assert cone == 0.0
    corners = contacts.any(axis=(1, 2))  # the layers with a contact
    assert square > 0 and corners[1:].mean() > 0.9


def test_a_downward_tip_in_the_air_gets_a_column():
    # A post with an arm hanging down and out from its top: its lowest end starts in the
    # air, an island.
    post = box(extents=(6, 6, 30))
    post.apply_translation((0, 0, 15))
    arm = box(extents=(25, 4, 4))
    arm.apply_translation((12.5, 0, 0))
    arm.apply_transform(trimesh.transformations.rotation_matrix(math.radians(60), (0, 1, 0)))
    arm.apply_translation((1, 0, 28))
    lone, _ = _supports(trimesh.util.concatenate([post, arm]))
    # at least one block of the support grid from the plate to the arm's end (~6 mm up)
    assert lone >= BASE * GRID ** 2 * 5
