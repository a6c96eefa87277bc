// gl.js: WebGL2 drawing. Programs from phong.vert / phong.frag (the vertex shader's
// `#include "phong.frag" model` line is replaced by the fragment shader's model region), mesh
// buffers (indexed for Gouraud and Phong; one vertex per triangle corner, with the triangle's
// world centroid and face normal, for flat, and for Phong and Gouraud with shadows; Gouraud
// with shadows also reads its triangles' corners from a texture), each run of faces with
// its material (the mesh file's, with the object's keys over it: SPEC §6) and texture
// (mipmapped, trilinear), a wireframe overlay, one or three viewports, multisampling (SPEC §8)
// and shadow maps (SPEC §7, drawn by shadow.js before the frame when the lights or the objects
// changed). Each frame is drawn into the renderer's own image (imageTarget), which is what is
// read back, compared and saved; presenting copies it to the canvas, where gizmos may be drawn
// over it (see present).

import { normalize, worldFromObject, normalFromObject, mul } from './mat.js';
import { clipFromWorld as cameraClipFromWorld } from './camera.js';
import { MAX_LIGHTS, ShadowMaps } from './shadow.js';
import { expandVertex, locateLog } from './shaders.js';
import { framedCamera, worldBox } from './framing.js';
import { uploadBuffers } from './bufferupload.js';

/** Texels a row of a corner texture (phong.frag's CORNER_TEXELS_PER_ROW; WebGL2 guarantees
 * textures this wide). */
const CORNER_ROW = 2048;
export const SHADINGS = ['flat', 'gouraud', 'phong'];
/** The images, in phong.frag's VIEW_* order. */
export const VIEWS = ['final', 'ambient', 'diffuse', 'specular', 'unlit', 'normal', 'depth', 'shadow', 'depth_linear'];
/** The images of one term of the model, which may be shown brighter (exposure). */
export const TERM_VIEWS = ['ambient', 'diffuse', 'specular'];
export const SAMPLE_COUNTS = [1, 4, 8, 16];
const LIGHT_KINDS = { point: 0, directional: 1, spot: 2 };
/** SPEC §5's default material (scene/format.rs). */
const DEFAULT_MATERIAL = { color: [0.8, 0.4, 0.0], ka: 1, kd: 1, ks: 0.5, shininess: 32, specular_color: [1, 1, 1] };

/** The material of faces whose file material is `file` (null: none) under the object's
 * `[objects.material]` keys `over`, key by key, as scene/materials.rs resolves it:
 * {color, ambient_color, specular_color, ka, kd, ks, shininess, ambientTextured, texture} with
 * texture {mesh: index, wrap} (the file's), {scene: name} (the object's `texture`) or null. */
export function resolveMaterial(over = {}, file = null) {
  const m = file
    ? { color: file.color, ambient: file.ambient_color, specular_color: file.specular_color, ka: file.ka,
      kd: file.kd, ks: file.ks, shininess: file.shininess,
      texture: file.texture === null ? null : { mesh: file.texture, wrap: file.wrap } }
    : { ...DEFAULT_MATERIAL, ambient: null, texture: null };
  for (const k of ['color', 'specular_color', 'ka', 'kd', 'ks', 'shininess']) {
    if (over[k] !== undefined && over[k] !== null) m[k] = over[k];
  }
  if (over.ambient_color) m.ambient = over.ambient_color;
  if (over.texture === 'none') m.texture = null;
  else if (typeof over.texture === 'string') m.texture = { scene: over.texture, wrap: ['repeat', 'repeat'] };
  return {
    color: m.color, ambient_color: m.ambient || m.color, specular_color: m.specular_color, ka: m.ka, kd: m.kd,
    ks: m.ks, shininess: m.shininess, ambientTextured: !m.ambient, texture: m.texture,
  };
}
const ATTENUATIONS = { window: 0, inverse_square: 1, quadratic: 2, none: 3 };
/** The most triangles a mesh may have for its wireframe to be drawn: past this the edges
 * (about 1.5 lines a triangle) cost more to draw than the shaded mesh by far, and a software
 * GPU takes many seconds a frame; such an object is drawn without its wireframe (wireSkipped
 * says which, and the page says why). */
export const WIRE_MAX_TRIANGLES = 300000;

/** Whether mesh `mesh` (a Renderer mesh) is drawn with its wireframe when one is asked for. */
const wireDrawn = (mesh) => mesh.count / 3 <= WIRE_MAX_TRIANGLES;

/** sRGB transfer function, as target.rs's srgb_encode. */
export const srgbEncode = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055);

