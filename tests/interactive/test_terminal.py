"""``gielis interactive --terminal`` with piped input: bad lines are asked for again."""

from __future__ import annotations

import subprocess
import sys

import pytest
from PIL import Image

from .conftest import stored_ratings


def _gielis(*args, stdin: str, cwd):
    return subprocess.run([sys.executable, "-m", "gielis.cli.main", "interactive", *args],
                          input=stdin, capture_output=True, text=True, timeout=600, cwd=cwd)


@pytest.mark.slow
def test_terminal_session_with_a_bad_line(tmp_path):
    d = tmp_path / "run"
    lines = ["5", "abc", "11", "", "7", "3", "8",      # generation 1: three bad lines
             "2", "4.5", "4", "10", "1"]              # generation 2: one bad line
    p = _gielis("--terminal", "--pop", "4", "--generations", "2", "--run", str(d),
                "--workers", "1", stdin="\n".join(lines) + "\n", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert out.count("'abc' is not a whole number from 1 to 10; try again") == 1
    assert "rating 11 is out of range" in out
    assert "'4.5' is not a whole number" in out
    # the shape asked again is the same shape: shape 2 is asked 4 times in generation 1
    gen1 = out.split("generation 2 of 2")[0]
    assert gen1.count("shape 2 of 4, rating 1-10:") == 4
    cur, _ = stored_ratings(d)
    assert [(g, i, r) for g, i, r, _ in cur] == [
        (1, 0, 5), (1, 1, 7), (1, 2, 3), (1, 3, 8), (2, 0, 2), (2, 1, 4), (2, 2, 10), (2, 3, 1)]
    sheet = d / "pictures" / "g001" / "sheet.png"
    assert str(sheet) in out
    with Image.open(sheet) as im:
        assert im.width >= 2 * 256 and im.height >= 2 * 256
    assert (d / "gallery" / "index.html").is_file()


@pytest.mark.slow
def test_input_ending_early_keeps_the_ratings_and_resumes(tmp_path):
    d = tmp_path / "run"
    p = _gielis("--terminal", "--pop", "3", "--generations", "2", "--run", str(d),
                "--workers", "1", stdin="6\n2\n", cwd=tmp_path)
    assert p.returncode == 130
    assert f"--resume {d}" in p.stderr
    assert [r for *_, r, _ in stored_ratings(d)[0]] == [6, 2]
    p = _gielis("--terminal", "--resume", str(d), "--workers", "1",
                stdin="9\n1\n2\n3\n", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "shape 1: rated 6 by you, earlier" in p.stdout
    assert [r for *_, r, _ in stored_ratings(d)[0]] == [6, 2, 9, 1, 2, 3]
