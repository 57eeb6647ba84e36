"""An installed gielis puts one import name into site-packages: ``gielis``.

PyPI has unrelated distributions called render, evolve, gallery and aesthetics; a wheel
that installed those generic names would break them, or be broken by them.
"""

import shutil
import subprocess
import sys
import venv
from pathlib import Path

import pytest

from gielis import FLOORS

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_wheel_installs_only_names_under_gielis(tmp_path):
    # build from a copy of the tracked files: setuptools leaves build/ in the source tree,
    # and a stale build/ would put deleted modules into later wheels
    src = tmp_path / "src"
    files = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split("\n")
    for rel in filter(None, files):
        if (ROOT / rel).is_file():
            (src / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / rel, src / rel)
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps",
                    "-q", "-w", str(wheels), str(src)], check=True, capture_output=True,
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
    for sub in FLOORS:
        assert (site / "gielis" / sub / "__init__.py").exists(), sub
    assert (site / "gielis" / "gallery" / "templates" / "index.html").exists()
    assert not any((site / n).exists() for n in ("render", "evolve", "gallery", "aesthetics"))