export class Renderer {
  /** `builder` builds what a mesh is drawn with off the page's thread (meshclient.js). */
  constructor(canvas, builder) {
    this.canvas = canvas;
    const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true });
    if (!gl) throw new Error('WebGL2 is not available');
    this.gl = gl;
    this.program = null;
    this.wire = this.link(WIRE_VERT, WIRE_FRAG);
    this.builder = builder;
    this.meshes = new Map();
    /** Per-corner buffers being built, by mesh key and placement (see cornerBuffers), and a
     * function told when one is ready or failed (key, error). */
    this.building = new Map();
    this.built = () => {};
    /** The single-sample image every frame ends in (see imageTarget). */
    this.image = null;
    /** Per object index, the key of the mesh it was last drawn with (see shownMesh). */
    this.shown = [];
    /** The factor term images are drawn at (see exposure.js). */
    this.exposure = 1;
    this.sceneTextures = new Map();
    this.maxSamples = gl.getParameter(gl.MAX_SAMPLES);
    this.msaa = null;
    this.samples = { asked: 1, drawn: 1, max: this.maxSamples };
    this.shadows = new ShadowMaps(gl, (vert, frag) => this.link(vert, frag));
    this.shadowFrame = this.shadows.frame;
  }

  /** The multisampled target for `samples` at the canvas size; rebuilt only when either
   * changes. */
  target(samples) {
    const { width, height } = this.canvas;
    const t = this.msaa;
    if (t && t.requested === samples && t.width === width && t.height === height) return t;
    if (t) deleteTarget(this.gl, t);
    this.msaa = createTarget(this.gl, samples, width, height);
    return this.msaa;
  }

  /** Compiles one shader; throws an Error whose `stage` is 'vertex' or 'fragment' and whose
   * `log` is the compiler's. */
  compile(type, source) {
    const gl = this.gl;
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      const log = gl.getShaderInfoLog(shader);
      gl.deleteShader(shader);
      const stage = type === gl.VERTEX_SHADER ? 'vertex' : 'fragment';
      throw Object.assign(new Error(`${stage === 'vertex' ? 'phong.vert' : 'phong.frag'}: ${log}`), { stage, log });
    }
    return shader;
  }

  link(vert, frag) {
    const gl = this.gl;
    const program = gl.createProgram();
    gl.attachShader(program, this.compile(gl.VERTEX_SHADER, vert));
    gl.attachShader(program, this.compile(gl.FRAGMENT_SHADER, frag));
    gl.bindAttribLocation(program, 0, 'a_position');
    gl.bindAttribLocation(program, 1, 'a_normal');
    gl.bindAttribLocation(program, 2, 'a_centroid');
    gl.bindAttribLocation(program, 3, 'a_face_normal');
    gl.bindAttribLocation(program, 4, 'a_uv');
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error(`link: ${gl.getProgramInfoLog(program)}`);
    }
    return program;
  }

  /** Compiles the Phong program from the texts shown in the editor; the old program stays when
   * it fails, and the Error thrown says the compiler's messages with the files and lines of
   * the shown texts (`lines`: [{file, line}], the lines named). */
  setShaders(vert, frag) {
    const expanded = expandVertex(vert, frag);
    let program;
    try {
      program = this.link(expanded.source, frag);
    } catch (e) {
      if (!e.stage) throw e;
      const origin = e.stage === 'vertex' ? expanded.origin : (n) => ({ file: 'phong.frag', line: n });
      const { text, lines } = locateLog(e.log, origin);
      throw Object.assign(new Error(`${e.stage === 'vertex' ? 'phong.vert' : 'phong.frag'}: ${text}`), { lines });
    }
    const gl = this.gl;
    // The shadow maps' matrices come from uniform buffer binding 0 (an edited shader may
    // have dropped the block).
    const block = gl.getUniformBlockIndex(program, 'ShadowMaps');
    if (block !== gl.INVALID_INDEX) gl.uniformBlockBinding(program, block, 0);
    if (this.program) this.gl.deleteProgram(this.program);
    this.program = program;
    this.locations = new Map();
  }

  loc(name) {
    if (!this.locations.has(name)) {
      this.locations.set(name, this.gl.getUniformLocation(this.program, name));
    }
    return this.locations.get(name);
  }

  /** The frame's image at the canvas size: an RGBA8 colour and a depth buffer, one sample. A
   * one-sample frame is drawn into it, a multisampled one resolved into it. Rebuilt when the
   * canvas size changes. */
  imageTarget() {
    const gl = this.gl;
    const { width, height } = this.canvas;
    const t = this.image;
    if (t && t.width === width && t.height === height) return t;
    if (t) deleteTarget(gl, t);
    const color = renderbuffer(gl, 1, gl.RGBA8, width, height);
    const depth = renderbuffer(gl, 1, gl.DEPTH_COMPONENT24, width, height);
    this.image = {
      width, height, buffers: [color, depth],
      draw: framebuffer(gl, [[gl.COLOR_ATTACHMENT0, color], [gl.DEPTH_ATTACHMENT, depth]]),
    };
    return this.image;
  }

  /** Keeps the texture `data` ({width, height, texels}) that the scene names `name`. */
  addSceneTexture(name, data) {
    this.sceneTextures.set(name, { data, gl: new Map() });
  }

  /** The GL texture of `entry` ({data, gl}) for the frame's encoding and `wrap`: RGBA8, or
   * SRGB8_ALPHA8 when the output is sRGB (texels decoded before filtering, SPEC §6), mip levels
   * generated, trilinear filtering. Made once per encoding and wrap. */
  texture(entry, srgb, wrap) {
    const id = `${srgb}|${wrap.join(',')}`;
    if (entry.gl.has(id)) return entry.gl.get(id);
    const gl = this.gl;
    const WRAPS = { repeat: gl.REPEAT, clamp_to_edge: gl.CLAMP_TO_EDGE, mirrored_repeat: gl.MIRRORED_REPEAT };
    const t = gl.createTexture();
    const { width, height, texels } = entry.data;
    gl.bindTexture(gl.TEXTURE_2D, t);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.texImage2D(gl.TEXTURE_2D, 0, srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8, width, height, 0, gl.RGBA, gl.UNSIGNED_BYTE, texels);
    gl.generateMipmap(gl.TEXTURE_2D);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, WRAPS[wrap[0]] ?? gl.REPEAT);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, WRAPS[wrap[1]] ?? gl.REPEAT);
    entry.gl.set(id, t);
    return t;
  }

  /** Uploads a mesh decoded by the builder ({mesh: {positions, normals, uvs, indices, groups,
   * materials, textures}, edges: its unique edges}) under `key`; it is drawn once every buffer
   * is filled (bufferupload.js: a piece per task). */
  async addMesh(key, { mesh, edges }) {
    const gl = this.gl;
    const vertices = await uploadBuffers(gl, gl.ARRAY_BUFFER,
      { positions: mesh.positions, normals: mesh.normals, uvs: mesh.uvs });
    const lines = await uploadBuffers(gl, gl.ELEMENT_ARRAY_BUFFER, { indices: mesh.indices, edges });
    this.meshes.set(key, {
      source: mesh,
      ...vertices,
      ...lines,
      groups: mesh.groups,
      materials: mesh.materials,
      textures: mesh.textures.map((data) => ({ data, gl: new Map() })),
      edgeCount: edges.length,
      count: mesh.indices.length,
      corners: new Map(),
    });
  }

  /** The buffers of mesh `key` placed by `m` with one vertex per triangle corner (meshbuild.js's
   * cornerArrays: flat shading, and Phong and Gouraud shading with shadows), or null when they
   * are not built (see needCorners). */
  cornerBuffers(key, m) {
    return this.meshes.get(key).corners.get(Array.from(m).join(',')) ?? null;
  }

  /** Whether the per-corner buffers of mesh `key` placed by `m` are still to come: the first
   * call asks the builder for them, uploads them and tells `built(key)` (or `built(key,
   * error)`: a placement whose buffers failed is not asked for again, and is drawn without). */
  needCorners(key, m) {
    const mesh = this.meshes.get(key);
    const id = Array.from(m).join(',');
    if (mesh.corners.has(id)) return false;
    const job = `${key}@${id}`;
    if (!this.building.has(job)) {
      const gl = this.gl;
      const done = this.builder.corners(key, m)
        .then((arrays) => uploadBuffers(gl, gl.ARRAY_BUFFER, arrays))
        .then((bufs) => {
          mesh.corners.set(id, bufs);
          this.built(key);
        }, (e) => {
          mesh.corners.set(id, null);
          this.built(key, e);
        })
        .finally(() => this.building.delete(job));
      this.building.set(job, { key, triangles: mesh.count / 3, done });
    }
    return true;
  }

  /** Mesh `key`'s triangles for Gouraud shading under shadows, which lights each triangle's
   * corners in the fragment shader (phong.frag's u_corners): an RGB32F texture, CORNER_ROW
   * texels a row, triangle t's three object-space corner positions at texels 6t…6t + 2 and their
   * vertex normals at 6t + 3…6t + 5 (72 bytes a triangle). Built on the first such draw and
   * kept with the mesh (it does not depend on the placement). The shader finds triangle t as
   * gl_VertexID / 3 of the per-corner draw. */
  cornerTexture(key) {
    const mesh = this.meshes.get(key);
    if (mesh.cornerTexture) return mesh.cornerTexture;
    const gl = this.gl;
    const { positions, normals, indices } = mesh.source;
    const texels = 2 * indices.length;
    const rows = Math.max(1, Math.ceil(texels / CORNER_ROW));
    if (rows > gl.getParameter(gl.MAX_TEXTURE_SIZE)) {
      throw new Error(`${key}: ${indices.length / 3} triangles are more than a corner texture holds on this GPU`);
    }
    const data = new Float32Array(rows * CORNER_ROW * 3);
    for (let t = 0; t < indices.length / 3; t++) {
      for (let k = 0; k < 3; k++) {
        const v = indices[3 * t + k] * 3;
        data.set(positions.subarray(v, v + 3), (6 * t + k) * 3);
        data.set(normals.subarray(v, v + 3), (6 * t + 3 + k) * 3);
      }
    }
    const texture = gl.createTexture();
    gl.activeTexture(gl.TEXTURE2);
    gl.bindTexture(gl.TEXTURE_2D, texture);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB32F, CORNER_ROW, rows, 0, gl.RGB, gl.FLOAT, data);
    // Read with texelFetch only; NEAREST without mip levels makes the texture complete.
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.activeTexture(gl.TEXTURE0);
    mesh.cornerTexture = texture;
    return texture;
  }

  /** The mesh object `i` (`o`) is drawn with, as {key, mesh}: its own once loaded; until
   * then the one it was last drawn with, so that an object whose new mesh is still being
   * fetched (another simplification, another model) stays on screen. Null when it has none. */
  shownMesh(i, o) {
    const key = meshKey(o);
    const mesh = this.meshes.get(key);
    if (mesh) {
      this.shown[i] = key;
      return { key, mesh };
    }
    const old = this.shown[i];
    return old && this.meshes.has(old) ? { key: old, mesh: this.meshes.get(old) } : null;
  }

  attrib(index, buffer, size = 3) {
    const gl = this.gl;
    if (!buffer) {
      gl.disableVertexAttribArray(index);
      gl.vertexAttrib3f(index, 0, 0, 0);
      return;
    }
    gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
    gl.enableVertexAttribArray(index);
    gl.vertexAttribPointer(index, size, gl.FLOAT, false, 0, 0);
  }
}

