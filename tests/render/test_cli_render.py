"""``gielis render`` through its own add_parser/run pair and through ``python -m gielis.cli``."""

import argparse
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest
import trimesh
from PIL import Image

from gielis.cli import render as cli_render

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _run(*argv) -> int:
    parser = argparse.ArgumentParser(prog="gielis")
    cli_render.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["render", *argv])
    return args.func(args)


def test_preset_contact_sheet(tmp_path):
    out = tmp_path / "star.png"
    assert _run("--preset", "star", "-o", str(out), "--size", "32", "--views", "20",
                "--resolution", "32") == 0
    img = Image.open(out)
    assert img.mode == "RGB" and img.size[0] > 4 * 32


def _tiles(path, n, size, gap=6):
    """The sheet's tiles (each a boolean mask of the shape, and its colours) in view order."""
    a = np.asarray(Image.open(path).convert("RGB")).astype(int)
    cols = math.ceil(math.sqrt(n))
    rows = math.ceil(n / cols)
    strip = (a.shape[0] - gap - rows * (size + gap)) // rows  # the caption line, if any
    assert a.shape[1] == cols * (size + gap) + gap and strip >= 0
    bg = a[0, 0]
    out = []
    for i in range(n):
        r, c = divmod(i, cols)
        y, x = gap + r * (size + strip + gap), gap + c * (size + gap)
        tile = a[y:y + size, x:x + size]
        fg = np.abs(tile - bg).sum(-1) > 30
        out.append((fg, {tuple(v) for v in tile[fg]}))
    return out


@pytest.mark.parametrize("channel", ["depth", "silhouette"])
def test_file_sheets(tmp_path, channel):
    """The sheet of a cube file shows the cube: the front and top views (captioned so) are
    filled squares, every view is a filled convex outline, a silhouette is one colour and a
    depth picture grades the faces turned away (several greys where three faces show, one
    on the front face, square to the camera).

    Bug guarded: a blank or mis-tiled sheet, the channel flag ignored (depth drawn as
    silhouette or the other way), views out of their captions' order; the old test checked
    the PNG's metadata only.
    """
    src = tmp_path / "box.stl"
    trimesh.creation.box().export(src)
    out = tmp_path / f"{channel}.png"
    assert _run(str(src), "-o", str(out), "--size", "24", "--channel", channel) == 0
    img = Image.open(out)
    assert img.text["channel"] == channel
    assert img.text["captions"].split(" | ")[:2] == ["front: az 0° el 0°", "top: el 90°"]
    tiles = _tiles(out, 12, 24)
    for i, (fg, _) in enumerate(tiles):
        ys, xs = np.nonzero(fg)
        assert 30 < fg.sum() < 24 * 24, i
        box = (np.ptp(ys) + 1) * (np.ptp(xs) + 1)
        if i < 2:  # front, top: a square face-on
            assert fg.sum() == box and abs(np.ptp(ys) - np.ptp(xs)) <= 1, i
        else:  # a cube seen obliquely: a hexagon or rectangle, filling much of its box
            assert 0.5 * box < fg.sum() <= box, i
    greys = [len(colours) for _, colours in tiles]
    if channel == "silhouette":
        assert greys == [1] * 12, greys
    else:
        assert greys[0] <= 2 and max(greys[2:]) >= 3, greys


def test_any_view_count_is_an_even_spread(tmp_path):
    out = tmp_path / "seven.png"
    assert _run("--preset", "star", "-o", str(out), "--size", "16", "--views", "7",
                "--resolution", "24") == 0
    assert Image.open(out).text["views"] == "fibonacci-7"


def test_turntable_sprite_says_its_frame_size(tmp_path):
    out = tmp_path / "spin.png"
    assert _run("--preset", "cube", "-o", str(out), "--size", "40", "--turntable", "5",
                "--resolution", "32") == 0
    img = Image.open(out)
    assert img.size == (200, 40)
    assert img.text["frame_width"] == "40" and img.text["frames"] == "5"


@pytest.mark.parametrize(
    "argv, code, words",
    [
        (["--preset", "star", "--views", "cube-6"], 2, "unknown viewpoint set"),
        (["--preset", "star", "--views", "0"], 2, "unknown viewpoint set"),
        (["--preset", "star", "--size", "3"], 2, "--size"),
        (["--preset", "star", "--turntable", "0"], 2, "--turntable"),
        (["--preset", "no-such-shape"], 2, "no-such-shape"),
        (["missing.stl"], 1, "missing.stl"),
    ],
)
def test_errors_are_one_line_and_an_exit_code(tmp_path, capsys, argv, code, words):
    assert _run(*argv, "-o", str(tmp_path / "x.png")) == code
    err = capsys.readouterr().err.strip()
    assert words in err and err.startswith("gielis render: error:") and "\n" not in err


def test_through_the_main_cli(tmp_path):
    """``python -m gielis.cli render`` writes the picture the subcommand writes in-process,
    and it shows a sphere: twenty round outlines of one size.

    Bug guarded: the main entry point parsing the flags differently (another size, view
    count or resolution than asked), or writing a blank picture with exit code 0.
    """
    out = tmp_path / "sphere.png"
    args = ["--preset", "sphere", "--size", "24", "--views", "20", "--resolution", "24"]
    proc = subprocess.run(
        [sys.executable, "-m", "gielis.cli", "render", *args, "-o", str(out)],
        capture_output=True, text=True, timeout=120, cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    assert _run(*args, "-o", str(tmp_path / "in-process.png")) == 0
    pixels = np.asarray(Image.open(out).convert("RGB"))
    assert np.array_equal(pixels, np.asarray(Image.open(tmp_path / "in-process.png")
                                             .convert("RGB")))
    areas = []
    for fg, _ in _tiles(out, 20, 24):
        ys, xs = np.nonzero(fg)
        assert fg.sum() / ((np.ptp(ys) + 1) * (np.ptp(xs) + 1)) == pytest.approx(math.pi / 4,
                                                                                abs=0.08)
        areas.append(fg.sum())
    assert max(areas) - min(areas) <= 0.1 * max(areas)


def test_default_sheet_is_twelve_distinct_captioned_views(tmp_path):
    out = tmp_path / "star.png"
    assert _run("--preset", "star", "-o", str(out), "--size", "96", "--resolution", "32") == 0
    img = Image.open(out)
    assert img.text["views"] == "distinct-12"
    caps = img.text["captions"].split(" | ")
    assert len(caps) == 12 and caps[0] == "front: az 0° el 0°" and caps[1] == "top: el 90°"
    assert len(set(caps)) == 12
    # 4 columns of 96 px tiles with 6 px gaps; each row has a caption strip under it
    assert img.size[0] == 4 * 102 + 6 and img.size[1] > 3 * 102 + 6 + 3 * 10


def test_old_sets_stay_selectable(tmp_path):
    out = tmp_path / "star42.png"
    assert _run("--preset", "star", "-o", str(out), "--size", "16", "--views", "42",
                "--resolution", "24") == 0
    img = Image.open(out)
    assert img.text["views"] == "icosphere-42" and len(img.text["captions"].split(" | ")) == 42


def test_help_names_the_default_views(capsys):
    with pytest.raises(SystemExit):
        _run("--help")
    assert re.search(r"default\s+distinct-12", capsys.readouterr().out)
