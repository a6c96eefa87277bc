#!/usr/bin/env python3
"""phong vs Mesa's llvmpipe on the same scene, the same CPU, the same image.

For each scene file and thread count T, this alternates (A B C A B C ...) three programs:
  A: `phong bench SCENE --threads T --frames F --json` (loads once, times F frames after one
     untimed warm-up frame);
  B: this script's GL worker in a fresh process with LP_NUM_THREADS=T, drawing the world that
     `phong dump-world SCENE` writes (the same triangles, materials, lights and camera) with the
     GLSL a GL programmer writes for that scene (bench/llvmpipe_glsl.py: light count, types,
     attenuation models, lobe, shading mode and encoding as compile-time constants) — the MAIN
     column;
  C: the same worker with the viewer's general GLSL (viewer/phong.vert, viewer/phong.frag: a
     loop over up to 8 lights branching on uniforms) — the second column.
B and C time F frames the way A does: one untimed warm-up frame, then per frame glFinish, clock,
(shadow depth passes,) clear, draw, (multisample resolve blit,) glFinish, clock.
It prints the medians (of the per-run medians), phong's speed-up over each, and the PSNR of
phong's image (`phong render`) against each GL image.

The new features of the scene file are drawn the same way on both sides:
  - `samples = 4`: a 4-sample RGBA8 framebuffer resolved by glBlitFramebuffer, the projection
    flipped in y (SPEC §8: GL reports the standard sample positions y up);
  - `shadows = "map"`: each casting light's depth maps (bench/llvmpipe_shadow.py, a port of
    projection.rs) drawn every frame by depth-only passes into a DEPTH_COMPONENT32F array
    (bench/llvmpipe_depth.py), looked up with lookup.rs's bias and filter.
Textures are not drawn (`phong dump-world` carries no texture coordinates).

Setup (Debian + pip): bash bench/setup_llvmpipe.sh (or the venv target/llvmpipe-venv)
Usage:  python3 bench/vs_llvmpipe.py [SCENE.toml ...] [--threads 1,2] [--runs 5] [--frames 10]
                                     [--phong BIN] [--viewer DIR] [--save-glsl DIR]
        (default scenes: bench/scenes/*.toml, then features/*.toml and check/*.toml there;
        all of them with --threads 1 --runs 4 --frames 3 take 6-10 minutes on the project's
        2-core machine, most of it in the second column)
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))
SHADERS = ("specialised", "general")
VIEWER_DIR = ROOT / "viewer"  # where the general column's GLSL is read (--viewer)


def look_at_rh(eye, target, up):
    """view_from_world of a camera at `eye` looking at `target` (glam's Mat4::look_at_rh)."""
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
    """OpenGL's perspective projection (glam's Mat4::perspective_rh_gl), fov_y in radians."""
    t = 1.0 / math.tan(fov_y / 2.0)
    m = np.zeros((4, 4), dtype=np.float64)
    m[0, 0], m[1, 1] = t / aspect, t
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def read_world(path):
    """`phong dump-world`'s file: (header dict, positions (V, 3), normals (V, 3), indices (3T,))."""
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


def shader_sources(viewer_dir=None):
    """The viewer's shaders (vertex, fragment, "viewer") from `viewer_dir` (default: this
    checkout's viewer/), with phong.frag's model region pasted into phong.vert as gl.js does."""
    import re
    viewer = Path(viewer_dir) if viewer_dir else ROOT / "viewer"
    f = (viewer / "phong.frag").read_text()
    model = re.search(r"// #region model\n([\s\S]*?)// #endregion model", f).group(1)
    v = (viewer / "phong.vert").read_text().replace('#include "phong.frag" model', model)
    return v, f, "viewer"


def back_uniform_blocks(ctx, prog):
    """Backs every uniform block of `prog` (the viewer's ShadowMaps) with a zeroed buffer, and
    gives the shadow-map sampler its own texture unit (1): GL refuses to draw with an active
    block that has no buffer, or with samplers of two types on one unit. Unless the caller
    writes the maps' matrices into the buffer and sets u_shadows, no shadow is read. Returns
    {block name: buffer}, to keep alive (and to fill)."""
    import moderngl
    if "u_shadow_maps" in prog:
        prog["u_shadow_maps"].value = 1
    buffers = {}
    for binding, name in enumerate(n for n in prog if isinstance(prog[n], moderngl.UniformBlock)):
        block = prog[name]
        block.binding = binding
        buf = ctx.buffer(reserve=max(block.size, 16))
        buf.bind_to_uniform_block(binding)
        buffers[name] = buf
    return buffers


def set_uniform(prog, name, value):
    """Sets `name` when the program has it (the compiler drops what the shader never reads)."""
    if name in prog:
        prog[name].value = value


def set_array(prog, name, values):
    """Sets the leading elements of array uniform `name` that the program keeps (the compiler
    may shorten an array to its last element read)."""
    if name in prog:
        u = prog[name]
        n = max(u.array_length, 1)
        prog[name].value = values[:n] if u.array_length > 1 else values[0]


def scene_shadow_settings(scene_path):
    """The scene file's shadow settings, with SPEC §7's defaults: {"mode", "size", "filter",
    "casts": per light whether it casts shadows}."""
    t = tomllib.loads(Path(scene_path).read_text())
    r = t.get("render", {})
    return {"mode": r.get("shadows", "none"), "size": int(r.get("shadow_map_size", 2048)),
            "filter": r.get("shadow_filter", "pcf"),
            "casts": [bool(light.get("shadows", True)) for light in t.get("lights", [])]}


def shadow_plan(head, positions, settings):
    """None where the world draws no shadow maps; else {"size", "filter", "layers", "lights":
    per light None or {"kind", "layer" (its first map), "texel", "maps": [clip_from_world]}},
    the maps fitted to the bounds of every world position as shadow/mod.rs fits them."""
    from llvmpipe_shadow import light_maps
    if settings["mode"] == "none":
        return None
    if settings["mode"] != "map":
        raise SystemExit(f"shadows = {settings['mode']!r}: the llvmpipe harness draws shadow maps only")
    lights = head["lights"]
    casts = settings["casts"] + [True] * (len(lights) - len(settings["casts"]))
    if not any(casts[:len(lights)]):
        return None
    lo, hi = positions.min(0).astype(np.float64), positions.max(0).astype(np.float64)
    entries, layer = [], 0
    for light, cast in zip(lights, casts):
        if not cast:
            entries.append(None)
            continue
        m = light_maps(light, lo, hi, settings["size"])
        entries.append(dict(m, layer=layer))
        layer += len(m["maps"])
    return {"size": settings["size"], "filter": settings["filter"], "layers": layer, "lights": entries}


def clear_color(head):
    """The background as written to the framebuffer: sRGB-encoded where the scene's output is
    (SPEC §4: the background is encoded like every pixel)."""
    bg = [float(c) for c in head["background"]]
    if head["encoding"] != "srgb":
        return bg
    return [12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055 for c in bg]


def face_normals(pos, idx):
    """Each triangle's unit geometric normal (world space)."""
    t = pos[idx.reshape(-1, 3)].astype(np.float64)
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return (n / np.where(length > 0, length, 1.0)).astype(np.float32)


def camera_clip(head, flip_y):
    """clip_from_world of the dumped camera, flipped in y for multisampling (SPEC §8)."""
    cam, w, h = head["camera"], head["width"], head["height"]
    view = look_at_rh(np.array(cam["position"]), np.array(cam["target"]), np.array(cam["up"]))
    proj = perspective_rh_gl(math.radians(cam["fov_y"]), w / h, cam["near"], cam["far"])
    flip = np.diag([1.0, -1.0, 1.0, 1.0]) if flip_y else np.identity(4)
    return flip @ proj @ view


def write_matrix(prog, name, m):
    """Sets the mat4 uniform `name` (numpy row-major, column vectors) if the program has it."""
    if name in prog:
        prog[name].write(np.asarray(m, np.float32).T.tobytes())


def specialised_program(ctx, head, plan):
    """The scene's specialised program with its light uniforms and its map uniforms set."""
    import llvmpipe_glsl
    vert, frag = llvmpipe_glsl.sources(head, plan)
    prog = ctx.program(vertex_shader=vert, fragment_shader=frag)
    set_uniform(prog, "u_eye", tuple(head["camera"]["position"]))
    for name, values in llvmpipe_glsl.light_uniforms(head["lights"]).items():
        set_array(prog, name, values)
    if plan is not None:
        set_uniform(prog, "u_shadow_maps", 1)
        set_array(prog, "u_shadow_texel", [e["texel"] if e else 0.0 for e in plan["lights"]])
        mats = [m for e in plan["lights"] if e for m in e["maps"]]
        if "u_map_clip_from_world" in prog:
            prog["u_map_clip_from_world"].write(b"".join(np.asarray(m, np.float32).T.tobytes() for m in mats))
    return prog, lambda m: llvmpipe_glsl.material_uniforms(m, head["ambient"])


def set_scene_uniforms(prog, head, srgb):
    """Sets the viewer GLSL's uniforms that the dumped world `head` (phong dump-world's header)
    fixes: identity object transforms (the world is dumped in world space), the eye, the
    ambient light, the specular model, the final image, the shading mode, the encoding (`srgb`:
    encoded in the shader; False: linear values, encoded after a resolve), an exposure of 1 (term
    images as the CPU writes them) and every light. Both llvmpipe harnesses (this benchmark and
    tests/llvmpipe/msaa_parity.py) draw with it, so a uniform the viewer adds is set in one place."""
    set_uniform(prog, "u_world_from_object", tuple(np.identity(4, np.float32).flatten()))
    set_uniform(prog, "u_normal_from_object", tuple(np.identity(3, np.float32).flatten()))
    set_uniform(prog, "u_eye", tuple(head["camera"]["position"]))
    set_uniform(prog, "u_ambient", tuple(head["ambient"]))
    set_uniform(prog, "u_specular", 1 if head["specular"] == "blinn" else 0)
    set_uniform(prog, "u_view", 0)
    set_uniform(prog, "u_shading", {"gouraud": 1, "phong": 2}[head["shading"]])
    set_uniform(prog, "u_srgb", srgb)
    set_uniform(prog, "u_exposure", 1.0)
    lights = head["lights"]
    set_uniform(prog, "u_light_count", len(lights))
    models = {"window": 0, "inverse_square": 1, "quadratic": 2, "none": 3}
    types = {"point": 0, "directional": 1, "spot": 2}
    for i, light in enumerate(lights):
        a = light.get("attenuation", {"model": "none"})
        u = f"u_lights[{i}]."
        set_uniform(prog, u + "kind", types[light["type"]])
        set_uniform(prog, u + "position", tuple(light.get("position", [0, 0, 0])))
        set_uniform(prog, u + "direction", tuple(light.get("direction", [0, -1, 0])))
        set_uniform(prog, u + "cos_inner", float(light.get("cos_inner", 1.0)))
        set_uniform(prog, u + "cos_outer", float(light.get("cos_outer", 0.0)))
        set_uniform(prog, u + "attenuation", models[a["model"]])
        set_uniform(prog, u + "radius", float(a.get("radius", 1.0)))
        set_uniform(prog, u + "constant", float(a.get("constant", 1.0)))
        set_uniform(prog, u + "linear", float(a.get("linear", 0.0)))
        set_uniform(prog, u + "quadratic", float(a.get("quadratic", 0.0)))
        set_uniform(prog, u + "radiance", tuple(light["radiance"]))


def general_program(ctx, head, plan, viewer_dir):
    """The viewer's program (from `viewer_dir`) with the scene's lights and (with a plan) its
    shadow uniforms set, the maps' matrices in its ShadowMaps block; returns it, the material
    setter, the blocks."""
    vert, frag, _ = shader_sources(viewer_dir)
    prog = ctx.program(vertex_shader=vert, fragment_shader=frag)
    blocks = back_uniform_blocks(ctx, prog)
    set_scene_uniforms(prog, head, srgb=head["encoding"] == "srgb")
    if plan is not None:
        set_uniform(prog, "u_shadows", True)
        set_uniform(prog, "u_shadow_size", plan["size"])
        set_uniform(prog, "u_shadow_filter", {"hard": 0, "pcf": 1}[plan["filter"]])
        pad = [None] * (8 - len(plan["lights"]))  # the viewer's MAX_LIGHTS
        entries = plan["lights"] + pad
        set_array(prog, "u_shadow_layer", [e["layer"] if e else -1 for e in entries])
        set_array(prog, "u_shadow_cube", [bool(e and e["kind"] == "cube") for e in entries])
        set_array(prog, "u_shadow_texel", [float(e["texel"]) if e else 0.0 for e in entries])
        mats = [m for e in plan["lights"] if e for m in e["maps"]]
        blocks["ShadowMaps"].write(b"".join(np.asarray(m, np.float32).T.tobytes() for m in mats))

    def material(m):
        return {"u_material." + k: (tuple(m[k]) if isinstance(m[k], list) else float(m[k]))
                for k in ("color", "ambient_color", "specular_color", "ka", "kd", "ks", "shininess")}
    return prog, material, blocks


def vertex_layout(pos, nrm, idx, per_corner):
    """(vertex data (N, floats), index data or None, floats per vertex, attribute names in
    order): positions and normals, indexed; or, `per_corner` (the viewer's GLSL with shadows, as
    gl.js draws it), every triangle's three corners with its geometric face normal added."""
    if per_corner:
        corners = idx.astype(np.int64)
        face = np.repeat(face_normals(pos, idx), 3, axis=0)
        data = np.hstack([pos[corners], nrm[corners], face]).astype("f4")
        return data, None, 9, ["a_position", "a_normal", "a_face_normal"]
    return np.hstack([pos, nrm]).astype("f4"), idx.astype("u4"), 6, ["a_position", "a_normal"]


class GlFrame:
    """One dumped world on llvmpipe, drawn with the `shader` ("specialised" or "general") into a
    framebuffer of the scene's size and sample count, its shadow maps redrawn every frame."""

    def __init__(self, world_path, scene_path, shader, viewer_dir=None):
        import moderngl
        self.mgl = moderngl
        self.ctx = ctx = moderngl.create_standalone_context(backend="egl")
        self.renderer = ctx.info["GL_RENDERER"]
        if "llvmpipe" not in self.renderer:
            sys.exit(f"GL_RENDERER is '{self.renderer}', not llvmpipe")
        head, pos, nrm, idx = read_world(world_path)
        if head["shading"] == "flat":
            sys.exit("the llvmpipe harness draws phong or gouraud scenes (flat needs per-face data)")
        self.head = head
        self.plan = shadow_plan(head, pos, scene_shadow_settings(scene_path))
        if shader == "specialised":
            self.prog, self.material = specialised_program(ctx, head, self.plan)
        else:
            self.prog, self.material, self.blocks = general_program(ctx, head, self.plan, viewer_dir)
        per_corner = shader == "general" and self.plan is not None
        data, index, stride, names = vertex_layout(pos, nrm, idx, per_corner)
        self.vbo = ctx.buffer(data.tobytes())
        self.ibo = ctx.buffer(index.tobytes()) if index is not None else None
        fmt = " ".join("3f" if n in self.prog else "12x" for n in names)
        used = [n for n in names if n in self.prog]
        self.vao = ctx.vertex_array(self.prog, [(self.vbo, fmt, *used)], self.ibo)
        self.samples = int(head.get("samples", 1))
        write_matrix(self.prog, "u_clip_from_world", camera_clip(head, self.samples > 1))
        self.maps = None
        if self.plan is not None:
            from llvmpipe_depth import DepthMaps
            self.maps = DepthMaps(ctx, self.plan["size"], self.plan["layers"], self.vbo, self.ibo, stride)
            self.map_matrices = [m for e in self.plan["lights"] if e for m in e["maps"]]
            self.maps.bind(1)
        w, h = head["width"], head["height"]
        count = self.samples if self.samples > 1 else 0
        self.fbo = ctx.framebuffer(ctx.renderbuffer((w, h), 4, samples=count),
                                   ctx.depth_renderbuffer((w, h), samples=count))
        self.resolved = ctx.framebuffer(ctx.renderbuffer((w, h), 4)) if self.samples > 1 else self.fbo

    def draw(self):
        """One frame: the depth maps, the camera pass, the resolve; returns after glFinish."""
        mgl, ctx, head = self.mgl, self.ctx, self.head
        if self.maps is not None:
            self.maps.draw(self.map_matrices, head["triangles"] * 3)
        self.fbo.use()
        ctx.enable(mgl.DEPTH_TEST)
        ctx.depth_func = "<"
        ctx.front_face = "cw" if self.samples > 1 else "ccw"  # the y flip reverses the winding
        self.fbo.clear(*clear_color(head), 1.0, depth=1.0)
        for obj in head["objects"]:
            for name, value in self.material(obj["material"]).items():
                set_uniform(self.prog, name, value)
            self.vao.render(mgl.TRIANGLES, vertices=obj["triangles"] * 3, first=obj["first_triangle"] * 3)
        if self.samples > 1:
            ctx.copy_framebuffer(self.resolved, self.fbo)
        ctx.finish()

    def image(self):
        """The last frame as (H, W, 3) uint8, row 0 at the top."""
        w, h = self.head["width"], self.head["height"]
        rgb = np.frombuffer(self.resolved.read(components=3), np.uint8).reshape(h, w, 3)
        return rgb if self.samples > 1 else rgb[::-1]


def time_frames(draw, frames):
    """The median ms of `frames` calls of `draw` after one untimed call (phong bench's way)."""
    draw()
    times = []
    for _ in range(frames):
        t0 = time.perf_counter()
        draw()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def gl_worker(world_path, scene_path, shader, frames, image_out, source_out, viewer_dir):
    """Prints {"ms_median", "renderer"} for `frames` frames of the world; saves the image (.npy)
    and the GLSL (fragment shader) where asked."""
    frame = GlFrame(world_path, scene_path, shader, viewer_dir)
    frame.ctx.finish()
    ms = time_frames(frame.draw, frames)
    if image_out:
        np.save(image_out, frame.image())
    if source_out:
        import llvmpipe_glsl
        Path(source_out).write_text("\n".join(llvmpipe_glsl.sources(frame.head, frame.plan)))
    print(json.dumps({"ms_median": ms, "renderer": frame.renderer}))


def read_png_rgb(path):
    """A PNG as (H, W, 3) uint8."""
    from PIL import Image
    return np.asarray(Image.open(path).convert("RGB"))


def psnr(a, b):
    """PSNR in dB of two uint8 images (inf where equal)."""
    mse = np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)
    return float("inf") if mse == 0 else 10 * math.log10(255.0 ** 2 / mse)


