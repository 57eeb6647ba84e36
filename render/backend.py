"""Choosing the OpenGL backend and making pyrender's shader cache work under OSMesa.

Everything here must run before ``OpenGL`` is first imported, which is why
``render/__init__.py`` imports this module first.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from contextlib import contextmanager

from .errors import RenderError

__all__ = ["configure_environment", "fix_context_cache", "load_pyrender", "main_process_threads",
           "OSMESA_HINT", "WORKER_ENV", "worker_environment"]

#: Environment spawned render workers start with (values the user set win). One thread per
#: library: the workers already take a core each, and llvmpipe or BLAS thread pools in every
#: worker would fight each other for the same cores.
WORKER_ENV = {"PYOPENGL_PLATFORM": "osmesa", "LP_NUM_THREADS": "0", "OMP_NUM_THREADS": "1",
              "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "OPENCV_FOR_THREADS_NUM": "1"}

OSMESA_HINT = (
    "OSMesa (offscreen OpenGL) is not available: install it with "
    "`sudo apt-get install libosmesa6` (or set PYOPENGL_PLATFORM=egl on a machine with a GPU)"
)


#: True once :func:`configure_environment` chose ``LP_NUM_THREADS`` itself (the user did not),
#: so that spawned workers may be given their own value.
_LP_CHOSEN_HERE = False


def main_process_threads(cpus: int | None = None) -> int:
    """Return the llvmpipe rasteriser threads for a process that renders alone.

    One core fewer than there are: the calling thread keeps the last one to bin the next
    views' triangles while the others rasterise the views before (0, the calling thread
    only, on one core).

    Parameters
    ----------
    cpus : int, optional
        The number of cores (default: ``os.cpu_count()``).

    Returns
    -------
    int
        The value for ``LP_NUM_THREADS``.
    """
    cpus = os.cpu_count() if cpus is None else cpus
    return max(int(cpus or 1) - 1, 0)


def configure_environment() -> None:
    """Pick OSMesa unless the user chose a platform, and size llvmpipe's thread pool.

    A process rendering alone gets :func:`main_process_threads` rasteriser threads: on the
    2-core machine the depth pass then draws and rasterises on both cores at once, 1.35x the
    single-threaded rate (benchmarks/RESULTS.md). Spawned workers get ``LP_NUM_THREADS=0``
    (:data:`WORKER_ENV`): one process per core beats thread pools fighting for the same
    cores (docs/ARCHITECTURE.md, "OSMesa facts"). Both are defaults only; a value the user
    set wins.
    """
    global _LP_CHOSEN_HERE
    os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
    if os.environ["PYOPENGL_PLATFORM"] == "osmesa" and "LP_NUM_THREADS" not in os.environ:
        os.environ["LP_NUM_THREADS"] = str(main_process_threads())
        _LP_CHOSEN_HERE = True


@contextmanager
def worker_environment():
    """Set :data:`WORKER_ENV` while worker processes are spawned, restore it afterwards.

    A spawned child reads its environment at start, before it imports numpy or OpenGL,
    which is the only time these settings take effect, so they must be in the parent's
    environment whenever a pool starts (or restarts) a process. Values the user set win; the
    main process's own llvmpipe thread count (chosen here, not by the user) does not.
    """
    saved = {k: os.environ.get(k) for k in WORKER_ENV}
    for k, v in WORKER_ENV.items():
        if k == "LP_NUM_THREADS" and _LP_CHOSEN_HERE:
            os.environ[k] = v
        else:
            os.environ.setdefault(k, v)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _osmesa_library_present() -> bool:
    """Tell whether the dynamic loader can find libOSMesa."""
    return ctypes.util.find_library("OSMesa") is not None


def fix_context_cache() -> None:
    """Make ``OpenGL.contextdata.getContext`` return a hashable integer address.

    Under PyOpenGL >= 3.1.9 with OSMesa it returns a new ctypes pointer object on every call,
    so pyrender's shader-program cache (keyed on it) never hits: every render compiles and keeps
    a new program (+0.5 MB and about twice the time per view; docs/ARCHITECTURE.md,
    "OSMesa facts"). Keying on the integer address restores the cache. Patching is
    idempotent.
    """
    # OpenGL is imported only after configure_environment() chose the platform
    from OpenGL import contextdata

    if getattr(contextdata.getContext, "_gielis_fixed", False):
        return
    original = contextdata.getContext

    def get_context(context=None):
        ctx = original(context)
        if isinstance(ctx, int):
            return ctx
        return ctypes.cast(ctx, ctypes.c_void_p).value

    get_context._gielis_fixed = True  # type: ignore[attr-defined]
    get_context._gielis_original = original  # type: ignore[attr-defined]
    contextdata.getContext = get_context


def load_pyrender():
    """Import pyrender on the configured platform, or raise one clear :class:`RenderError`."""
    configure_environment()
    if os.environ["PYOPENGL_PLATFORM"] == "osmesa" and not _osmesa_library_present():
        raise RenderError(OSMESA_HINT)
    try:
        # imported here, after the platform is set: PyOpenGL reads it at import time
        import pyrender
        from OpenGL import GL  # noqa: F401  (fails here, not mid-render, if GL is unusable)
    except Exception as err:  # noqa: BLE001  PyOpenGL raises assorted types when the library is missing
        if os.environ["PYOPENGL_PLATFORM"] == "osmesa":
            raise RenderError(f"{OSMESA_HINT} ({type(err).__name__}: {err})") from err
        raise RenderError(
            f"OpenGL platform {os.environ['PYOPENGL_PLATFORM']!r} failed to load: {err}"
        ) from err
    fix_context_cache()
    return pyrender
