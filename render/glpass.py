"""What the depth and colour passes share: a program, a mesh in buffers, a framebuffer."""

from __future__ import annotations

import ctypes

import numpy as np

__all__ = ["MeshPass"]


class MeshPass:
    """One shader program drawing one triangle mesh into a framebuffer object of its own.

    The mesh lives in ``attributes`` float3 vertex buffers (attribute locations 0, 1,
    ...) and an index buffer, resized only when a mesh outgrows them, never recreated per
    mesh. Subclasses draw and read.

    Parameters
    ----------
    width, height : int
        Size of the framebuffer (the buffer the tiles lie in).
    vertex, fragment : str
        GLSL sources.
    attributes : int
        Number of float3 vertex attributes.
    renderbuffers : sequence of (internal format, attachment)
        The framebuffer's storage, e.g. ``[(GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT)]``.
    """

    def __init__(self, width: int, height: int, vertex: str, fragment: str, attributes: int,
                 renderbuffers):
        # OpenGL is imported after gielis.render chose the platform (PyOpenGL reads it once)
        from OpenGL import GL
        from OpenGL.GL import shaders  # (the same)

        self._gl = GL
        self.width, self.height = int(width), int(height)
        self._program = shaders.compileProgram(
            shaders.compileShader(vertex, GL.GL_VERTEX_SHADER),
            shaders.compileShader(fragment, GL.GL_FRAGMENT_SHADER),
            validate=False,
        )
        self._vao = GL.glGenVertexArrays(1)
        self._buffers = [int(b) for b in np.atleast_1d(GL.glGenBuffers(attributes + 1))]
        self._capacity = [0] * (attributes + 1)
        self._count = 0
        GL.glBindVertexArray(self._vao)
        for loc, buf in enumerate(self._buffers[:-1]):
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buf)
            GL.glVertexAttribPointer(loc, 3, GL.GL_FLOAT, GL.GL_FALSE, 12, ctypes.c_void_p(0))
            GL.glEnableVertexAttribArray(loc)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self._buffers[-1])
        GL.glBindVertexArray(0)

        self._rbos = [int(b) for b in np.atleast_1d(GL.glGenRenderbuffers(len(renderbuffers)))]
        self._fbo = GL.glGenFramebuffers(1)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._fbo)
        has_color = False
        for rbo, (fmt, attachment) in zip(self._rbos, renderbuffers, strict=True):
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, rbo)
            GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, fmt, self.width, self.height)
            GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, attachment, GL.GL_RENDERBUFFER, rbo)
            has_color |= attachment == GL.GL_COLOR_ATTACHMENT0
        if not has_color:  # a depth-only framebuffer is complete once it names no colour
            GL.glDrawBuffer(GL.GL_NONE)
            GL.glReadBuffer(GL.GL_NONE)
        status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        if status != GL.GL_FRAMEBUFFER_COMPLETE:
            raise RuntimeError(f"{type(self).__name__} framebuffer incomplete "
                               f"(status {status:#x})")

    def uniform(self, name: str) -> int:
        """Return the location of the uniform ``name`` in this pass's program."""
        return self._gl.glGetUniformLocation(self._program, name)

    def upload(self, *attributes: np.ndarray, faces: np.ndarray) -> None:
        """Make the (V, 3) vertex ``attributes`` and triangle ``faces`` the mesh to draw."""
        GL = self._gl
        arrays = [np.ascontiguousarray(a, dtype=np.float32) for a in attributes]
        arrays.append(np.ascontiguousarray(faces, dtype=np.uint32))
        targets = [GL.GL_ARRAY_BUFFER] * len(attributes) + [GL.GL_ELEMENT_ARRAY_BUFFER]
        GL.glBindVertexArray(self._vao)  # the index buffer binding belongs to the VAO
        for i, (target, data) in enumerate(zip(targets, arrays, strict=True)):
            GL.glBindBuffer(target, self._buffers[i])
            if data.nbytes > self._capacity[i]:
                self._capacity[i] = max(data.nbytes, 2 * self._capacity[i])
                GL.glBufferData(target, self._capacity[i], None, GL.GL_DYNAMIC_DRAW)
            GL.glBufferSubData(target, 0, data.nbytes, data)
        GL.glBindVertexArray(0)
        self._count = arrays[-1].size

    def _begin(self) -> None:
        """Bind the framebuffer, program and mesh for drawing."""
        GL = self._gl
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._fbo)
        GL.glUseProgram(self._program)
        GL.glBindVertexArray(self._vao)

    def _end(self) -> None:
        GL = self._gl
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glBindVertexArray(0)
        GL.glUseProgram(0)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, 0)

    def _draw_mesh(self) -> None:
        GL = self._gl
        GL.glDrawElements(GL.GL_TRIANGLES, self._count, GL.GL_UNSIGNED_INT, None)

    def _read(self, width: int, height: int, fmt, kind, out=None):
        """GlReadPixels of the bottom-left ``width`` x ``height`` of this framebuffer."""
        GL = self._gl
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._fbo)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        if out is None:
            out = GL.glReadPixels(0, 0, width, height, fmt, kind)
        else:
            GL.glReadPixels(0, 0, width, height, fmt, kind, out)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
        return out

    def delete(self) -> None:
        """Free the program, buffers and framebuffer (the context must be current)."""
        GL = self._gl
        if self._program is None:
            return
        GL.glDeleteProgram(self._program)
        GL.glDeleteVertexArrays(1, [self._vao])
        GL.glDeleteBuffers(len(self._buffers), self._buffers)
        GL.glDeleteFramebuffers(1, [self._fbo])
        GL.glDeleteRenderbuffers(len(self._rbos), self._rbos)
        self._program = None
