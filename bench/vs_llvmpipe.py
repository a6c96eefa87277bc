#!/usr/bin/env python3
"""phong vs Mesa's llvmpipe on the same scene, the same CPU, the same image.

For each scene file and thread count T, this alternates (A B A B ...) two programs:
  A: `phong bench SCENE --threads T --frames F --json` (loads once, times F frames);
  B: this script's GL worker in a fresh process with LP_NUM_THREADS=T, which draws the
     world that `phong dump-world SCENE` writes (the same triangles, materials, lights and
     camera) with the viewer's GLSL (viewer/phong.vert, viewer/phong.frag) on llvmpipe, timing
     F frames with glFinish the same way (clear, draw, finish; loading excluded).
It prints both medians (of the per-run medians), the ratio, and the PSNR between the two images.

Setup (Debian + pip): bash bench/setup_llvmpipe.sh
Usage:  python3 bench/vs_llvmpipe.py [SCENE.toml ...] [--threads 1,2] [--runs 5] [--frames 10]
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def look_at_rh(eye, target, up):
    f = target - eye
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.identity(4, dtype=np.float64)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[0, 3], m[1, 3], m[2, 3] = -s.dot(eye), -u.dot(eye), f.dot(eye)
    return m


def perspective_rh_gl(fov_y, aspect, near, far):
    t = 1.0 / math.tan(fov_y / 2.0)
    m = np.zeros((4, 4), dtype=np.float64)
    m[0, 0], m[1, 1] = t / aspect, t
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def read_world(path):
    data = Path(path).read_bytes()
    nl = data.index(b"\n")
    head = json.loads(data[:nl])
    nv, nt = head["vertices"], head["triangles"]
    off = nl + 1
    pos = np.frombuffer(data, np.float32, nv * 3, off).reshape(nv, 3)
    off += nv * 12
    nrm = np.frombuffer(data, np.float32, nv * 3, off).reshape(nv, 3)
    off += nv * 12
    idx = np.frombuffer(data, np.uint32, nt * 3, off)
    return head, pos, nrm, idx


def shader_sources():
    """The viewer's shaders, with phong.frag's model region pasted into phong.vert as gl.js does."""
    import re
    vert = (ROOT / "viewer" / "phong.vert")
    frag = (ROOT / "viewer" / "phong.frag")
    if vert.exists() and frag.exists():
        f = frag.read_text()
        model = re.search(r"// #region model\n([\s\S]*?)// #endregion model", f).group(1)
        v = vert.read_text().replace('#include "phong.frag" model', model)
        return v, f, "viewer"
    return FALLBACK_VERT, FALLBACK_FRAG, "bench-fallback"


# Used only when the viewer's shaders are absent: the same model as shading/phong.rs.
FALLBACK_VERT = """#version 330 core
in vec3 a_position; in vec3 a_normal;
uniform mat4 u_clip_from_world;
out vec3 v_p_world; out vec3 v_n_world;
void main() { v_p_world = a_position; v_n_world = a_normal;
  gl_Position = u_clip_from_world * vec4(a_position, 1.0); }
