"""A pyrender renderer that draws many views into tiles of one framebuffer.

Reading pixels back is a large share of a small view's cost under OSMesa, so all views of a
candidate are drawn side by side and read back once (DESIGN.md measured 1.3-1.6x faster than
one read per view). pyrender's own passes are kept; only the viewport it draws into changes.
"""

from __future__ import annotations

import ctypes
import os

import numpy as np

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

        def draw_depth_tiles(self, scene, views, projection, cull: bool) -> None:
            """Draw every mesh of ``scene`` depth-only into many tiles, with one flush.

            pyrender's own pass would rebind the program, re-upload the projection and
            flush once per view; for small views that overhead rivals the rasterising.
            ``views`` is a sequence of (view_matrix, tile); ``projection`` the 4x4 matrix.
            """
            flags = pyrender.RenderFlags.DEPTH_ONLY
            self._update_context(scene, flags)
            if self.use_fbo:
                self._configure_main_framebuffer()
                GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._main_fb_ms)
            else:
                GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, 0)
            GL.glEnable(GL.GL_DEPTH_TEST)
            GL.glDepthMask(GL.GL_TRUE)
            GL.glDepthFunc(GL.GL_LESS)
            GL.glDepthRange(0.0, 1.0)
            GL.glDisable(GL.GL_BLEND)
            GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
            # Culling halves the fragments of a closed mesh but drops faces of a badly wound
            # one, so it is the caller's choice.
            (GL.glEnable if cull else GL.glDisable)(GL.GL_CULL_FACE)
            GL.glCullFace(GL.GL_BACK)
            GL.glEnable(GL.GL_SCISSOR_TEST)
            # Nothing reads the colour of a depth pass; masking it spares llvmpipe the writes.
            GL.glColorMask(GL.GL_FALSE, GL.GL_FALSE, GL.GL_FALSE, GL.GL_FALSE)
            items = []
            for node in scene.mesh_nodes:
                if not node.mesh.is_visible:
                    continue
                for prim in node.mesh.primitives:
                    program = self._get_primitive_program(
                        prim, flags, pyrender.constants.ProgramFlags.USE_MATERIAL
                    )
                    items.append((prim, program, scene.get_pose(node)))
            for x, y, w, h in (tile for _, tile in views):
                GL.glScissor(x, y, w, h)
                GL.glClear(GL.GL_DEPTH_BUFFER_BIT)
            for prim, program, model in items:
                program._bind()
                program.set_uniform("P", projection)
                program.set_uniform("M", model)
                prim._bind()
                n = prim.indices.size
                for view, (x, y, w, h) in views:
                    GL.glViewport(x, y, w, h)
                    GL.glScissor(x, y, w, h)
                    program.set_uniform("V", view)
                    GL.glDrawElementsInstanced(
                        prim.mode, n, GL.GL_UNSIGNED_INT, ctypes.c_void_p(0), 1
                    )
                prim._unbind()
                program._unbind()
            GL.glColorMask(GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE)
            GL.glFlush()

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

    def make_current(self) -> None:
        self.platform.make_current()

    def draw(self, scene, flags: int, tile: tuple[int, int, int, int]) -> None:
        """Draw ``scene`` from its main camera into ``tile`` (x, y from the bottom-left)."""
        self.renderer.tile = tile
        self.renderer.render(scene, flags)

    def draw_depth(self, scene, views, projection, cull: bool = False) -> None:
        """Depth-only draw of many (view_matrix, tile) pairs; see ``draw_depth_tiles``."""
        self.renderer.draw_depth_tiles(scene, views, projection, cull)

    def read(self, width: int, height: int, depth: bool, color: bool):
        """Read the bottom-left ``width`` x ``height`` of the buffer (rows bottom-up).

        Returns
        -------
        depth : (height, width) float32 window depth in [0, 1] (1 = background), or None
        color : (height, width, 3) uint8, or None
        """
        GL = self._gl
        GL.glDisable(GL.GL_SCISSOR_TEST)
        r = self.renderer
        if r.use_fbo:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, r._main_fb_ms)
            GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, r._main_fb)
            bits = (GL.GL_COLOR_BUFFER_BIT if color else 0) | (
                GL.GL_DEPTH_BUFFER_BIT if depth else 0
            )
            GL.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, bits, GL.GL_NEAREST)
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, r._main_fb)
        else:
            GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
            GL.glReadBuffer(GL.GL_FRONT)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        d = c = None
        if depth:
            buf = GL.glReadPixels(0, 0, width, height, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
            d = np.frombuffer(buf, dtype=np.float32).reshape(height, width)
        if color:
            buf = GL.glReadPixels(0, 0, width, height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
            c = np.frombuffer(buf, dtype=np.uint8).reshape(height, width, 3)
        return d, c

    def close(self) -> None:
        """Free the GL resources and the context (safe to call twice)."""
        if self.platform is None:
            return
        try:
            self.platform.make_current()
            self.renderer.delete()
        finally:
            self.platform.delete_context()
            self.platform = None
