// shadow.js: shadow maps (SPEC §7, `shadows = "map"`) for the WebGL view, the same maps as the
// CPU renderer's (crates/phong/src/shadow/):
// - where each map looks from: a port of projection.rs (a directional light's orthographic box
//   fitted to the world's bounds, a spot light's frustum over its outer cone, a point light's
//   or wide spot's six cube faces; every map square and widened by MARGIN texels a side);
// - drawing them: as depth_map.rs, the window depth of the nearest triangle at each texel
//   centre, here by a depth-only pass per map into one layer of a DEPTH_COMPONENT32F
//   TEXTURE_2D_ARRAY, drawn upside down so that texel (x, y) is the CPU map's texel (x, y)
//   (row 0 at the top);
// - reading them: phong.frag's shadow_visibility, a port of lookup.rs (texelFetch, so the
//   filter is lookup.rs's kernel and not the driver's).
// Maps depend on the lights, the objects and the map size, not on the camera or the materials:
// they are redrawn only when one of those changes.

import { length, lookTo, mul, normalize, orthographic, perspectiveTan, sub, transformPoint }
  from './mat.js';

/** Texels each map reaches past what it must cover, on every side (projection.rs). */
export const MARGIN = 3;
/** A spot light whose outer half-angle exceeds this (degrees) gets a cube map. */
export const WIDEST_SPOT_MAP = 60;
/** The lights the shader takes (phong.frag's MAX_LIGHTS) and the maps they may need. */
export const MAX_LIGHTS = 8;
export const MAX_SHADOW_MAPS = MAX_LIGHTS * 6;
/** The most GPU memory the maps may take; larger maps are drawn at a smaller size (and the
 * status line says so). A cube map of 4096² is 384 MiB. */
const MEMORY_BUDGET = 1024 * 1024 * 1024;
export const FILTERS = { hard: 0, pcf: 1 };

/** Each cube face's axis and up vector, in projection.rs's order +x, −x, +y, −y, +z, −z. */
export const CUBE_FACES = [
  [[1, 0, 0], [0, -1, 0]], [[-1, 0, 0], [0, -1, 0]],
  [[0, 1, 0], [0, 0, 1]], [[0, -1, 0], [0, 0, -1]],
  [[0, 0, 1], [0, -1, 0]], [[0, 0, -1], [0, -1, 0]],
];

// Clip y negated: the map's top row (the CPU's row 0) lands in the texture's row 0.
const FLIP_Y = Float64Array.from([1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
const rad = (d) => (d * Math.PI) / 180;

/** The box {lo, hi} around every position of `placed` ([{positions, worldFromObject}]), as
 * the CPU's world bounds (all drawn positions); null when there is none. */
export function worldBounds(placed) {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const { positions, worldFromObject } of placed) {
    for (let i = 0; i < positions.length; i += 3) {
      const w = transformPoint(worldFromObject, [positions[i], positions[i + 1], positions[i + 2]]);
      for (let k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k], w[k]);
        hi[k] = Math.max(hi[k], w[k]);
      }
    }
  }
  return lo[0] <= hi[0] ? { lo, hi } : null;
}

function corners({ lo, hi }) {
  return Array.from({ length: 8 }, (_, i) => [i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]]);
}

/** The distance from `p` to the box (0 inside). */
function distanceTo({ lo, hi }, p) {
  return length([0, 1, 2].map((k) => Math.max(lo[k] - p[k], p[k] - hi[k], 0)));
}

/** An up vector not parallel to `forward`. */
const upFor = (forward) => (Math.abs(forward[1]) < 0.9 ? [0, 1, 0] : [0, 0, 1]);

/** The widening of a map `size` texels a side that leaves MARGIN texels outside what it must
 * cover on each side. */
const widening = (size) => size / (size - 2 * MARGIN);

/** A directional light travelling along the unit `direction`: an orthographic box around
 * `bounds`, square in texels. Returns {clipFromWorld, texel: a texel's world size}. */
export function directionalMap(direction, bounds, size) {
  const centre = [0, 1, 2].map((k) => 0.5 * (bounds.lo[k] + bounds.hi[k]));
  const reach = Math.max(length(sub(bounds.hi, bounds.lo)), 1e-6);
  const eye = centre.map((c, k) => c - direction[k] * reach);
  const viewFromWorld = lookTo(eye, direction, upFor(direction));
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const c of corners(bounds)) {
    const v = transformPoint(viewFromWorld, c);
    for (let k = 0; k < 3; k++) {
      lo[k] = Math.min(lo[k], v[k]);
      hi[k] = Math.max(hi[k], v[k]);
    }
  }
  // Square texels: one half-width for both axes, widened by the margin.
  const half = 0.5 * Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-6) * widening(size);
  const mid = [0, 1, 2].map((k) => 0.5 * (lo[k] + hi[k]));
  // View space looks down −z; a little slack in depth keeps the box's faces off the planes.
  const slack = 0.01 * reach;
  const clipFromView = orthographic(mid[0] - half, mid[0] + half, mid[1] - half, mid[1] + half,
    -hi[2] - slack, -lo[2] + slack);
  return { clipFromWorld: mul(clipFromView, viewFromWorld), texel: (2 * half) / size };
}

