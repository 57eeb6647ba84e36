"""The platform choice happens at import, so it is tested in fresh interpreters."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _run(code: str, **env) -> str:
    e = {k: v for k, v in os.environ.items() if k not in ("PYOPENGL_PLATFORM", "LP_NUM_THREADS")}
    e.update(env)
    e["PYTHONPATH"] = ROOT
    out = subprocess.run([sys.executable, "-c", code], env=e, capture_output=True, text=True,
                         timeout=60, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def test_import_selects_osmesa_and_sizes_llvmpipe_threads():
    code = ("import os; import gielis.render as render; "
            "print(os.environ['PYOPENGL_PLATFORM'], os.environ['LP_NUM_THREADS'])")
    assert _run(code) == f"osmesa {max((os.cpu_count() or 1) - 1, 0)}"


def test_main_process_keeps_a_core_for_binning():
    from gielis.render.backend import main_process_threads

    assert [main_process_threads(n) for n in (1, 2, 16)] == [0, 1, 15]


def test_workers_rasterise_in_their_own_thread_unless_the_user_chose():
    # Spawned workers take a core each: the main process's thread pool must not follow them.
    code = ("import os; import gielis.render as render; "
            "ctx = render.worker_environment(); ctx.__enter__(); "
            "print(os.environ['LP_NUM_THREADS']); "
            "ctx.__exit__(None, None, None); print(os.environ['LP_NUM_THREADS'])")
    main = str(max((os.cpu_count() or 1) - 1, 0))
    assert _run(code).split() == ["0", main]
    assert _run(code, LP_NUM_THREADS="3").split() == ["3", "3"]


def test_user_choices_win():
    code = ("import os; import gielis.render as render; "
            "print(os.environ['PYOPENGL_PLATFORM'], os.environ.get('LP_NUM_THREADS'))")
    assert _run(code, PYOPENGL_PLATFORM="egl") == "egl None"
    assert _run(code, LP_NUM_THREADS="2") == "osmesa 2"


@pytest.mark.slow
def test_render_in_a_fresh_process():
    code = ("import gielis.render as render, trimesh; r = render.Renderer(32, 'dodecahedron-20'); "
            "print(r.render(trimesh.creation.icosphere()).silhouette.shape)")
    assert _run(code) == "(20, 32, 32)"
