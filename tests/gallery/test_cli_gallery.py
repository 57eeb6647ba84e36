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
    assert "not a 'gielis score --json' file" in capsys.readouterr().err


def test_score_gallery_option_builds_a_gallery(tmp_path, capsys):
    import gielis

    gielis.export_mesh(gielis.preset("star").mesh(24), tmp_path / "star.stl")
    site = tmp_path / "site"
    assert main(["score", str(tmp_path / "star.stl"), "--measures", "print_checks",
                 "--gallery", str(site), "-q"]) == 0
    assert (site / "index.html").is_file()
    assert len(list((site / "shapes").glob("*.html"))) == 1