def run_phong(phong, scene, threads, frames):
    """phong bench's JSON report (ms_median: the median ms per frame; stages_ms_median; counts)."""
    out = subprocess.run([phong, "bench", str(scene), "--threads", str(threads), "--frames", str(frames), "--json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def run_gl(world, scene, shader, threads, frames, image_out=None, source_out=None):
    """The GL worker's result ({"ms_median", "renderer"}) in a fresh process with LP_NUM_THREADS
    (the viewer's GLSL read from VIEWER_DIR)."""
    env = dict(os.environ, LP_NUM_THREADS=str(threads))
    args = [sys.executable, __file__, "--gl-worker", str(world), "--scene-file", str(scene),
            "--shader", shader, "--frames", str(frames), "--viewer", str(VIEWER_DIR)]
    if image_out:
        args += ["--image", str(image_out)]
    if source_out:
        args += ["--glsl", str(source_out)]
    out = subprocess.run(args, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def default_scenes():
    """bench/scenes/*.toml (the bench scenes), then bench/scenes/features/*.toml (the new
    features: multisampling, shadow maps), then bench/scenes/check/*.toml (scenes not tuned for)."""
    base = ROOT / "bench" / "scenes"
    return [s for group in (base, base / "features", base / "check") for s in sorted(group.glob("*.toml"))]


def scene_label(scene):
    """The scene's name in the table: its stem, with its folder under bench/scenes if any."""
    try:
        rel = scene.resolve().relative_to(ROOT / "bench" / "scenes")
        return str(rel.with_suffix(""))
    except ValueError:
        return scene.stem


def image_checks(phong, scene, world, tmp, glsl_dir):
    """PSNR of phong's image against each GL shader's image: {shader: dB}, and the renderer."""
    ours = tmp / (scene.stem + ".png")
    subprocess.run([phong, "render", str(scene), "-o", str(ours)], check=True, capture_output=True)
    mine = read_png_rgb(ours)
    quality, renderer = {}, ""
    for shader in SHADERS:
        theirs = tmp / f"{scene.stem}-{shader}.npy"
        source = glsl_dir / f"{scene.stem}.glsl" if glsl_dir and shader == "specialised" else None
        renderer = run_gl(world, scene, shader, 1, 1, theirs, source)["renderer"]
        quality[shader] = psnr(mine, np.load(theirs))
    return quality, renderer


def time_alternately(phong, scene, world, threads, runs, frames):
    """Medians over `runs` rounds of phong, specialised GL and general GL run one after another
    (A B C A B C ...): ({"phong" | shader: ms}, phong's report of the run whose frame time is
    the median, the lower of the two middle ones for an even count, for its stages)."""
    samples, reports = {"phong": [], **{s: [] for s in SHADERS}}, []
    for _ in range(runs):
        reports.append(run_phong(phong, scene, threads, frames))
        samples["phong"].append(reports[-1]["ms_median"])
        for shader in SHADERS:
            samples[shader].append(run_gl(world, scene, shader, threads, frames)["ms_median"])
    middle = sorted(reports, key=lambda r: r["ms_median"])[(len(reports) - 1) // 2]
    return {k: statistics.median(v) for k, v in samples.items()}, middle


def stage_row(label, report):
    """A markdown row of phong's stages: ms, and ns a triangle (vertex, setup + binning), a
    rasterised fragment (raster) and a shaded fragment (shading)."""
    st, tris = report["stages_ms_median"], report["triangles"]
    raster, shaded = report["fragments_rasterized"], report["fragments_shaded"]
    per = lambda ms, n: 1e6 * ms / n if n else float("nan")
    return (f"| {label} | {report['threads']} | {report['ms_median']:.2f} | {st['vertex']:.2f} "
            f"| {st['setup_binning']:.2f} ({per(st['vertex'] + st['setup_binning'], tris):.1f} ns/tri) "
            f"| {st['raster']:.2f} ({per(st['raster'], raster):.1f} ns/frag) "
            f"| {st['shading']:.2f} ({per(st['shading'], shaded):.1f} ns/frag) "
            f"| {st['resolve']:.2f} | {st['shadows']:.2f} | {tris} | {raster} | {shaded} |")


def main():
    """Prints the table (and phong's stages) for the scenes asked, or runs one GL worker."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--phong", default=str(ROOT / "target" / "release" / "phong"))
    ap.add_argument("--save-glsl", help="a folder to write each scene's specialised GLSL into")
    ap.add_argument("--viewer", default=str(ROOT / "viewer"),
                    help="the folder of the viewer's phong.vert and phong.frag (the second column's GLSL)")
    ap.add_argument("--gl-worker")
    ap.add_argument("--scene-file")
    ap.add_argument("--shader", choices=SHADERS, default="specialised")
    ap.add_argument("--image")
    ap.add_argument("--glsl")
    a = ap.parse_args()
    if a.gl_worker:
        return gl_worker(a.gl_worker, a.scene_file, a.shader, a.frames, a.image, a.glsl, a.viewer)
    global VIEWER_DIR
    VIEWER_DIR = Path(a.viewer).resolve()
    scenes = [Path(s) for s in a.scenes] or default_scenes()
    glsl_dir = Path(a.save_glsl) if a.save_glsl else None
    if glsl_dir:
        glsl_dir.mkdir(parents=True, exist_ok=True)
    print(f"runs: {a.runs} alternating (A = phong, B = llvmpipe specialised GLSL, C = llvmpipe viewer GLSL), "
          f"{a.frames} frames each; load average at start {os.getloadavg()[0]:.2f}")
    print(f"phong: {a.phong}; viewer GLSL: {VIEWER_DIR}")
    print("| scene | T | phong ms | llvmpipe specialised ms | speed-up | PSNR dB "
          "| llvmpipe viewer GLSL ms | speed-up | PSNR dB | load |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|", flush=True)
    renderer, stages = "", []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for scene in scenes:
            world = tmp / (scene.stem + ".world")
            subprocess.run([a.phong, "dump-world", str(scene), "-o", str(world)], check=True, capture_output=True)
            quality, renderer = image_checks(a.phong, scene, world, tmp, glsl_dir)
            for t in [int(x) for x in a.threads.split(",")]:
                ms, report = time_alternately(a.phong, scene, world, t, a.runs, a.frames)
                stages.append(stage_row(scene_label(scene), report))
                p, s, g = ms["phong"], ms["specialised"], ms["general"]
                print(f"| {scene_label(scene)} | {t} | {p:.2f} | {s:.2f} | {s / p:.2f}x | {quality['specialised']:.2f} "
                      f"| {g:.2f} | {g / p:.2f}x | {quality['general']:.2f} | {os.getloadavg()[0]:.2f} |", flush=True)
    print(f"GL_RENDERER: {renderer}; load average at end {os.getloadavg()[0]:.2f}")
    print("\nphong's stages (the median run of each row above, the lower middle one for an even count; "
          "ms, and ns a triangle or a fragment):")
    print("| scene | T | frame | vertex | setup + binning | raster | shading | resolve | shadows "
          "| triangles | fragments rasterised | fragments shaded |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    print("\n".join(stages))


if __name__ == "__main__":
    main()
