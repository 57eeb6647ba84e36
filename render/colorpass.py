"""The lit colour pass for pictures: smooth normals, three camera-held lights, one shader.

pyrender's forward pass runs a general PBR shader (light loops, texture and shadow branches)
that costs llvmpipe about 0.4 µs a pixel; pictures are drawn at twice their size for
antialiasing, so a 160 px thumbnail took 52 ms. This pass evaluates the same lighting model
as pyrender's shader does for our one material (metallic-roughness GGX: Schlick Fresnel,
Smith-Schlick occlusion, Lambert diffuse, ambient, gamma 2.2) with everything but the
geometry baked into the shader. Back faces (seen through the holes of an open file) are
lit as if they faced the camera.
"""

from __future__ import annotations

import ctypes

import numpy as np

__all__ = ["ColorPass", "Light"]


class Light(tuple):
    """A directional light riding on the camera: it shines from ``towards`` (camera space:
    x right, y up, z towards the viewer) onto the shape with ``color`` x ``intensity``."""

    def __new__(cls, towards, color, intensity):
        return super().__new__(cls, (tuple(towards), tuple(color), float(intensity)))


_VERTEX = """#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 MVP;
uniform mat4 MV;
out vec3 p_cam;
out vec3 n_cam;
void main() {
    gl_Position = MVP * vec4(position, 1.0);
    p_cam = (MV * vec4(position, 1.0)).xyz;
    n_cam = mat3(MV) * normal;
}
"""

_FRAGMENT = """#version 330 core
in vec3 p_cam;
in vec3 n_cam;
out vec4 frag_color;
const float PI = 3.141592653589793;
const vec3 BASE = vec3(%(base)s);
const vec3 AMBIENT = vec3(%(ambient)s);
const float ROUGH = %(roughness)s;
const vec3 F0 = vec3(0.04);
%(lights)s
vec3 brdf(vec3 n, vec3 v, vec3 l, vec3 radiance) {
    vec3 h = normalize(l + v);
    float nl = clamp(dot(n, l), 0.001, 1.0);
    float nv = clamp(abs(dot(n, v)), 0.001, 1.0);
    float nh = clamp(dot(n, h), 0.0, 1.0);
    float vh = clamp(dot(v, h), 0.0, 1.0);
    vec3 F = F0 + (1.0 - F0) * pow(1.0 - vh, 5.0);
    float k = (ROUGH + 1.0) * (ROUGH + 1.0) / 8.0;
    float G = nv / (nv * (1.0 - k) + k) * nl / (nl * (1.0 - k) + k);
    float a2 = ROUGH * ROUGH * ROUGH * ROUGH;
    float d = nh * nh * (a2 - 1.0) + 1.0;
    float D = a2 / (PI * d * d);
    vec3 c_diff = BASE * (1.0 - 0.04);
    return nl * radiance * ((1.0 - F) * c_diff / PI + F * G * D / (4.0 * nl * nv + 0.001));
}
void main() {
    vec3 n = normalize(n_cam);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(-p_cam);
    vec3 color = BASE * AMBIENT;
%(sum)s
    frag_color = vec4(clamp(pow(color, vec3(1.0 / 2.2)), 0.0, 1.0), 1.0);
}
"""


def _vec(x) -> str:
    return ", ".join(f"{float(c):.9g}" for c in x)


def fragment_source(base, ambient, roughness: float, lights) -> str:
    """The fragment shader for one material and light set (constants baked in)."""
    decl, total = [], []
    for i, (towards, color, intensity) in enumerate(lights):
        d = np.asarray(towards, dtype=np.float64)
        d = d / np.linalg.norm(d)
        radiance = np.asarray(color, dtype=np.float64) * intensity
        decl.append(f"const vec3 L{i} = vec3({_vec(d)});\n"
                    f"const vec3 R{i} = vec3({_vec(radiance)});")
        total.append(f"    color += brdf(n, v, L{i}, R{i});")
    return _FRAGMENT % {"base": _vec(base[:3]), "ambient": _vec(ambient),
                        "roughness": f"{float(roughness):.9g}", "lights": "\n".join(decl),
                        "sum": "\n".join(total)}