function renderbuffer(gl, samples, format, width, height) {
  const rb = gl.createRenderbuffer();
  gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
  if (samples > 1) gl.renderbufferStorageMultisample(gl.RENDERBUFFER, samples, format, width, height);
  else gl.renderbufferStorage(gl.RENDERBUFFER, format, width, height);
  return rb;
}

/** A framebuffer with `attachments` ([attachment point, renderbuffer]…), or null when the
 * driver cannot draw to that combination. */
function framebuffer(gl, attachments) {
  const fb = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  for (const [point, rb] of attachments) gl.framebufferRenderbuffer(gl.FRAMEBUFFER, point, gl.RENDERBUFFER, rb);
  const complete = gl.checkFramebufferStatus(gl.FRAMEBUFFER) === gl.FRAMEBUFFER_COMPLETE;
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  if (complete) return fb;
  gl.deleteFramebuffer(fb);
  return null;
}

/** Multisampled colour (RGBA8) and depth (DEPTH_COMPONENT24) buffers of one sample count, and
 * the single-sample colour buffer they resolve into. The driver may give more samples than
 * requested (`samples` is what it gave); the depth buffer takes the colour buffer's count, as
 * completeness requires. `draw` or `resolve` is null when the driver cannot draw to it. */
function createTarget(gl, requested, width, height) {
  const color = renderbuffer(gl, requested, gl.RGBA8, width, height);
  const samples = gl.getRenderbufferParameter(gl.RENDERBUFFER, gl.RENDERBUFFER_SAMPLES);
  const depth = renderbuffer(gl, samples, gl.DEPTH_COMPONENT24, width, height);
  const resolved = renderbuffer(gl, 1, gl.RGBA8, width, height);
  return {
    requested, samples, width, height, buffers: [color, depth, resolved],
    draw: framebuffer(gl, [[gl.COLOR_ATTACHMENT0, color], [gl.DEPTH_ATTACHMENT, depth]]),
    resolve: framebuffer(gl, [[gl.COLOR_ATTACHMENT0, resolved]]),
  };
}

