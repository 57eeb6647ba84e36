"""``gielis gallery``: its output line, its exit codes."""

from __future__ import annotations

from gielis.cli import main


def test_gallery_of_scores_prints_index(scores_json, tmp_path, capsys):
    out = tmp_path / "site"
    assert main(["gallery", str(scores_json), "-o", str(out), "-j", "1", "-q",
                 "--turntables", "0", "--no-downloads"]) == 0
    printed = capsys.readouterr().out.strip()
    assert printed == str(out / "index.html")
    assert (out / "index.html").is_file()
    assert not list((out / "files").glob("*"))


def test_missing_source_exits_2(tmp_path, capsys):
    assert main(["gallery", str(tmp_path / "nope"), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no such run folder or scores file" in err


def test_bad_json_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert main(["gallery", str(bad), "-o", str(tmp_path / "o")]) == 2
    assert "not a scored batch's JSON" in capsys.readouterr().err


def test_score_gallery_option_builds_a_gallery(tmp_path, capsys):
    import gielis

    gielis.export_mesh(gielis.preset("star").mesh(24), tmp_path / "star.stl")
    site = tmp_path / "site"
    assert main(["score", str(tmp_path / "star.stl"), "--measures", "print_checks",
                 "--gallery", str(site), "-q"]) == 0
    assert (site / "index.html").is_file()
    assert len(list((site / "shapes").glob("*.html"))) == 1


def test_make_it_yourself_command_writes_the_download(run_gallery, tmp_path):
    import html
    import re
    import shlex
    import subprocess
    import sys

    pages = [p for p in sorted((run_gallery / "shapes").glob("*.html"))
             if (run_gallery / "files" / f"{p.stem}.3mf").is_file()]
    assert pages, "no page with a download"
    text = pages[0].read_text()
    cmd = html.unescape(re.search(r'<code id="command">(.*?)</code>', text).group(1))
    assert "--size-mm 60" in cmd and "--resolution" in cmd
    argv = shlex.split(cmd)
    assert argv[:2] == ["gielis", "shape"]
    subprocess.run([sys.executable, "-m", "gielis.cli.main", *argv[1:]], cwd=tmp_path,
                   check=True, capture_output=True)
    made = tmp_path / argv[-1]
    assert made.read_bytes() == (run_gallery / "files" / f"{pages[0].stem}.3mf").read_bytes()


def test_gallery_refuses_to_overwrite_without_force(run_dir, tmp_path):
    import subprocess
    import sys

    out = tmp_path / "site"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    r = subprocess.run([sys.executable, "-m", "gielis.cli.main", "gallery", str(run_dir),
                        "-o", str(out), "-q"], capture_output=True, text=True)
    assert r.returncode == 1 and "--force" in r.stderr
    assert (out / "notes.txt").read_text() == "mine"


def test_download_defaults_are_the_gallery_s():
    from gielis.cli import gallery as cli_gallery
    from gielis.gallery.run_source import DOWNLOAD_MB, MAX_DOWNLOADS

    assert (cli_gallery._DOWNLOADS, cli_gallery._DOWNLOADS_MB) == (MAX_DOWNLOADS, DOWNLOAD_MB)


def test_negative_download_budget_exits_2(run_dir, tmp_path, capsys):
    assert main(["gallery", str(run_dir), "-o", str(tmp_path / "g"), "-q",
                 "--downloads-mb", "-1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--downloads-mb -1" in err[0]
