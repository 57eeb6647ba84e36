"""One OpenGL context whose buffer holds many views side by side, and its passes.

Reading pixels back is a large share of a small view's cost under OSMesa, so all views of a
candidate are drawn side by side and read back once (faster than one read per view; the
figures are in benchmarks/RESULTS.md). pyrender supplies the platform (OSMesa, EGL or
pyglet) and the camera matrices; the drawing is
:class:`gielis.render.depthpass.DepthPass` and, for pictures,
:class:`gielis.render.colorpass.ColorPass`, each with a framebuffer of its own.
"""

from __future__ import annotations

import os

from .depthpass import DepthPass

__all__ = ["TileContext"]


class TileContext:
    """One OpenGL context for a ``width`` x ``height`` buffer of tiles, with its depth pass.

    pyrender's platform classes make the context: call
    :func:`render.backend.load_pyrender` first.

    Parameters
    ----------
    width, height : int
        Buffer size in pixels.
    """

    def __init__(self, width: int, height: int):
        self.width, self.height = int(width), int(height)
        name = os.environ.get("PYOPENGL_PLATFORM", "osmesa")
        if name == "osmesa":
            # each platform module loads its own GL library: import only the one in use
            from pyrender.platforms.osmesa import OSMesaPlatform

            self.platform = OSMesaPlatform(self.width, self.height)
        elif name == "egl":
            from pyrender.platforms import egl  # as above: only the platform in use

            device = os.environ.get("EGL_DEVICE_ID")
            dev = egl.get_device_by_index(int(device)) if device else None
            self.platform = egl.EGLPlatform(self.width, self.height, device=dev)
        else:
            from pyrender.platforms.pyglet_platform import PygletPlatform  # as above

            self.platform = PygletPlatform(self.width, self.height)
        self.platform.init_context()
        self.platform.make_current()
        self.depth = DepthPass(self.width, self.height)

    def make_current(self) -> None:
        """Make this buffer's GL context the current one."""
        self.platform.make_current()

    def close(self) -> None:
        """Free the GL resources and the context (safe to call twice)."""
        if self.platform is None:
            return
        try:
            self.platform.make_current()
            self.depth.delete()
        finally:
            self.platform.delete_context()
            self.platform = None
