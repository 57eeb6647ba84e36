"""A measure module in another installed package registers everywhere the measures load.

The package here is built in a temporary folder the way pip installs one: its code and a
``*.dist-info`` folder whose ``entry_points.txt`` names the module under the group
``gielis.measures``; the folder goes on ``PYTHONPATH``, so the spawned ``gielis`` (and its
workers) see it as installed.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import pytest
import trimesh

PLUGIN = '''
from gielis.aesthetics import register


@register("plugin_elongation", direction="maximize", range=(1.0, float("inf")),
          needs=("mesh",))
def plugin_elongation(mesh):
    """Longest side of the bounding box over its shortest (a test plug-in)."""
    e = sorted(mesh.extents)
    return float(e[-1] / e[0])
'''


def _install_plugin(site):
    (site / "gielis_test_plugin").mkdir()
    (site / "gielis_test_plugin" / "__init__.py").write_text("")
    (site / "gielis_test_plugin" / "elongation.py").write_text(textwrap.dedent(PLUGIN))
    info = site / "gielis_test_plugin-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: gielis-test-plugin\n"
                                   "Version: 0.1\n")
    (info / "entry_points.txt").write_text("[gielis.measures]\n"
                                           "elongation = gielis_test_plugin.elongation\n")


def _gielis(args, site, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(site), *filter(None, [os.environ.get("PYTHONPATH")])]),
        XDG_CACHE_HOME=str(tmp_path / "cache"))
    return subprocess.run([sys.executable, "-m", "gielis.cli", *args], env=env,
                          capture_output=True, text=True, cwd=tmp_path, timeout=300)


@pytest.mark.slow  # three spawned commands, one renders the gallery's pictures
def test_a_plugin_measure_is_listed_scored_and_shown_in_a_gallery(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    _install_plugin(site)
    box = trimesh.creation.box(extents=(10.0, 20.0, 35.0))
    box.export(tmp_path / "box.stl")

    listed = _gielis(["measures"], site, tmp_path)
    assert listed.returncode == 0, listed.stderr
    assert "plugin_elongation" in listed.stdout
    assert "Longest side of the bounding box over its shortest" in listed.stdout

    r = _gielis(["score", "box.stl", "--measures", "plugin_elongation,axis_symmetry",
                 "--json", "s.json", "--gallery", "g", "--quiet"], site, tmp_path)
    assert r.returncode == 0, r.stderr
    (rec,) = json.loads((tmp_path / "s.json").read_text())["files"]
    assert abs(rec["scores"]["plugin_elongation"] - 35.0 / 10.0) < 1e-9
    page = (tmp_path / "g" / "index.html").read_text()
    assert "plugin_elongation" in page
    assert "Longest side of the bounding box over its shortest" in " ".join(page.split())


def test_a_plugin_that_fails_to_import_is_named(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    _install_plugin(site)
    (site / "gielis_test_plugin" / "elongation.py").write_text("import no_such_module\n")
    r = _gielis(["measures"], site, tmp_path)
    assert r.returncode == 1
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and "gielis_test_plugin.elongation" in err[0]
    assert "gielis-test-plugin 0.1" in err[0] and "no_such_module" in err[0]


def test_the_cached_listing_follows_an_edited_plugin(tmp_path):
    site = tmp_path / "site"
    site.mkdir()
    _install_plugin(site)
    assert "over its shortest (a test plug-in)" in _gielis(["measures"], site, tmp_path).stdout
    module = site / "gielis_test_plugin" / "elongation.py"
    module.write_text(module.read_text().replace("(a test plug-in)", "(edited)"))
    again = _gielis(["measures"], site, tmp_path)
    assert "over its shortest (edited)" in again.stdout
    assert "(a test plug-in)" not in again.stdout