"""
FALLBACK_FRAG = """#version 330 core
const int MAX_LIGHTS = 8;
in vec3 v_p_world; in vec3 v_n_world; out vec4 frag;
uniform vec3 u_eye; uniform vec3 u_ambient; uniform int u_light_count;
uniform int u_light_type[MAX_LIGHTS]; uniform vec3 u_light_pos[MAX_LIGHTS];
uniform vec3 u_light_dir[MAX_LIGHTS]; uniform vec3 u_light_radiance[MAX_LIGHTS];
uniform int u_att_model[MAX_LIGHTS]; uniform vec4 u_att[MAX_LIGHTS];
uniform vec2 u_cone[MAX_LIGHTS];
uniform vec3 u_color; uniform vec3 u_ambient_color; uniform vec3 u_specular_color;
uniform float u_ka; uniform float u_kd; uniform float u_ks; uniform float u_shininess;
float f_att(int i, float d) {
  if (u_att_model[i] == 0) { float x = d / u_att[i].x; return max(1.0 - x * x, 0.0); }
  if (u_att_model[i] == 1) return 1.0 / (d * d);
  if (u_att_model[i] == 2) return 1.0 / (u_att[i].y + u_att[i].z * d + u_att[i].w * d * d);
  return 1.0;
}
void main() {
  vec3 n = normalize(v_n_world); if (!gl_FrontFacing) n = -n;
  vec3 to_eye = normalize(u_eye - v_p_world);
  vec3 color = u_ambient * u_ka * u_ambient_color;
  for (int i = 0; i < u_light_count; i++) {
    vec3 to_light; float att = 1.0;
    if (u_light_type[i] == 1) { to_light = -u_light_dir[i]; }
    else { vec3 o = u_light_pos[i] - v_p_world; float d = length(o); to_light = o / d; att = f_att(i, d);
      if (u_light_type[i] == 2) att *= smoothstep(u_cone[i].y, u_cone[i].x, dot(-to_light, u_light_dir[i])); }
    float n_dot_l = dot(n, to_light);
    if (att <= 0.0 || n_dot_l <= 0.0) continue;
    vec3 r = 2.0 * n_dot_l * n - to_light;
    float spec = u_shininess == 0.0 ? 1.0 : pow(max(dot(r, to_eye), 0.0), u_shininess);
    vec3 energy = u_light_radiance[i] * att;
    color += energy * (u_kd * n_dot_l) * u_color + energy * (u_ks * spec) * u_specular_color;
  }
  frag = vec4(clamp(color, 0.0, 1.0), 1.0);
}
"""


def back_uniform_blocks(ctx, prog):
    """Backs every uniform block of `prog` (the viewer's ShadowMaps) with a zeroed buffer, and
    gives the shadow-map sampler its own texture unit: GL refuses to draw with an active block
    that has no buffer, or with samplers of two types on one unit. These harnesses draw no
    shadows (u_shadows stays false, so neither is read). Returns the buffers, to keep alive."""
    import moderngl
    if "u_shadow_maps" in prog:
        prog["u_shadow_maps"].value = 1
    buffers = []
    for binding, name in enumerate(n for n in prog if isinstance(prog[n], moderngl.UniformBlock)):
        block = prog[name]
        block.binding = binding
        buf = ctx.buffer(reserve=max(block.size, 16))
        buf.bind_to_uniform_block(binding)
        buffers.append(buf)
    return buffers


def set_uniform(prog, name, value):
    if name in prog:
        prog[name].value = value


def gl_worker(world_path, frames, image_out):
    import moderngl
    ctx = moderngl.create_standalone_context(backend="egl")
    renderer = ctx.info["GL_RENDERER"]
    if "llvmpipe" not in renderer:
        sys.exit(f"GL_RENDERER is '{renderer}', not llvmpipe")
    head, pos, nrm, idx = read_world(world_path)
    w, h = head["width"], head["height"]
    vert, frag, _ = shader_sources()
    prog = ctx.program(vertex_shader=vert, fragment_shader=frag)
    blocks = back_uniform_blocks(ctx, prog)  # noqa: F841 (kept alive while drawing)
    cam = head["camera"]
    view = look_at_rh(np.array(cam["position"]), np.array(cam["target"]), np.array(cam["up"]))
    proj = perspective_rh_gl(math.radians(cam["fov_y"]), w / h, cam["near"], cam["far"])
    clip = (proj @ view).astype(np.float32)
    set_uniform(prog, "u_clip_from_world", tuple(clip.T.flatten()))
    set_uniform(prog, "u_world_from_object", tuple(np.identity(4, np.float32).flatten()))
    set_uniform(prog, "u_normal_from_object", tuple(np.identity(3, np.float32).flatten()))
    set_uniform(prog, "u_eye", tuple(cam["position"]))
    set_uniform(prog, "u_ambient", tuple(head["ambient"]))
    set_uniform(prog, "u_specular", 1 if head["specular"] == "blinn" else 0)
    set_uniform(prog, "u_view", 0)
    set_uniform(prog, "u_shading", {"flat": 0, "gouraud": 1, "phong": 2}[head["shading"]])
    set_uniform(prog, "u_srgb", head["encoding"] == "srgb")
    if head["shading"] == "flat":
        sys.exit("the llvmpipe harness draws phong or gouraud scenes (flat needs per-face data)")
    lights = head["lights"]
    set_uniform(prog, "u_light_count", len(lights))
    models = {"window": 0, "inverse_square": 1, "quadratic": 2, "none": 3}
    types = {"point": 0, "directional": 1, "spot": 2}
    pad = lambda xs, n, z: list(xs) + [z] * (n - len(xs))
    # The bench fallback's array uniforms (ignored by the viewer's shaders, which have none).
    set_uniform(prog, "u_light_type", pad([types[l["type"]] for l in lights], 8, 0))
    set_uniform(prog, "u_light_pos", pad([tuple(l.get("position", [0, 0, 0])) for l in lights], 8, (0, 0, 0)))
    set_uniform(prog, "u_light_dir", pad([tuple(l.get("direction", [0, -1, 0])) for l in lights], 8, (0, 0, 0)))
    set_uniform(prog, "u_light_radiance", pad([tuple(l["radiance"]) for l in lights], 8, (0, 0, 0)))
    att = [l.get("attenuation", {"model": "none"}) for l in lights]
    set_uniform(prog, "u_att_model", pad([models[a["model"]] for a in att], 8, 3))
    set_uniform(prog, "u_att", pad([(a.get("radius", 1.0), a.get("constant", 1.0), a.get("linear", 0.0),
                                     a.get("quadratic", 0.0)) for a in att], 8, (1, 1, 0, 0)))
    set_uniform(prog, "u_cone", pad([(l.get("cos_inner", 1.0), l.get("cos_outer", 0.0)) for l in lights], 8, (1, 0)))
    # The viewer's struct uniforms.
    for i, (l, a) in enumerate(zip(lights, att)):
        u = f"u_lights[{i}]."
        set_uniform(prog, u + "kind", types[l["type"]])
        set_uniform(prog, u + "position", tuple(l.get("position", [0, 0, 0])))
        set_uniform(prog, u + "direction", tuple(l.get("direction", [0, -1, 0])))
        set_uniform(prog, u + "cos_inner", float(l.get("cos_inner", 1.0)))
        set_uniform(prog, u + "cos_outer", float(l.get("cos_outer", 0.0)))
        set_uniform(prog, u + "attenuation", models[a["model"]])
        set_uniform(prog, u + "radius", float(a.get("radius", 1.0)))
        set_uniform(prog, u + "constant", float(a.get("constant", 1.0)))
        set_uniform(prog, u + "linear", float(a.get("linear", 0.0)))
        set_uniform(prog, u + "quadratic", float(a.get("quadratic", 0.0)))
        set_uniform(prog, u + "radiance", tuple(l["radiance"]))
    # Positions and normals are already in world space; the flat-only attributes get placeholders.
    vbo = ctx.buffer(np.hstack([pos, nrm]).astype("f4").tobytes())
    ibo = ctx.buffer(idx.astype("u4").tobytes())
    names = [n for n in ("a_position", "a_normal", "a_centroid", "a_face_normal") if n in prog]
    if "a_centroid" in prog:
        layout = [(vbo, "3f 3f", "a_position", "a_normal"), (vbo, "3f 3f", *[n for n in names if n in ("a_centroid", "a_face_normal")])]
    else:
        layout = [(vbo, "3f 3f", "a_position", "a_normal")]
    vao = ctx.vertex_array(prog, layout, ibo)
    fbo = ctx.framebuffer(ctx.renderbuffer((w, h), 4), ctx.depth_renderbuffer((w, h)))
    fbo.use()
    ctx.enable(moderngl.DEPTH_TEST)
    bg = head["background"]

    def draw():
        fbo.clear(bg[0], bg[1], bg[2], 1.0, depth=1.0)
        for obj in head["objects"]:
            m = obj["material"]
            for k in ("color", "ambient_color", "specular_color"):
                set_uniform(prog, "u_" + k, tuple(m[k]))
                set_uniform(prog, "u_material." + k, tuple(m[k]))
            for k in ("ka", "kd", "ks", "shininess"):
                set_uniform(prog, "u_" + k, float(m[k]))
                set_uniform(prog, "u_material." + k, float(m[k]))
            vao.render(moderngl.TRIANGLES, vertices=obj["triangles"] * 3, first=obj["first_triangle"] * 3)
        ctx.finish()

    import time
    draw()
    times = []
    for _ in range(frames):
        ctx.finish()
        t0 = time.perf_counter()
        draw()
        times.append((time.perf_counter() - t0) * 1e3)
    if image_out:
        rgb = np.frombuffer(fbo.read(components=3), np.uint8).reshape(h, w, 3)[::-1]
        np.save(image_out, rgb)
    print(json.dumps({"ms_median": statistics.median(times), "renderer": renderer}))


def read_png_rgb(path):
    from PIL import Image
    return np.asarray(Image.open(path).convert("RGB"))


def psnr(a, b):
    mse = np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)
    return float("inf") if mse == 0 else 10 * math.log10(255.0 ** 2 / mse)


def run_phong(phong, scene, threads, frames):
    out = subprocess.run([phong, "bench", str(scene), "--threads", str(threads), "--frames", str(frames), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["ms_median"]


def run_gl(world, threads, frames, image_out=None):
    env = dict(os.environ, LP_NUM_THREADS=str(threads))
    args = [sys.executable, __file__, "--gl-worker", str(world), "--frames", str(frames)]
    if image_out:
        args += ["--image", str(image_out)]
    out = subprocess.run(args, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--phong", default=str(ROOT / "target" / "release" / "phong"))
    ap.add_argument("--gl-worker")
    ap.add_argument("--image")
    a = ap.parse_args()
    if a.gl_worker:
        return gl_worker(a.gl_worker, a.frames, a.image)
    scenes = [Path(s) for s in a.scenes] or sorted((ROOT / "bench" / "scenes").glob("*.toml"))
    _, _, shaders = shader_sources()
    print(f"shaders: {shaders}; runs: {a.runs} alternating (A = phong, B = llvmpipe), {a.frames} frames each")
    print(f"{'scene':<22} {'T':>2} {'phong ms':>9} {'llvmpipe ms':>12} {'speed-up':>9} {'PSNR dB':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for scene in scenes:
            world = tmp / (scene.stem + ".world")
            subprocess.run([a.phong, "dump-world", str(scene), "-o", str(world)], check=True, capture_output=True)
            ours = tmp / (scene.stem + ".png")
            subprocess.run([a.phong, "render", str(scene), "-o", str(ours)], check=True, capture_output=True)
            theirs = tmp / (scene.stem + ".npy")
            renderer = run_gl(world, 1, 1, theirs)["renderer"]
            quality = psnr(read_png_rgb(ours), np.load(theirs))
            for t in [int(x) for x in a.threads.split(",")]:
                pa, pb = [], []
                for _ in range(a.runs):
                    pa.append(run_phong(a.phong, scene, t, a.frames))
                    pb.append(run_gl(world, t, a.frames)["ms_median"])
                ma, mb = statistics.median(pa), statistics.median(pb)
                print(f"{scene.stem:<22} {t:>2} {ma:>9.2f} {mb:>12.2f} {mb / ma:>8.2f}x {quality:>8.2f}", flush=True)
    print(f"GL_RENDERER: {renderer}")


if __name__ == "__main__":
    main()