function deleteTarget(gl, t) {
  gl.deleteFramebuffer(t.draw);
  gl.deleteFramebuffer(t.resolve);
  for (const rb of t.buffers) gl.deleteRenderbuffer(rb);
}

/** Averages the samples into the resolve buffer, then copies that into `image` upside down
 * (a multisample resolve must keep the rectangle as it is; a single-sample blit may mirror). */
function resolve(gl, t, image) {
  const { width: w, height: h } = t;
  gl.disable(gl.SCISSOR_TEST);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, t.draw);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, t.resolve);
  gl.blitFramebuffer(0, 0, w, h, 0, 0, w, h, gl.COLOR_BUFFER_BIT, gl.NEAREST);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, t.resolve);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, image.draw);
  gl.blitFramebuffer(0, 0, w, h, 0, h, w, 0, gl.COLOR_BUFFER_BIT, gl.NEAREST);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
}

const WIRE_VERT = `#version 300 es
in vec3 a_position;
uniform mat4 u_clip_from_object;
void main() { gl_Position = u_clip_from_object * vec4(a_position, 1.0); }`;
const WIRE_FRAG = `#version 300 es
precision highp float;
uniform vec3 u_color;
out vec4 frag_color;
void main() { frag_color = vec4(u_color, 1.0); }`;