/** The near and far planes of a perspective map from `eye` over `bounds` (depth_range): far
 * past the farthest corner, near at half the distance to the box but no nearer than far/1000. */
function depthRange(eye, bounds) {
  const farthest = Math.max(0, ...corners(bounds).map((c) => length(sub(c, eye))));
  const far = Math.max(1.01 * farthest, 1e-4);
  const near = Math.max(0.5 * distanceTo(bounds, eye), 1e-3 * far);
  return [near, far];
}

/** A perspective map from `eye` along the unit `forward` over the half-angle of tangent
 * `tanHalf` (widened by the margin): {clipFromWorld, perDistance: 2·tan(half)/size, the
 * footprint's factor}. */
function perspectiveMap(eye, forward, up, tanHalf, bounds, size) {
  const t = tanHalf * widening(size);
  const [near, far] = depthRange(eye, bounds);
  return {
    clipFromWorld: mul(perspectiveTan(t, 1, near, far), lookTo(eye, forward, up)),
    perDistance: (2 * t) / size,
  };
}

/** Whether a spot light of outer half-angle `outer` (degrees) is drawn into a cube map. */
export const spotNeedsCube = (outer) => Math.cos(rad(outer)) < Math.cos(rad(WIDEST_SPOT_MAP));

/** How many maps light `l` needs: six cube faces for a point light or a wide spot, else one. */
function mapCount(l) {
  const type = l.type || 'point';
  return type === 'point' || (type === 'spot' && spotNeedsCube(l.outer_angle ?? 30)) ? 6 : 1;
}

/** Light `l`'s maps (build.rs's defaults for missing keys): {cube, texel, maps: [clipFromWorld]}
 * with `texel` a directional map's texel size or a perspective one's footprint factor. */
export function lightMaps(l, bounds, size) {
  const type = l.type || 'point';
  const direction = normalize(l.direction || [0, -1, 0]);
  const position = l.position || [2, 4, 3];
  if (type === 'directional') {
    const m = directionalMap(direction, bounds, size);
    return { cube: false, texel: m.texel, maps: [m.clipFromWorld] };
  }
  if (type === 'spot' && !spotNeedsCube(l.outer_angle ?? 30)) {
    const half = Math.acos(Math.min(Math.max(Math.cos(rad(l.outer_angle ?? 30)), -1), 1));
    const m = perspectiveMap(position, direction, upFor(direction), Math.tan(half), bounds, size);
    return { cube: false, texel: m.perDistance, maps: [m.clipFromWorld] };
  }
  const faces = CUBE_FACES.map(([forward, up]) => perspectiveMap(position, forward, up, 1, bounds, size));
  return { cube: true, texel: faces[0].perDistance, maps: faces.map((f) => f.clipFromWorld) };
}

/** Whether light `l` of `scene` casts shadows (SPEC §7: where render.shadows is not none). */
export const castsShadows = (scene, l) => (scene.render.shadows ?? 'none') !== 'none' && l.shadows !== false;

const DEPTH_VERT = `#version 300 es
in vec3 a_position;
uniform mat4 u_clip_from_object;
void main() { gl_Position = u_clip_from_object * vec4(a_position, 1.0); }`;
const DEPTH_FRAG = `#version 300 es
void main() {}`;

/** The shadow maps of a frame: one texture array (a layer per map, at least one 1×1 layer so
 * the shader's sampler always has a complete texture), the maps' clip_from_world matrices in a
 * uniform buffer (phong.frag's ShadowMaps block), and per light its first layer, whether its
 * maps are cube faces, and its texel factor. */
export class ShadowMaps {
  constructor(gl, link) {
    this.gl = gl;
    this.program = link(DEPTH_VERT, DEPTH_FRAG);
    this.clipFromObject = gl.getUniformLocation(this.program, 'u_clip_from_object');
    this.framebuffer = gl.createFramebuffer();
    this.matrices = gl.createBuffer();
    gl.bindBuffer(gl.UNIFORM_BUFFER, this.matrices);
    gl.bufferData(gl.UNIFORM_BUFFER, MAX_SHADOW_MAPS * 64, gl.DYNAMIC_DRAW);
    gl.bindBuffer(gl.UNIFORM_BUFFER, null);
    this.texture = null;
    this.allocate(1, 1);
    this.key = null;
    this.frame = { on: false, size: 1, filter: 1, lights: [], note: '' };
  }

