"""The depth pass every measure needs: one mesh, many views, a minimal shader.

pyrender's depth shader multiplies three 4x4 matrices per vertex and reads an instanced model
matrix; llvmpipe runs it for every vertex of every view. Here the vertex shader is one matrix
times a vector, the fragment shader is empty, the vertices and indices live in buffers this
pass owns (resized, never recreated per mesh) and every view is one draw call into its own
tile of the framebuffer. On a platform with framebuffer objects (EGL) the pass draws into its
own single-sampled depth buffer, so depth is never averaged across a silhouette edge by
multisampling.
"""

from __future__ import annotations

import ctypes

import numpy as np

__all__ = ["DepthPass"]

#: Views drawn between flushes. llvmpipe bins a flush's triangles, then rasterises them: with
#: a rasteriser thread it does so while the calling thread bins the next views, so 42 views
#: in three flushes ran 1.35x one flush on 2 cores; single-threaded, 2-3 flushes are 3 % faster
#: than one (the bins stay nearer the cache) and a flush per view 12 % slower.
_FLUSH_EVERY = 14

_VERTEX = """#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 MVP;
void main() { gl_Position = MVP * vec4(position, 1.0); }
"""
_FRAGMENT = """#version 330 core
void main() {}
"""


class DepthPass:
    """Depth-only multi-view drawing in the current OpenGL context.

    Parameters
    ----------
    width, height : int
        Size of the buffer the tiles lie in.
    own_framebuffer : bool
        Draw into a framebuffer object of this pass (single-sampled, whatever the platform's
        default framebuffer is; 2-3 % faster under OSMesa too); otherwise into the context's
        default framebuffer.
    """

    def __init__(self, width: int, height: int, own_framebuffer: bool):
        from OpenGL import GL
        from OpenGL.GL import shaders

        self._gl = GL
        self.width, self.height = int(width), int(height)
        self._program = shaders.compileProgram(
            shaders.compileShader(_VERTEX, GL.GL_VERTEX_SHADER),
            shaders.compileShader(_FRAGMENT, GL.GL_FRAGMENT_SHADER),
            validate=False,
        )
        self._mvp = GL.glGetUniformLocation(self._program, "MVP")
        self._vao = GL.glGenVertexArrays(1)
        self._vbo, self._ebo = GL.glGenBuffers(2)
        self._vbo_bytes = self._ebo_bytes = 0
        self._count = 0
        self._scratch = None
        GL.glBindVertexArray(self._vao)
        GL.glBindBuffer(GL.GL_ARRAY_BUFFER, self._vbo)
        GL.glVertexAttribPointer(0, 3, GL.GL_FLOAT, GL.GL_FALSE, 12, ctypes.c_void_p(0))
        GL.glEnableVertexAttribArray(0)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self._ebo)
        GL.glBindVertexArray(0)
        self._fbo = self._rbo = None
        if own_framebuffer:
            self._rbo = GL.glGenRenderbuffers(1)
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, self._rbo)
            GL.glRenderbufferStorage(
                GL.GL_RENDERBUFFER, GL.GL_DEPTH_COMPONENT24, self.width, self.height
            )
            self._fbo = GL.glGenFramebuffers(1)
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._fbo)
            GL.glFramebufferRenderbuffer(
                GL.GL_FRAMEBUFFER, GL.GL_DEPTH_ATTACHMENT, GL.GL_RENDERBUFFER, self._rbo
            )
            # A depth-only framebuffer is complete once it neither draws nor reads colour.
            GL.glDrawBuffer(GL.GL_NONE)
            GL.glReadBuffer(GL.GL_NONE)
            status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
            GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
            if status != GL.GL_FRAMEBUFFER_COMPLETE:
                raise RuntimeError(f"depth framebuffer incomplete (status {status:#x})")

    def upload(self, vertices: np.ndarray, faces: np.ndarray) -> None:
        """Make ``vertices`` (V, 3) and triangle ``faces`` (F, 3) the mesh to draw."""
        GL = self._gl
        v = np.ascontiguousarray(vertices, dtype=np.float32)
        f = np.ascontiguousarray(faces, dtype=np.uint32)
        GL.glBindVertexArray(self._vao)
        self._vbo_bytes = _fill(GL, GL.GL_ARRAY_BUFFER, self._vbo, v, self._vbo_bytes)
        self._ebo_bytes = _fill(GL, GL.GL_ELEMENT_ARRAY_BUFFER, self._ebo, f, self._ebo_bytes)
        GL.glBindVertexArray(0)
        self._count = f.size

    def draw(self, mvps: np.ndarray, tiles, cull: bool) -> None:
        """Draw the mesh once per (MVP matrix, tile); tiles are (x, y, w, h) from bottom-left.

        Culling halves the fragments of a closed mesh but drops faces of a badly wound one,
        so it is the caller's choice.
        """
        GL = self._gl
        cols = np.ascontiguousarray(np.swapaxes(mvps, 1, 2), dtype=np.float32)  # column-major
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._fbo or 0)
        GL.glUseProgram(self._program)
        GL.glBindVertexArray(self._vao)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glDepthRange(0.0, 1.0)
        GL.glDisable(GL.GL_BLEND)
        GL.glPolygonMode(GL.GL_FRONT_AND_BACK, GL.GL_FILL)
        (GL.glEnable if cull else GL.glDisable)(GL.GL_CULL_FACE)
        GL.glCullFace(GL.GL_BACK)
        GL.glFrontFace(GL.GL_CCW)
        # Nothing reads the colour of a depth pass; masking it spares llvmpipe the writes.
        GL.glColorMask(GL.GL_FALSE, GL.GL_FALSE, GL.GL_FALSE, GL.GL_FALSE)
        # One clear of the whole buffer: 42 scissored ones cost 2-3 ms more per candidate.
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glClear(GL.GL_DEPTH_BUFFER_BIT)
        # The scissor keeps each view inside its tile whatever the mesh does.
        GL.glEnable(GL.GL_SCISSOR_TEST)
        for i, (m, (x, y, w, h)) in enumerate(zip(cols, tiles, strict=True)):
            GL.glViewport(x, y, w, h)
            GL.glScissor(x, y, w, h)
            GL.glUniformMatrix4fv(self._mvp, 1, GL.GL_FALSE, m)
            GL.glDrawElements(GL.GL_TRIANGLES, self._count, GL.GL_UNSIGNED_INT, None)
            if i % _FLUSH_EVERY == _FLUSH_EVERY - 1:
                GL.glFlush()
        GL.glColorMask(GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glBindVertexArray(0)
        GL.glUseProgram(0)
        GL.glFlush()

    def read(self, width: int, height: int) -> np.ndarray:
        """Window depth of the bottom-left ``width`` x ``height`` (rows bottom-up), in [0, 1].

        1 is the background. The array is this pass's own and is overwritten by the next
        read: copy what must be kept (one fresh buffer per read would cost page faults).
        """
        GL = self._gl
        if self._scratch is None or self._scratch.shape != (height, width):
            self._scratch = np.empty((height, width), dtype=np.float32)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._fbo or 0)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        GL.glReadPixels(0, 0, width, height, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT, self._scratch)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
        return self._scratch

    def delete(self) -> None:
        """Free the program, buffers and framebuffer (the context must be current)."""
        GL = self._gl
        if self._program is None:
            return
        GL.glDeleteProgram(self._program)
        GL.glDeleteVertexArrays(1, [self._vao])
        GL.glDeleteBuffers(2, [self._vbo, self._ebo])
        if self._fbo is not None:
            GL.glDeleteFramebuffers(1, [self._fbo])
            GL.glDeleteRenderbuffers(1, [self._rbo])
        self._program = None


def _fill(GL, target, buffer, data: np.ndarray, capacity: int) -> int:
    """Copy ``data`` into ``buffer``, growing it only when it is too small; the new capacity."""
    GL.glBindBuffer(target, buffer)
    if data.nbytes > capacity:
        capacity = max(data.nbytes, 2 * capacity)
        GL.glBufferData(target, capacity, None, GL.GL_DYNAMIC_DRAW)
    GL.glBufferSubData(target, 0, data.nbytes, data)
    return capacity