const f32 = (m) => Float32Array.from(m);

/** Background clear colour of `view` for the scene (encoded like the CPU's output). */
export function clearColor(scene, view) {
  if (view === 'depth' || view === 'depth_linear' || view === 'shadow') return [1, 1, 1];
  const bg = scene.render.background.map((c) => Math.min(Math.max(c, 0), 1));
  return scene.render.encoding === 'srgb' ? bg.map(srgbEncode) : bg;
}

/** Sets the scene-wide uniforms: lights, ambient, eye, modes. */
function setSceneUniforms(r, scene, view, shading) {
  const gl = r.gl;
  const lights = scene.lights.slice(0, MAX_LIGHTS);
  gl.uniform1i(r.loc('u_light_count'), lights.length);
  lights.forEach((l, i) => setLight(r, `u_lights[${i}]`, l));
  const a = scene.ambient;
  gl.uniform3fv(r.loc('u_ambient'), a.color.map((c) => c * a.intensity));
  gl.uniform1i(r.loc('u_specular'), scene.render.specular === 'blinn' ? 1 : 0);
  gl.uniform3fv(r.loc('u_eye'), scene.camera.position);
  gl.uniform1i(r.loc('u_view'), VIEWS.indexOf(view));
  gl.uniform1i(r.loc('u_shading'), SHADINGS.indexOf(shading));
  gl.uniform1i(r.loc('u_srgb'), scene.render.encoding === 'srgb' ? 1 : 0);
  gl.uniform2f(r.loc('u_depth_range'), scene.camera.near, scene.camera.far);
  gl.uniform1f(r.loc('u_exposure'), TERM_VIEWS.includes(view) ? r.exposure : 1);
  setShadowUniforms(r, lights.length);
}

/** The frame's shadow maps (texture unit 1, matrices in uniform buffer 0) and per light its
 * first map, whether they are cube faces and its texel factor. */
function setShadowUniforms(r, lightCount) {
  const gl = r.gl;
  const f = r.shadowFrame;
  gl.uniform1i(r.loc('u_shadows'), f.on ? 1 : 0);
  gl.uniform1i(r.loc('u_shadow_size'), f.size);
  gl.uniform1i(r.loc('u_shadow_filter'), f.filter);
  for (let i = 0; i < lightCount; i++) {
    const l = f.lights[i] || { layer: -1, cube: false, texel: 0 };
    gl.uniform1i(r.loc(`u_shadow_layer[${i}]`), l.layer);
    gl.uniform1i(r.loc(`u_shadow_cube[${i}]`), l.cube ? 1 : 0);
    gl.uniform1f(r.loc(`u_shadow_texel[${i}]`), l.texel);
  }
  gl.uniform1i(r.loc('u_shadow_maps'), 1);
  gl.uniform1i(r.loc('u_corners'), 2);
  gl.activeTexture(gl.TEXTURE1);
  gl.bindTexture(gl.TEXTURE_2D_ARRAY, r.shadows.texture);
  gl.activeTexture(gl.TEXTURE0);
  gl.bindBufferBase(gl.UNIFORM_BUFFER, 0, r.shadows.matrices);
}

