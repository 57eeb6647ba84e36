import numpy as np
import pytest
from PIL import Image

import gielis.render as render
from gielis.render.pictures import BACKGROUND


def test_contact_sheet_lays_out_every_view(renderer, star):
    vs = renderer.render(star, ("depth", "color"))
    for channel in ("color", "depth", "silhouette"):
        sheet = render.contact_sheet(vs, channel, gap=4)
        assert sheet.dtype == np.uint8
        assert sheet.shape == (6 * 68 + 4, 7 * 68 + 4, 3)  # 42 views: 7 columns, 6 rows
        assert (sheet[0] == BACKGROUND).all()
        assert (sheet[4:68, 4:68] != BACKGROUND).any(axis=-1).mean() > 0.3


def test_depth_pictures_show_near_as_light(renderer, sphere):
    vs = renderer.render(sphere)
    rgb = render.pictures.depth_to_rgb(vs.depth[:1])[0].astype(int)
    assert rgb[32, 32].sum() > rgb[32, 4].sum()


def test_missing_channel_is_a_clear_error(renderer, star):
    vs = renderer.render(star)
    with pytest.raises(ValueError, match="no colour"):
        render.contact_sheet(vs, "color")
    with pytest.raises(ValueError, match="unknown channel"):
        render.contact_sheet(vs, "x-ray")


def test_turntable_is_a_horizontal_sprite_of_frames(star, tmp_path):
    sprite, frame = render.turntable(star, frames=6, size=48)
    assert frame == 48 and sprite.shape == (48, 6 * 48, 3)
    frames = sprite.reshape(48, 6, 48, 3).swapaxes(0, 1).astype(int)
    # the star has six-fold symmetry about z: a sixth of a turn looks the same...
    assert np.abs(frames[0] - frames[1]).mean() < 1.0
    # ...and an eighth of a turn does not
    eighth, _ = render.turntable(star, frames=8, size=48)
    assert np.abs(eighth[:, :48].astype(int) - eighth[:, 48:96]).mean() > 5
    path = render.save_png(tmp_path / "spin.png", sprite, {"frame_width": frame})
    img = Image.open(path)
    assert img.size == (6 * 48, 48) and img.text["frame_width"] == "48"


def test_sheet_in_one_call(star):
    img = render.sheet(star, "silhouette", size=24, views="dodecahedron-20")
    assert img.shape == (4 * 30 + 6, 5 * 30 + 6, 3)


def test_captions_go_under_each_tile_and_leave_the_tiles_alone(star):
    with render.Renderer(size=96, views="distinct-12") as r:
        vs = r.render(star, ("color",))
    plain = render.contact_sheet(vs, "color", columns=4, gap=6)
    sheet = render.contact_sheet(vs, "color", columns=4, gap=6, captions=True)
    assert plain.shape == (3 * 102 + 6, 4 * 102 + 6, 3)
    strip = (sheet.shape[0] - plain.shape[0]) // 3
    assert strip >= 10  # room for a line of text under every row
    for i in range(12):
        row, col = divmod(i, 4)
        x, y, y0 = 6 + col * 102, 6 + row * (96 + strip + 6), 6 + row * 102
        tile = sheet[y : y + 96, x : x + 96]
        assert np.array_equal(tile, plain[y0 : y0 + 96, x : x + 96])  # the view is untouched
        under = sheet[y + 96 : y + 96 + strip, x : x + 96]
        assert (under != BACKGROUND).any(axis=-1).sum() > 20, i  # and its caption is there


def test_one_caption_per_view():
    vs = render.ViewSet(np.eye(3), np.zeros((3, 16, 16), bool))
    with pytest.raises(ValueError, match="2 captions for 3 views"):
        render.contact_sheet(vs, "silhouette", captions=["a", "b"])


def test_palette_png_keeps_a_lit_picture(star, tmp_path):
    picture, _ = render.turntable(star, frames=1, size=128, elevation=25.0)
    full = render.save_png(tmp_path / "full.png", picture)
    small = render.save_png(tmp_path / "small.png", picture, colors=256)
    back = np.asarray(Image.open(small).convert("RGB")).astype(int)
    assert Image.open(small).mode == "P"
    err = np.abs(back - picture.astype(int))
    # one material's shades in 256 colours: a step or two off; the most off are a few
    # anti-aliased edge pixels, blends of the shape and the background
    assert err.mean() < 1.0 and np.percentile(err, 99) <= 4 and err.max() <= 32
    assert small.stat().st_size < full.stat().st_size
