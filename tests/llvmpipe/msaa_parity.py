#!/usr/bin/env python3
"""Multisampling against Mesa's llvmpipe (SPEC §8): phong's N-sample images against what
OpenGL draws of the same world (the triangles `phong dump-world` writes, the viewer's GLSL).

- 4 samples: llvmpipe's own 4x multisampling (GL_SAMPLES = 4), whose sample positions are the
  standard ones reported with y up; so the GL projection is flipped in y (and the front face
  with it), which puts GL's framebuffer rows in phong's image order and its sample positions at
  phong's y-down offsets.
- 8 and 16 samples (llvmpipe stops at 4): the mean of single-sample llvmpipe renders, each with
  the projection shifted so that its pixel centres fall on one of the pattern's samples.

Both are drawn into float framebuffers and resolved in linear values before rounding, as SPEC
§8 resolves. For each scene and sample count N it checks PSNR(phong N, GL N) >= 40 dB and that
phong's N-sample image is clearly closer to GL's N-sample image than to GL's single-sample one
(by 3 dB at least). The default scene always runs; the shared-mesh scenes run when the meshes
are found (PHONG_MESHES, or the folder `phong-testdata` prints). Exit status 1 on a failure.

    python3 tests/llvmpipe/msaa_parity.py [--phong target/release/phong] [--size 480x270]
"""
import argparse
import json
import math
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT / "bench"))
from vs_llvmpipe import back_uniform_blocks, look_at_rh, perspective_rh_gl, psnr, read_png_rgb, read_world, set_scene_uniforms, set_uniform, shader_sources  # noqa: E402

# Offsets from the pixel centre in 1/16 pixel, y down (pipeline/samples.rs).
PATTERNS = {
    4: [(-2, -6), (6, -2), (-6, 2), (2, 6)],
    8: [(1, -3), (-1, 3), (5, 1), (-3, -5), (-5, 5), (-7, -1), (3, 7), (7, -7)],
    16: [(1, 1), (-1, -3), (-3, 2), (4, -1), (-5, -2), (2, 5), (5, 3), (3, -5), (-2, 6), (0, -7),
         (-4, -6), (-6, 4), (-8, 0), (7, -4), (6, 7), (-7, -8)],
}


class GlWorld:
    """A dumped world on llvmpipe, drawn with the viewer's GLSL."""

    def __init__(self, world_path):
        import moderngl
        self.mgl = moderngl
        self.ctx = moderngl.create_standalone_context(backend="egl")
        renderer = self.ctx.info["GL_RENDERER"]
        if "llvmpipe" not in renderer:
            sys.exit(f"GL_RENDERER is '{renderer}', not llvmpipe")
        self.renderer = renderer
        self.head, pos, nrm, idx = read_world(world_path)
        vert, frag, _ = shader_sources()
        self.prog = prog = self.ctx.program(vertex_shader=vert, fragment_shader=frag)
        self.blocks = back_uniform_blocks(self.ctx, prog)
        head = self.head
        if head["shading"] == "flat":
            sys.exit("the harness draws phong or gouraud scenes (flat needs per-face data)")
        cam = head["camera"]
        # Linear values into the framebuffer: the resolve averages them, then they are encoded.
        set_scene_uniforms(prog, head, srgb=False)
        vbo = self.ctx.buffer(np.hstack([pos, nrm]).astype("f4").tobytes())
        ibo = self.ctx.buffer(idx.astype("u4").tobytes())
        self.vao = self.ctx.vertex_array(prog, [(vbo, "3f 3f", "a_position", "a_normal")], ibo)
        w, h = head["width"], head["height"]
        view = look_at_rh(np.array(cam["position"]), np.array(cam["target"]), np.array(cam["up"]))
        proj = perspective_rh_gl(math.radians(cam["fov_y"]), w / h, cam["near"], cam["far"])
        self.clip = proj @ view
        self.resolved = self.ctx.framebuffer(self.ctx.renderbuffer((w, h), 4, dtype="f4"))

    def draw(self, samples, offset_px=(0.0, 0.0)):
        """The image (linear RGB floats, row 0 at the top) drawn with `samples` GL samples and
        the pixel centres moved by `offset_px` (x right, y down)."""
        mgl, ctx, head = self.mgl, self.ctx, self.head
        w, h = head["width"], head["height"]
        # Moving the centres by (ox, oy) is moving the geometry by (−ox, −oy) pixels: in NDC
        # (y up) x − 2·ox/w and y + 2·oy/h; then y is flipped for GL's bottom-up rows.
        ox, oy = offset_px
        shift = np.identity(4)
        shift[0, 3], shift[1, 3] = -2.0 * ox / w, 2.0 * oy / h
        flip = np.diag([1.0, -1.0, 1.0, 1.0])
        clip = (flip @ shift @ self.clip).astype(np.float32)
        set_uniform(self.prog, "u_clip_from_world", tuple(clip.T.flatten()))
        # One sample is a plain renderbuffer (a multisampled one of 1 sample may get more).
        count = 0 if samples == 1 else samples
        color = ctx.renderbuffer((w, h), 4, samples=count, dtype="f4")
        depth = ctx.depth_renderbuffer((w, h), samples=count)
        fbo = ctx.framebuffer(color, depth)
        fbo.use()
        ctx.enable(mgl.DEPTH_TEST)
        ctx.front_face = "cw"  # the flip reverses every triangle's winding
        bg = head["background"]
        fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        for obj in head["objects"]:
            m = obj["material"]
            for k in ("color", "ambient_color", "specular_color"):
                set_uniform(self.prog, "u_material." + k, tuple(m[k]))
            for k in ("ka", "kd", "ks", "shininess"):
                set_uniform(self.prog, "u_material." + k, float(m[k]))
            self.vao.render(mgl.TRIANGLES, vertices=obj["triangles"] * 3, first=obj["first_triangle"] * 3)
        ctx.copy_framebuffer(self.resolved, fbo)
        data = np.frombuffer(self.resolved.read(components=3, dtype="f4"), np.float32)
        for x in (fbo, color, depth):
            x.release()
        return data.reshape(h, w, 3)


