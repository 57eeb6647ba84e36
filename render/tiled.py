"""A pyrender renderer that draws many views into tiles of one framebuffer.

Reading pixels back is a large share of a small view's cost under OSMesa, so all views of a
candidate are drawn side by side and read back once (DESIGN.md measured 1.3-1.6x faster than
one read per view). The lit colour pass is pyrender's own, with only the viewport it draws into
changed; the depth pass is :class:`render.depthpass.DepthPass`.
"""

from __future__ import annotations

import os

import numpy as np

from .depthpass import DepthPass

__all__ = ["TileContext"]


def _make_gl_renderer_class(pyrender):
    from OpenGL import GL

    class TiledGLRenderer(pyrender.Renderer):
        """pyrender's Renderer, drawing into ``self.tile`` = (x, y, w, h) of the buffer."""

        tile: tuple[int, int, int, int] = (0, 0, 1, 1)
        use_fbo: bool = False

        def _get_camera_matrices(self, scene):
            # pyrender sizes the projection to the whole buffer; each view is one tile.
            node = scene.main_camera_node
            _, _, w, h = self.tile
            P = node.camera.get_projection_matrix(width=w, height=h)
            return np.linalg.inv(scene.get_pose(node)), P

        def _configure_forward_pass_viewport(self, flags):
            if self.use_fbo:
                self._configure_main_framebuffer()
                GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._main_fb_ms)
            else:
                GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, 0)
            x, y, w, h = self.tile
            GL.glViewport(x, y, w, h)
            # The scissor keeps pyrender's glClear inside this tile, sparing the others.
            GL.glEnable(GL.GL_SCISSOR_TEST)
            GL.glScissor(x, y, w, h)
            GL.glEnable(GL.GL_DEPTH_TEST)
            GL.glDepthMask(GL.GL_TRUE)
            GL.glDepthFunc(GL.GL_LESS)
            GL.glDepthRange(0.0, 1.0)

    return TiledGLRenderer


class TileContext:
    """One OpenGL context with a ``width`` x ``height`` framebuffer and a tiled renderer.

    Parameters
    ----------
    pyrender : module
        The imported pyrender (after :func:`render.backend.load_pyrender`).
    width, height : int
        Framebuffer size in pixels.
    """

    def __init__(self, pyrender, width: int, height: int):
        from OpenGL import GL

        self._gl = GL
        self.width, self.height = int(width), int(height)
        name = os.environ.get("PYOPENGL_PLATFORM", "osmesa")
        if name == "osmesa":
            from pyrender.platforms.osmesa import OSMesaPlatform

            self.platform = OSMesaPlatform(self.width, self.height)
        elif name == "egl":
            from pyrender.platforms import egl

            device = os.environ.get("EGL_DEVICE_ID")
            dev = egl.get_device_by_index(int(device)) if device else None
            self.platform = egl.EGLPlatform(self.width, self.height, device=dev)
        else:
            from pyrender.platforms.pyglet_platform import PygletPlatform

            self.platform = PygletPlatform(self.width, self.height)
        self.platform.init_context()
        self.platform.make_current()
        self.renderer = _make_gl_renderer_class(pyrender)(self.width, self.height)
        self.renderer.use_fbo = bool(self.platform.supports_framebuffers())
        self.depth = DepthPass(self.width, self.height, own_framebuffer=True)

    def make_current(self) -> None:
        self.platform.make_current()

    def draw(self, scene, flags: int, tile: tuple[int, int, int, int]) -> None:
        """Draw ``scene`` from its main camera into ``tile`` (x, y from the bottom-left)."""
        self.renderer.tile = tile
        self.renderer.render(scene, flags)

    def read_color(self, width: int, height: int) -> np.ndarray:
        """The colour of the bottom-left ``width`` x ``height`` of the buffer (rows bottom-up).

        Returns
        -------
        (height, width, 3) uint8
        """
        GL = self._gl
        GL.glDisable(GL.GL_SCISSOR_TEST)
        r = self.renderer
        if r.use_fbo:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, r._main_fb_ms)
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, r._main_fb)
            GL.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height,
                                 GL.GL_COLOR_BUFFER_BIT, GL.GL_NEAREST)
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, r._main_fb)
        else:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
            GL.glReadBuffer(GL.GL_FRONT)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        buf = GL.glReadPixels(0, 0, width, height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
        return np.frombuffer(buf, dtype=np.uint8).reshape(height, width, 3)

    def close(self) -> None:
        """Free the GL resources and the context (safe to call twice)."""
        if self.platform is None:
            return
        try:
            self.platform.make_current()
            self.depth.delete()
            self.renderer.delete()
        finally:
            self.platform.delete_context()
            self.platform = None