class ColorPass:
    """Lit drawing of one mesh into many tiles, in a framebuffer of its own.

    Parameters
    ----------
    width, height : int
        Size of the buffer the tiles lie in.
    base, ambient : RGB in [0, 1]
        The material's base colour and the ambient light (linear, as pyrender takes them).
    roughness : float
        Perceptual roughness of the (non-metallic) material.
    lights : sequence of :class:`Light`
    background : RGB in [0, 1]
        Clear colour, written as is.
    """

    def __init__(self, width: int, height: int, *, base, ambient, roughness: float,
                 lights, background):
        from OpenGL import GL
        from OpenGL.GL import shaders

        self._gl = GL
        self.width, self.height = int(width), int(height)
        self.background = tuple(float(c) for c in background)
        self._program = shaders.compileProgram(
            shaders.compileShader(_VERTEX, GL.GL_VERTEX_SHADER),
            shaders.compileShader(fragment_source(base, ambient, roughness, lights),
                                  GL.GL_FRAGMENT_SHADER),
            validate=False,
        )
        self._mvp = GL.glGetUniformLocation(self._program, "MVP")
        self._mv = GL.glGetUniformLocation(self._program, "MV")
        self._vao = GL.glGenVertexArrays(1)
        self._vbo, self._nbo, self._ebo = GL.glGenBuffers(3)
        self._bytes = [0, 0, 0]
        self._count = 0
        GL.glBindVertexArray(self._vao)
        for loc, buf in ((0, self._vbo), (1, self._nbo)):
            GL.glBindBuffer(GL.GL_ARRAY_BUFFER, buf)
            GL.glVertexAttribPointer(loc, 3, GL.GL_FLOAT, GL.GL_FALSE, 12, ctypes.c_void_p(0))
            GL.glEnableVertexAttribArray(loc)
        GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, self._ebo)
        GL.glBindVertexArray(0)
        self._rbo = GL.glGenRenderbuffers(2)
        self._fbo = GL.glGenFramebuffers(1)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, self._fbo)
        for rbo, fmt, attach in ((self._rbo[0], GL.GL_RGBA8, GL.GL_COLOR_ATTACHMENT0),
                                 (self._rbo[1], GL.GL_DEPTH_COMPONENT24,
                                  GL.GL_DEPTH_ATTACHMENT)):
            GL.glBindRenderbuffer(GL.GL_RENDERBUFFER, rbo)
            GL.glRenderbufferStorage(GL.GL_RENDERBUFFER, fmt, self.width, self.height)
            GL.glFramebufferRenderbuffer(GL.GL_FRAMEBUFFER, attach, GL.GL_RENDERBUFFER, rbo)
        status = GL.glCheckFramebufferStatus(GL.GL_FRAMEBUFFER)
        GL.glBindFramebuffer(GL.GL_FRAMEBUFFER, 0)
        if status != GL.GL_FRAMEBUFFER_COMPLETE:
            raise RuntimeError(f"colour framebuffer incomplete (status {status:#x})")

    def upload(self, vertices: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> None:
        """Make ``vertices``, unit vertex ``normals`` (V, 3) and ``faces`` the mesh to draw."""
        from .depthpass import _fill

        GL = self._gl
        arrays = (np.ascontiguousarray(vertices, dtype=np.float32),
                  np.ascontiguousarray(normals, dtype=np.float32),
                  np.ascontiguousarray(faces, dtype=np.uint32))
        GL.glBindVertexArray(self._vao)
        for i, (target, buf, data) in enumerate(zip(
                (GL.GL_ARRAY_BUFFER, GL.GL_ARRAY_BUFFER, GL.GL_ELEMENT_ARRAY_BUFFER),
                (self._vbo, self._nbo, self._ebo), arrays, strict=True)):
            self._bytes[i] = _fill(GL, target, buf, data, self._bytes[i])
        GL.glBindVertexArray(0)
        self._count = arrays[2].size

    def draw(self, mvps: np.ndarray, mvs: np.ndarray, tiles) -> None:
        """Draw the mesh once per (MVP, model-view matrix, tile); no face culling."""
        GL = self._gl
        col = np.ascontiguousarray(np.swapaxes(mvps, 1, 2), dtype=np.float32)
        mv = np.ascontiguousarray(np.swapaxes(mvs, 1, 2), dtype=np.float32)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, self._fbo)
        GL.glUseProgram(self._program)
        GL.glBindVertexArray(self._vao)
        GL.glEnable(GL.GL_DEPTH_TEST)
        GL.glDepthMask(GL.GL_TRUE)
        GL.glDepthFunc(GL.GL_LESS)
        GL.glDisable(GL.GL_CULL_FACE)
        GL.glDisable(GL.GL_BLEND)
        GL.glColorMask(GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE, GL.GL_TRUE)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glClearColor(*self.background, 1.0)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        GL.glEnable(GL.GL_SCISSOR_TEST)
        for a, b, (x, y, w, h) in zip(col, mv, tiles, strict=True):
            GL.glViewport(x, y, w, h)
            GL.glScissor(x, y, w, h)
            GL.glUniformMatrix4fv(self._mvp, 1, GL.GL_FALSE, a)
            GL.glUniformMatrix4fv(self._mv, 1, GL.GL_FALSE, b)
            GL.glDrawElements(GL.GL_TRIANGLES, self._count, GL.GL_UNSIGNED_INT, None)
        GL.glDisable(GL.GL_SCISSOR_TEST)
        GL.glBindVertexArray(0)
        GL.glUseProgram(0)
        GL.glBindFramebuffer(GL.GL_DRAW_FRAMEBUFFER, 0)

    def read(self, width: int, height: int) -> np.ndarray:
        """RGB of the bottom-left ``width`` x ``height`` (rows bottom-up), (H, W, 3) uint8."""
        GL = self._gl
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, self._fbo)
        GL.glReadBuffer(GL.GL_COLOR_ATTACHMENT0)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        buf = GL.glReadPixels(0, 0, width, height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
        GL.glBindFramebuffer(GL.GL_READ_FRAMEBUFFER, 0)
        return np.frombuffer(buf, dtype=np.uint8).reshape(height, width, 3)

    def delete(self) -> None:
        """Free the program, buffers and framebuffer (the context must be current)."""
        GL = self._gl
        if self._program is None:
            return
        GL.glDeleteProgram(self._program)
        GL.glDeleteVertexArrays(1, [self._vao])
        GL.glDeleteBuffers(3, [self._vbo, self._nbo, self._ebo])
        GL.glDeleteFramebuffers(1, [self._fbo])
        GL.glDeleteRenderbuffers(2, list(self._rbo))
        self._program = None