  /** (Re)makes the texture array for `layers` maps of `size` texels a side. */
  allocate(size, layers) {
    if (this.texture && this.size === size && this.layers === layers) return;
    const gl = this.gl;
    if (this.texture) gl.deleteTexture(this.texture);
    this.texture = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, this.texture);
    gl.texStorage3D(gl.TEXTURE_2D_ARRAY, 1, gl.DEPTH_COMPONENT32F, size, size, layers);
    // Float depth is not filterable: NEAREST keeps the texture complete (texelFetch reads it).
    for (const p of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D_ARRAY, p, gl.NEAREST);
    for (const p of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T]) gl.texParameteri(gl.TEXTURE_2D_ARRAY, p, gl.CLAMP_TO_EDGE);
    gl.bindTexture(gl.TEXTURE_2D_ARRAY, null);
    this.size = size;
    this.layers = layers;
  }

  /** The frame's shadow state for `scene`, whose objects are drawn as `placed` ([{mesh (the
   * renderer's), worldFromObject, key}]): redraws the maps when the lights, the objects or
   * the size changed. Returns {on, size, filter, lights: [{layer, cube, texel}], note}. */
  update(scene, placed) {
    const mode = scene.render.shadows ?? 'none';
    const asked = scene.render.shadow_map_size ?? 2048;
    const lights = scene.lights.slice(0, MAX_LIGHTS);
    const casting = lights.map((l) => castsShadows(scene, l));
    const key = JSON.stringify({
      asked, casting,
      lights: lights.map((l) => [l.type, l.position, l.direction, l.outer_angle]),
      objects: placed.map((p) => [p.key, Array.from(p.worldFromObject)]),
    });
    const filter = FILTERS[scene.render.shadow_filter ?? 'pcf'] ?? FILTERS.pcf;
    if (key !== this.key) {
      this.key = key;
      this.frame = this.draw(lights, casting, placed, asked);
    }
    const rayNote = mode === 'ray' ? 'shadows = "ray" is the CPU reference\'s: WebGL draws shadow maps' : '';
    const note = [rayNote, this.frame.note].filter(Boolean).join('; ');
    return { ...this.frame, filter, note };
  }

  /** Fits and draws every casting light's maps. */
  draw(lights, casting, placed, asked) {
    const gl = this.gl;
    const bounds = worldBounds(placed.map((p) => ({ positions: p.mesh.source.positions, worldFromObject: p.worldFromObject })));
    const count = casting.reduce((n, c, i) => n + (c ? mapCount(lights[i]) : 0), 0);
    if (!bounds || count === 0) {
      this.allocate(1, 1);
      return { on: false, size: 1, lights: [], note: '' };
    }
    // The size asked, halved while it exceeds the driver's limit or the memory budget.
    let size = asked;
    while (size > 16 && (size > gl.getParameter(gl.MAX_TEXTURE_SIZE) || count * size * size * 4 > MEMORY_BUDGET)) {
      size = Math.floor(size / 2);
    }
    const note = size !== asked ? `shadow maps drawn at ${size}² (${asked}² asked; the GPU's limit)` : '';
    this.allocate(size, count);
    const matrices = new Float32Array(MAX_SHADOW_MAPS * 16);
    const perLight = [];
    let layer = 0;
    lights.forEach((l, i) => {
      if (!casting[i]) {
        perLight.push({ layer: -1, cube: false, texel: 0 });
        return;
      }
      const m = lightMaps(l, bounds, size);
      perLight.push({ layer, cube: m.cube, texel: m.texel });
      for (const clipFromWorld of m.maps) {
        matrices.set(clipFromWorld, layer * 16);
        this.drawMap(layer, clipFromWorld, placed);
        layer++;
      }
    });
    gl.bindBuffer(gl.UNIFORM_BUFFER, this.matrices);
    gl.bufferSubData(gl.UNIFORM_BUFFER, 0, matrices);
    gl.bindBuffer(gl.UNIFORM_BUFFER, null);
    return { on: true, size, lights: perLight, note };
  }

  /** Draws every object's triangles (both sides: no culling, as the CPU's depth pass) into
   * layer `layer`, cleared to the far depth 1 first, with GL_LESS. */
  drawMap(layer, clipFromWorld, placed) {
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.framebuffer);
    gl.framebufferTextureLayer(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, this.texture, 0, layer);
    gl.drawBuffers([gl.NONE]);
    gl.readBuffer(gl.NONE);
    gl.viewport(0, 0, this.size, this.size);
    gl.disable(gl.SCISSOR_TEST);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.POLYGON_OFFSET_FILL);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.depthMask(true);
    gl.clearDepth(1);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    gl.useProgram(this.program);
    const flipped = mul(FLIP_Y, clipFromWorld);
    for (const p of placed) {
      gl.uniformMatrix4fv(this.clipFromObject, false, Float32Array.from(mul(flipped, p.worldFromObject)));
      gl.bindBuffer(gl.ARRAY_BUFFER, p.mesh.positions);
      gl.enableVertexAttribArray(0);
      gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, p.mesh.indices);
      gl.drawElements(gl.TRIANGLES, p.mesh.count, gl.UNSIGNED_INT, 0);
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }
}
