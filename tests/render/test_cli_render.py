"""``gielis render`` through its own add_parser/run pair and through ``python -m gielis.cli``."""

import argparse
import os
import re
import subprocess
import sys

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


@pytest.mark.parametrize("channel", ["depth", "silhouette"])
def test_file_sheets(tmp_path, channel):
    src = tmp_path / "box.stl"
    trimesh.creation.box().export(src)
    out = tmp_path / f"{channel}.png"
    assert _run(str(src), "-o", str(out), "--size", "24", "--channel", channel) == 0
    assert Image.open(out).text["channel"] == channel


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
    out = tmp_path / "sphere.png"
    proc = subprocess.run(
        [sys.executable, "-m", "gielis.cli", "render", "--preset", "sphere", "-o", str(out),
         "--size", "24", "--views", "20", "--resolution", "24"],
        capture_output=True, text=True, timeout=120, cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    assert out.exists()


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