/** One light with build.rs's defaults (position [2, 4, 3], direction [0, −1, 0], window 20). */
function setLight(r, name, l) {
  const gl = r.gl;
  const att = l.attenuation || { model: 'window', radius: 20 };
  const dir = normalize(l.direction || [0, -1, 0]);
  const rad = (d) => (d * Math.PI) / 180;
  gl.uniform1i(r.loc(`${name}.kind`), LIGHT_KINDS[l.type || 'point']);
  gl.uniform3fv(r.loc(`${name}.position`), l.position || [2, 4, 3]);
  gl.uniform3fv(r.loc(`${name}.direction`), dir);
  gl.uniform1f(r.loc(`${name}.cos_inner`), Math.cos(rad(l.inner_angle ?? 20)));
  gl.uniform1f(r.loc(`${name}.cos_outer`), Math.cos(rad(l.outer_angle ?? 30)));
  gl.uniform1i(r.loc(`${name}.attenuation`), ATTENUATIONS[att.model]);
  gl.uniform1f(r.loc(`${name}.radius`), att.radius ?? 20);
  gl.uniform1f(r.loc(`${name}.constant`), att.constant ?? 1);
  gl.uniform1f(r.loc(`${name}.linear`), att.linear ?? 0);
  gl.uniform1f(r.loc(`${name}.quadratic`), att.quadratic ?? 0);
  gl.uniform3fv(r.loc(`${name}.radiance`), l.color.map((c) => c * l.intensity));
}

/** The key of an object's mesh in the renderer (`primitive:sphere:64`, `mesh:NAME`, with
 * `|simplify` when the object is reduced and `|normals@crease` when it chooses its normals). */
export function meshKey(o) {
  const normals = o.normals || o.crease_angle !== undefined ? `|${o.normals || 'auto'}@${o.crease_angle ?? 60}` : '';
  const reduced = (o.simplify === undefined ? '' : `|${JSON.stringify(o.simplify)}`) + normals;
  if (o.mesh) return `mesh:${o.mesh}${reduced}`;
  const res = o.primitive === 'cube' ? '' : o.resolution ?? (o.primitive === 'plane' ? 1 : 64);
  return `primitive:${o.primitive}:${res}${reduced}`;
}

/** Sets a resolved material (see resolveMaterial) and binds its texture, if it has one that
 * is loaded, to unit 0. */
function setMaterial(r, mesh, mat, srgb) {
  const gl = r.gl;
  gl.uniform3fv(r.loc('u_material.color'), mat.color);
  gl.uniform3fv(r.loc('u_material.ambient_color'), mat.ambient_color);
  gl.uniform3fv(r.loc('u_material.specular_color'), mat.specular_color || [1, 1, 1]);
  gl.uniform1f(r.loc('u_material.ka'), mat.ka);
  gl.uniform1f(r.loc('u_material.kd'), mat.kd);
  gl.uniform1f(r.loc('u_material.ks'), mat.ks);
  gl.uniform1f(r.loc('u_material.shininess'), mat.shininess);
  const t = mat.texture;
  const entry = t && (t.scene !== undefined ? r.sceneTextures.get(t.scene) : mesh.textures[t.mesh]);
  gl.uniform1i(r.loc('u_textured'), entry ? 1 : 0);
  gl.uniform1i(r.loc('u_ambient_textured'), mat.ambientTextured ? 1 : 0);
  gl.uniform1i(r.loc('u_texture'), 0);
  gl.activeTexture(gl.TEXTURE0);
  gl.bindTexture(gl.TEXTURE_2D, entry ? r.texture(entry, srgb, t.wrap) : null);
}

/** The material object `o` shows its first faces with (what the panel displays). */
export function objectMaterial(r, o) {
  const mesh = r.meshes.get(meshKey(o));
  const first = mesh && mesh.groups.length > 0 ? mesh.groups[0].material : null;
  return resolveMaterial(o.material, first === null ? null : mesh.materials[first]);
}

/** Draws object `i` (`o`) with the Phong program, each run of faces with its material; pushed
 * back in depth when its wireframe is drawn over it (`wire`), so the edges win the depth test. */
function drawObject(r, o, i, shading, srgb, wire) {
  const gl = r.gl;
  const shown = r.shownMesh(i, o);
  if (!shown) return;
  const { key, mesh } = shown;
  const offset = wire && wireDrawn(mesh) ? 1 : 0;
  gl.polygonOffset(offset, offset);
  const m = worldFromObject(o.translate, o.rotate, o.scale);
  gl.uniformMatrix4fv(r.loc('u_world_from_object'), false, f32(m));
  gl.uniformMatrix3fv(r.loc('u_normal_from_object'), false, f32(normalFromObject(m)));
  // One vertex per corner where the shader needs the triangle's face normal (and, for
  // Gouraud, its corners: phong.frag lights them per fragment under shadows).
  const perCorner = shading === 'flat' || r.shadowFrame.on;
  gl.activeTexture(gl.TEXTURE2);
  gl.bindTexture(gl.TEXTURE_2D, shading === 'gouraud' && r.shadowFrame.on ? r.cornerTexture(key) : null);
  gl.activeTexture(gl.TEXTURE0);
  const b = perCorner ? r.cornerBuffers(key, m) : null;
  if (perCorner && !b) return;
  if (perCorner) {
    r.attrib(0, b.positions);
    r.attrib(1, shading === 'flat' ? null : b.normals);
    r.attrib(2, b.centroids);
    r.attrib(3, b.faces);
    r.attrib(4, b.uvs, 2);
  } else {
    r.attrib(0, mesh.positions);
    r.attrib(1, mesh.normals);
    r.attrib(2, null);
    r.attrib(3, null);
    r.attrib(4, mesh.uvs, 2);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, mesh.indices);
  }
  for (const g of mesh.groups) {
    const file = g.material === null ? null : mesh.materials[g.material];
    setMaterial(r, mesh, resolveMaterial(o.material, file), srgb);
    if (perCorner) gl.drawArrays(gl.TRIANGLES, g.first * 3, g.count * 3);
    else gl.drawElements(gl.TRIANGLES, g.count * 3, gl.UNSIGNED_INT, g.first * 12);
  }
}

