"""Shadow maps drawn on llvmpipe the way viewer/shadow.js draws them: one DEPTH_COMPONENT32F
2D-array texture (a layer per map), each layer cleared to 1 and drawn by a depth-only pass of
every triangle (no culling, GL_LESS) through FLIP_Y · clip_from_world, so that texel (x, y) is
the CPU map's texel (x, y) with row 0 at the top.

moderngl has no depth texture arrays nor framebuffers on one layer, so the texture and the
per-layer framebuffers are made with the few GL calls below (through EGL's proc addresses, the
context moderngl made being current); moderngl then draws into them (detect_framebuffer).
"""
import ctypes
import ctypes.util

import numpy as np

GL_TEXTURE_2D_ARRAY = 0x8C1A
GL_DEPTH_COMPONENT32F = 0x8CAC
GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER = 0x2801, 0x2800
GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T = 0x2802, 0x2803
GL_NEAREST, GL_CLAMP_TO_EDGE = 0x2600, 0x812F
GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_NONE = 0x8D40, 0x8D00, 0
GL_TEXTURE0 = 0x84C0

DEPTH_VERT = """#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_clip_from_world;
void main() { gl_Position = u_clip_from_world * vec4(a_position, 1.0); }
"""
DEPTH_FRAG = """#version 330 core
void main() {}
"""
FLIP_Y = np.diag([1.0, -1.0, 1.0, 1.0])


def gl_functions():
    """The GL entry points this module calls, looked up through eglGetProcAddress."""
    egl = ctypes.CDLL(ctypes.util.find_library("EGL"))
    egl.eglGetProcAddress.restype = ctypes.c_void_p
    egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    u, i, p = ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_uint)
    signatures = {
        "glGenTextures": (i, p), "glBindTexture": (u, u), "glActiveTexture": (u,),
        "glTexStorage3D": (u, i, u, i, i, i), "glTexParameteri": (u, u, i),
        "glGenFramebuffers": (i, p), "glBindFramebuffer": (u, u),
        "glFramebufferTextureLayer": (u, u, u, i, i), "glDrawBuffer": (u,), "glReadBuffer": (u,),
    }
    fns = {}
    for name, args in signatures.items():
        address = egl.eglGetProcAddress(name.encode())
        if not address:
            raise RuntimeError(f"no GL entry point {name}")
        fns[name] = ctypes.CFUNCTYPE(None, *args)(address)
    return fns


class DepthMaps:
    """`layers` square depth maps of `size` texels, and the program and vertex array that draw
    the world's triangles into them."""

    def __init__(self, ctx, size, layers, vbo, ibo, stride_floats):
        self.ctx, self.size, self.layers = ctx, size, layers
        gl = self.gl = gl_functions()
        name = ctypes.c_uint()
        gl["glGenTextures"](1, ctypes.byref(name))
        self.texture = name.value
        gl["glBindTexture"](GL_TEXTURE_2D_ARRAY, self.texture)
        gl["glTexStorage3D"](GL_TEXTURE_2D_ARRAY, 1, GL_DEPTH_COMPONENT32F, size, size, layers)
        for pname in (GL_TEXTURE_MIN_FILTER, GL_TEXTURE_MAG_FILTER):
            gl["glTexParameteri"](GL_TEXTURE_2D_ARRAY, pname, GL_NEAREST)
        for pname in (GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T):
            gl["glTexParameteri"](GL_TEXTURE_2D_ARRAY, pname, GL_CLAMP_TO_EDGE)
        gl["glBindTexture"](GL_TEXTURE_2D_ARRAY, 0)
        self.framebuffers = [self._layer_framebuffer(layer) for layer in range(layers)]
        self.prog = ctx.program(vertex_shader=DEPTH_VERT, fragment_shader=DEPTH_FRAG)
        fmt = "3f" + (f" {4 * (stride_floats - 3)}x" if stride_floats > 3 else "")
        self.vao = ctx.vertex_array(self.prog, [(vbo, fmt, "a_position")], ibo)

    def _layer_framebuffer(self, layer):
        """A moderngl framebuffer whose only attachment is layer `layer`'s depth."""
        gl = self.gl
        name = ctypes.c_uint()
        gl["glGenFramebuffers"](1, ctypes.byref(name))
        gl["glBindFramebuffer"](GL_FRAMEBUFFER, name.value)
        gl["glFramebufferTextureLayer"](GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, self.texture, 0, layer)
        gl["glDrawBuffer"](GL_NONE)
        gl["glReadBuffer"](GL_NONE)
        fbo = self.ctx.detect_framebuffer(name.value)
        gl["glBindFramebuffer"](GL_FRAMEBUFFER, 0)
        return fbo

    def draw(self, matrices, vertex_count):
        """Draws layer k through matrices[k] (world → the map's clip space), every triangle."""
        import moderngl
        ctx = self.ctx
        ctx.disable(moderngl.CULL_FACE)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        for fbo, m in zip(self.framebuffers, matrices):
            fbo.use()
            ctx.viewport = (0, 0, self.size, self.size)
            fbo.clear(depth=1.0)
            self.prog["u_clip_from_world"].write((FLIP_Y @ m).astype("f4").T.tobytes())
            self.vao.render(moderngl.TRIANGLES, vertices=vertex_count)

    def bind(self, unit):
        """Binds the maps to texture unit `unit` (for a sampler2DArray)."""
        self.gl["glActiveTexture"](GL_TEXTURE0 + unit)
        self.gl["glBindTexture"](GL_TEXTURE_2D_ARRAY, self.texture)
        self.gl["glActiveTexture"](GL_TEXTURE0)
