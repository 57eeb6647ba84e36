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

import numpy as np

from .glpass import MeshPass

__all__ = ["ColorPass", "Light"]


class Light(tuple):
    """A directional light riding on the camera.

    It shines from ``towards`` (camera space: x right, y up, z towards the viewer) onto
    the shape with ``color`` x ``intensity``.
    """

    def __new__(cls, towards, color, intensity):  # noqa: D102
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
    """Return the fragment shader for one material and light set (constants baked in)."""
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


class ColorPass(MeshPass):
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
        # OpenGL is imported after gielis.render chose the platform (PyOpenGL reads it once)
        from OpenGL import GL

        super().__init__(width, height, _VERTEX,
                         fragment_source(base, ambient, roughness, lights), attributes=2,
                         renderbuffers=[(GL.GL_RGBA8, GL.GL_COLOR_ATTACHMENT0),
                                        (GL.GL_DEPTH_COMPONENT24, GL.GL_DEPTH_ATTACHMENT)])
        self.background = tuple(float(c) for c in background)
        self._mvp, self._mv = self.uniform("MVP"), self.uniform("MV")

    def upload(self, vertices: np.ndarray, normals: np.ndarray, faces: np.ndarray) -> None:
        """Make ``vertices``, unit vertex ``normals`` (V, 3) and ``faces`` the mesh to draw."""
        super().upload(vertices, normals, faces=faces)

    def draw(self, mvps: np.ndarray, mvs: np.ndarray, tiles) -> None:
        """Draw the mesh once per (MVP, model-view matrix, tile); no face culling."""
        GL = self._gl
        col = np.ascontiguousarray(np.swapaxes(mvps, 1, 2), dtype=np.float32)
        mv = np.ascontiguousarray(np.swapaxes(mvs, 1, 2), dtype=np.float32)
        self._begin()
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
            self._draw_mesh()
        self._end()

    def read(self, width: int, height: int) -> np.ndarray:
        """RGB of the bottom-left ``width`` x ``height`` (rows bottom-up), (H, W, 3) uint8."""
        GL = self._gl  # a framebuffer object reads its first colour attachment by default
        buf = self._read(width, height, GL.GL_RGB, GL.GL_UNSIGNED_BYTE)
        return np.frombuffer(buf, dtype=np.uint8).reshape(height, width, 3)