/** Draws every object's edges over the image, but those of meshes with more than
 * WIRE_MAX_TRIANGLES triangles. */
function drawWire(r, scene, clipFromWorld, view) {
  const gl = r.gl;
  gl.useProgram(r.wire);
  const color = ['depth', 'depth_linear', 'normal'].includes(view) ? [0, 0, 0] : [1, 1, 1];
  gl.uniform3fv(gl.getUniformLocation(r.wire, 'u_color'), color);
  for (const [i, o] of scene.objects.entries()) {
    const shown = r.shownMesh(i, o);
    if (!shown) continue;
    const { mesh } = shown;
    if (!wireDrawn(mesh)) continue;
    const m = mul(clipFromWorld, worldFromObject(o.translate, o.rotate, o.scale));
    gl.uniformMatrix4fv(gl.getUniformLocation(r.wire, 'u_clip_from_object'), false, f32(m));
    r.attrib(0, mesh.positions);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, mesh.edges);
    gl.drawElements(gl.LINES, mesh.edgeCount, gl.UNSIGNED_INT, 0);
  }
}

// Clip y negated: the image's top row lands in the framebuffer's row 0.
const FLIP_Y = Float64Array.from([1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);

/** Draws the scene in the viewport [x, y, w, h] with one shading (upside down when `flip`). */
function drawView(r, scene, rect, { view, shading, wire, flip }) {
  const gl = r.gl;
  const [x, y, w, h] = rect;
  gl.viewport(x, y, w, h);
  gl.scissor(x, y, w, h);
  const bg = clearColor(scene, view);
  gl.clearColor(bg[0], bg[1], bg[2], 1);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  // FLIP_Y only negates the y row, so flipping after the product is exact.
  const unflipped = cameraClipFromWorld(scene.camera, w / h);
  const clipFromWorld = flip ? mul(FLIP_Y, unflipped) : unflipped;
  gl.useProgram(r.program);
  gl.uniformMatrix4fv(r.loc('u_clip_from_world'), false, f32(clipFromWorld));
  setSceneUniforms(r, scene, view, shading);
  gl.enable(gl.POLYGON_OFFSET_FILL);
  const srgb = scene.render.encoding === 'srgb';
  scene.objects.forEach((o, i) => drawObject(r, o, i, shading, srgb, wire));
  gl.disable(gl.POLYGON_OFFSET_FILL);
  if (wire) drawWire(r, scene, clipFromWorld, view);
}

/** The multisampled target to draw `scene` into (its `render.samples`, at most MAX_SAMPLES),
 * or null to draw straight to the canvas (one sample, or a target the driver cannot draw to).
 * Sets `r.samples`: the count asked, the count drawn, MAX_SAMPLES. */
function frameTarget(r, scene) {
  const asked = scene.render.samples ?? 1;
  const samples = Math.max(1, Math.min(asked, r.maxSamples));
  const t = samples > 1 ? r.target(samples) : null;
  const ms = t && t.draw && t.resolve ? t : null;
  r.samples = { asked, drawn: ms ? ms.samples : 1, max: r.maxSamples };
  return ms;
}

/** The pixel columns [x0, x1) of third `i` of an image `width` wide (side by side). */
export function splitColumns(width, i) {
  return [Math.round((i * width) / 3), Math.round(((i + 1) * width) / 3)];
}

/** The scene as a third of the side-by-side view shows it: the camera framing the selected
 * object `object` (when it is drawn) in a view of width / height `aspect`; the eye moves with
 * it, so each third is lit as seen from where it looks. */
function splitScene(r, scene, object, aspect) {
  const o = scene.objects[object];
  const shown = o && r.shownMesh(object, o);
  if (!shown) return scene;
  const box = worldBox(shown.mesh.source.positions, worldFromObject(o.translate, o.rotate, o.scale));
  return { ...scene, camera: framedCamera(scene.camera, box, aspect) };
}

/** Draws a frame: the scene's shading, or flat | Gouraud | Phong side by side. With more than
 * one sample it draws into the multisampled target and resolves that into the canvas. The
 * target is drawn upside down (front faces then wind clockwise): drivers report the standard
 * sample positions with y up, the CPU reads them with y down (SPEC §8), and the flip makes the
 * two patterns the same in the image. */
export function drawFrame(r, scene, { view, split, wire, object = 0 }) {
  const gl = r.gl;
  if (!r.program) return;
  // The shadow maps first: they draw into their own framebuffer and viewport.
  const placed = [];
  for (const [i, o] of scene.objects.entries()) {
    const shown = r.shownMesh(i, o);
    if (shown) placed.push({ ...shown, worldFromObject: worldFromObject(o.translate, o.rotate, o.scale) });
  }
  r.shadowFrame = r.shadows.update(scene, placed);
  const ms = frameTarget(r, scene);
  const image = r.imageTarget();
  const flip = ms !== null;
  gl.bindFramebuffer(gl.FRAMEBUFFER, flip ? ms.draw : image.draw);
  gl.frontFace(flip ? gl.CW : gl.CCW);
  gl.enable(gl.DEPTH_TEST);
  gl.depthFunc(gl.LESS);
  gl.disable(gl.CULL_FACE);
  gl.enable(gl.SCISSOR_TEST);
  const { width, height } = r.canvas;
  if (!split) {
    drawView(r, scene, [0, 0, width, height], { view, shading: scene.render.shading, wire, flip });
  } else {
    SHADINGS.forEach((s, i) => {
      const [x0, x1] = splitColumns(width, i);
      drawView(r, splitScene(r, scene, object, (x1 - x0) / height), [x0, 0, x1 - x0, height], { view, shading: s, wire, flip });
    });
  }
  if (flip) resolve(gl, ms, image);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
}

/** Whether every buffer a frame of `scene` drawn with `split` needs is there. The per-corner
 * buffers (flat shading; any shading under shadows) are built off the page's thread: those
 * missing are asked for (Renderer.needCorners), and the frame waits for them rather than
 * being drawn with objects left out. */
export function frameReady(r, scene, { split }) {
  const shadings = split ? SHADINGS : [scene.render.shading];
  const perCorner = shadings.includes('flat') || (scene.render.shadows ?? 'none') !== 'none';
  if (!perCorner) return true;
  let ready = true;
  scene.objects.forEach((o, i) => {
    const shown = r.shownMesh(i, o);
    if (shown && r.needCorners(shown.key, worldFromObject(o.translate, o.rotate, o.scale))) ready = false;
  });
  return ready;
}

/** The objects drawn without their wireframe (more than WIRE_MAX_TRIANGLES triangles):
 * [{name, triangles}]. */
export function wireSkipped(r, scene) {
  const out = [];
  scene.objects.forEach((o, i) => {
    const shown = r.shownMesh(i, o);
    if (shown && !wireDrawn(shown.mesh)) out.push({ name: o.mesh || o.primitive, triangles: shown.mesh.count / 3 });
  });
  return out;
}

/** Copies the frame's image to the canvas (what the page shows; gizmos are drawn over it
 * there, never into the image). */
export function present(r) {
  const gl = r.gl;
  const t = r.image;
  if (!t) return;
  gl.disable(gl.SCISSOR_TEST);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, t.draw);
  gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, null);
  gl.blitFramebuffer(0, 0, t.width, t.height, 0, 0, t.width, t.height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
  gl.bindFramebuffer(gl.FRAMEBUFFER, null);
}

/** The frame's image (resolved when multisampled; without the gizmos the canvas may show over
 * it) as RGBA bytes, row 0 at the top (like the CPU's PNG). */
export function readImage(r) {
  const { width, height } = r.image ?? r.canvas;
  return readRows(r.gl, r.image ? r.image.draw : null, width, height);
}

/** What the canvas shows (the image and what is drawn over it), as readImage gives the image. */
export function readCanvas(r) {
  return readRows(r.gl, null, r.canvas.width, r.canvas.height);
}

/** The pixels of `framebuffer` (null: the canvas), `width` × `height`, as ImageData with row 0
 * at the top. */
function readRows(gl, framebuffer, width, height) {
  const px = new Uint8Array(width * height * 4);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, framebuffer);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, px);
  gl.bindFramebuffer(gl.READ_FRAMEBUFFER, null);
  const out = new Uint8ClampedArray(px.length);
  const row = width * 4;
  for (let y = 0; y < height; y++) out.set(px.subarray((height - 1 - y) * row, (height - y) * row), y * row);
  return new ImageData(out, width, height);
}
