"""The depth pass every measure needs: one mesh, many views, a minimal shader.

pyrender's depth shader multiplies three 4x4 matrices per vertex and reads an instanced model
matrix; llvmpipe runs it for every vertex of every view. Here the vertex shader is one matrix
times a vector, the fragment shader is empty, the vertices and indices live in buffers this
pass owns (resized, never recreated per mesh) and every view is one draw call into its own
tile of the framebuffer. The pass draws into a single-sampled depth buffer of its own, so
depth is never averaged across a silhouette edge by a platform's multisampled default
framebuffer (EGL), and OSMesa draws 2-3 % faster into it than into its default one.
"""

from __future__ import annotations

import numpy as np

from .glpass import MeshPass

__all__ = ["DepthPass"]

#: Views drawn between flushes. llvmpipe bins a flush's triangles, then rasterises them: with
#: a rasteriser thread it does so while the calling thread bins the next views, so a few
#: flushes per candidate beat one (1.35x on 2 cores, measured at 42 views); single-threaded,
#: 2-3 flushes are 3 % faster than one (the bins stay nearer the cache) and a flush per view
#: 12 % slower.
_FLUSH_EVERY = 14

_VERTEX = """#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 MVP;
void main() { gl_Position = MVP * vec4(position, 1.0); }
"""
_FRAGMENT = """#version 330 core
void main() {}
"""


class DepthPass(MeshPass):
    """Depth-only multi-view drawing in the current OpenGL context.

    Parameters
    ----------
    width, height : int
        Size of the buffer the tiles lie in.
    """

    def __init__(self, width: int, height: int):
        # OpenGL is imported after gielis.render chose the platform (PyOpenGL reads it once)
        from OpenGL import GL

        super().__init__(width, height, _VERTEX, _FRAGMENT, attributes=1,
                         renderbuffers=[(GL.GL_DEPTH_COMPONENT24, GL.GL_DEPTH_ATTACHMENT)])
        self._mvp = self.uniform("MVP")
        self._scratch = None

    def upload(self, vertices: np.ndarray, faces: np.ndarray) -> None:
        """Make ``vertices`` (V, 3) and triangle ``faces`` (F, 3) the mesh to draw."""
        super().upload(vertices, faces=faces)

    def draw(self, mvps: np.ndarray, tiles, cull: bool) -> None:
        """Draw the mesh once per (MVP matrix, tile); tiles are (x, y, w, h) from bottom-left.

        Culling halves the fragments of a closed mesh but drops faces of a badly wound one,
        so it is the caller's choice.
        """
        GL = self._gl
        cols = np.ascontiguousarray(np.swapaxes(mvps, 1, 2), dtype=np.float32)  # column-major
        self._begin()
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glDepthRange(0.0, 1.0)
        GL.glDisable(GL.GL_BLEND)
        GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
        (GL.glEnable if cull else GL.glDisable)(GL.GL_CULL_FACE)
        GL.glCullFace(GL.GL_BACK)
        GL.glFrontFace(GL.GL_CCW)
        # One clear of the whole buffer: one scissored clear per view cost 2-3 ms more per
        # candidate (measured at 42 views).
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glClear(GL.GL_DEPTH_BUFFER_BIT)
        # The scissor keeps each view inside its tile whatever the mesh does.
        GL.glEnable(GL.GL_SCISSOR_TEST)
        for i, (m, (x, y, w, h)) in enumerate(zip(cols, tiles, strict=True)):
            GL.glViewport(x, y, w, h)
            GL.glScissor(x, y, w, h)
            GL.glUniformMatrix4fv(self._mvp, 1, GL.GL_FALSE, m)
            self._draw_mesh()
            if i % _FLUSH_EVERY == _FLUSH_EVERY - 1:
                GL.glFlush()
        self._end()
        GL.glFlush()

    def read(self, width: int, height: int) -> np.ndarray:
        """Window depth of the bottom-left ``width`` x ``height`` (rows bottom-up), in [0, 1].

        1 is the background. The array is this pass's own and is overwritten by the next
        read: copy what must be kept (one fresh buffer per read would cost page faults).
        """
        GL = self._gl
        if self._scratch is None or self._scratch.shape != (height, width):
            self._scratch = np.empty((height, width), dtype=np.float32)
        return self._read(width, height, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT, self._scratch)
