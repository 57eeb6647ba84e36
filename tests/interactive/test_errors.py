"""interactive's library errors name their parameter; only the CLI turns it into a flag."""

from __future__ import annotations

import pytest

from gielis.cli.main import main
from gielis.evolve import ConfigError
from gielis.interactive import Session, SessionConfig


@pytest.mark.parametrize("kw,parameter", [
    (dict(pop=1), "pop"), (dict(generations=0), "generations"),
    (dict(resolution=-1), "resolution"), (dict(assist_std=0.0), "assist_std"),
    (dict(genome="cube"), "genome"), (dict(rater="nosuch"), "rater"),
    (dict(objectives=("faces",)), "objectives"), (dict(objectives=("rating:min",)), "objectives"),
])
def test_a_bad_option_names_its_parameter_not_a_flag(kw, parameter):
    with pytest.raises(ConfigError) as e:
        SessionConfig(**kw)
    assert e.value.parameter == parameter
    assert "--" not in str(e.value)


def test_run_folder_errors_name_the_run_dir(tmp_path):
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("")
    for kw in (dict(run_dir=tmp_path / "full"), dict(run_dir=tmp_path / "none", resume=True)):
        with pytest.raises(ConfigError) as e:
            Session(**kw, workers=1)
        assert e.value.parameter == "run_dir" and "--" not in str(e.value)


@pytest.mark.parametrize("argv,flag", [(["--pop", "1"], "--pop 1"),
                                       (["--assist-std", "0"], "--assist-std 0"),
                                       (["--objectives", "faces"], "--objectives faces")])
def test_the_cli_says_the_flag(tmp_path, capsys, argv, flag):
    assert main(["interactive", *argv, "--run", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert flag in err and err.count("\n") == 1
    assert not (tmp_path / "r").exists()