def encode(linear, encoding):
    v = np.clip(linear, 0.0, 1.0)
    if encoding == "srgb":
        v = np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)
    return np.round(v * 255.0).astype(np.uint8)


def check_scene(phong, scene_args, name, tmp, size):
    """Renders `scene_args` both ways at every sample count; returns the failures."""
    world = tmp / f"{name}.world"
    # Multisampling is compared, not shadows (the GL harness draws none): shadows off.
    base = scene_args + ["--width", str(size[0]), "--height", str(size[1]), "--shading", "phong",
                         "--shadows", "none"]
    subprocess.run([phong, "dump-world", *base, "-o", str(world)], check=True, capture_output=True)
    gl = GlWorld(world)
    enc = gl.head["encoding"]
    gl_one = encode(gl.draw(1), enc)
    failures = []
    for n in (4, 8, 16):
        ours_png = tmp / f"{name}-{n}.png"
        subprocess.run([phong, "render", *base, "--samples", str(n), "-o", str(ours_png)], check=True,
                       capture_output=True)
        ours = read_png_rgb(ours_png)
        if n == 4:
            theirs = encode(gl.draw(4), enc)
            how = "GL_SAMPLES = 4"
        else:
            mean = sum(gl.draw(1, (dx / 16.0, dy / 16.0)) for dx, dy in PATTERNS[n]) / n
            theirs = encode(mean, enc)
            how = f"mean of {n} offset single-sample renders"
        close, single = psnr(ours, theirs), psnr(ours, gl_one)
        ok = close >= 40.0 and close >= single + 3.0
        print(f"| {name} | {n} | {how} | {close:.2f} | {single:.2f} | {'ok' if ok else 'FAIL'} |", flush=True)
        if not ok:
            failures.append(f"{name} x{n}: PSNR {close:.2f} dB against GL's {n} samples, {single:.2f} "
                            "against its single sample")
    return failures, gl.renderer


# How bench/scenes/*.toml name the shared meshes folder (relative to the scene file: a
# checkout beside it).
SHARED_FROM_BENCH = "../../../shared/meshes/"


def bench_scene_with_meshes(stem, meshes, tmp):
    """bench/scenes/STEM.toml written into `tmp` with its shared meshes taken from `meshes`
    (the folder the one helper found, which need not be beside the checkout)."""
    text = (ROOT / "bench" / "scenes" / f"{stem}.toml").read_text()
    out = tmp / f"{stem}.toml"
    out.write_text(text.replace(f'"{SHARED_FROM_BENCH}', f'"{meshes.resolve().as_posix()}/'))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--phong", default=str(ROOT / "target" / "release" / "phong"))
    ap.add_argument("--size", default="480x270")
    ap.add_argument("--meshes", help="the shared meshes folder (default: none, only the default scene)")
    a = ap.parse_args()
    size = tuple(int(v) for v in a.size.split("x"))
    print("| scene | samples | llvmpipe image | PSNR vs it | PSNR vs GL 1 sample | |")
    print("|---|---:|---|---:|---:|---|")
    failures, renderer = [], ""
    with tempfile.TemporaryDirectory() as tmp:
        scenes = [("default", [])]
        if a.meshes:
            for stem in ("bunny_framed", "teapot", "bunny_close"):
                scene = bench_scene_with_meshes(stem, Path(a.meshes), Path(tmp))
                scenes.append((stem, [str(scene)]))
        for name, args in scenes:
            f, renderer = check_scene(a.phong, args, name, Path(tmp), size)
            failures += f
    print(f"GL_RENDERER: {renderer}")
    for f in failures:
        print(f"FAIL: {f}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
