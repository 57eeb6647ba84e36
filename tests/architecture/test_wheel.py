"""An installed gielis puts one import name into site-packages: ``gielis``.

PyPI has unrelated distributions called render, evolve, gallery and aesthetics; a wheel
that installed those generic names would break them, or be broken by them.
"""

import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_wheel_installs_only_names_under_gielis(tmp_path):
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                    "-q", "-w", str(wheels), str(ROOT)], check=True, capture_output=True,
                   timeout=300)
    (whl,) = wheels.glob("gielis-*.whl")
    env = tmp_path / "env"
    venv.create(env, with_pip=True)
    py = env / "bin" / "python"
    subprocess.run([str(py), "-m", "pip", "install", "--no-deps", "-q", str(whl)], check=True,
                   capture_output=True, timeout=300)
    site = Path(subprocess.run([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()"
                                "['purelib'])"], capture_output=True, text=True,
                               check=True).stdout.strip())
    record = next(site.glob("gielis-*.dist-info")) / "RECORD"
    tops = {line.split("/")[0].split(",")[0] for line in record.read_text().splitlines()}
    tops = {t for t in tops if not t.endswith(".dist-info") and t != ".."}  # ../bin: scripts
    assert tops == {"gielis"}, tops
    # the card's folders are there, under gielis
    for sub in ("shapes", "render", "aesthetics", "filescore", "evolve", "gallery", "cli"):
        assert (site / "gielis" / sub / "__init__.py").exists(), sub
    assert (site / "gielis" / "gallery" / "templates" / "index.html").exists()
    assert not any((site / n).exists() for n in ("render", "evolve", "gallery", "aesthetics"))
