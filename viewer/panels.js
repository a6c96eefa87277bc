// panels.js: the side panels: view (shading, image, specular lobe, side by side, wireframe,
// light gizmos, auto-rotate, size, samples, background), shadows (none / map / ray, filter, map
// size), camera (fov, near, far), object and material (model menu, ka, kd, ks, shininess,
// colours), ambient light, lights; and the action buttons.

import { button, checkbox, color, number, refreshAll, select, slider } from './ui.js';
import { worldFromObject } from './mat.js';
import { framedCamera, worldBox } from './framing.js';
import { objectMaterial } from './gl.js';
import { MAX_SIDE, MIN_SIDE } from './fit.js';
import { EXPOSURE_STOPS } from './exposure.js';

const PRIMITIVES = ['sphere', 'cube', 'torus', 'plane'];
/** What the object and material panel shows when the scene has no objects. */
const NO_OBJECT = { primitive: 'sphere', material: {} };
const names = (list) => list.map((v) => [v, v]);

function viewPanel(app, p, { SHADINGS, VIEWS, SAMPLE_COUNTS }, changed) {
  const ui = () => app.ui;
  const r = () => app.scene.render;
  select(p, { id: 'shading', label: 'shading', options: names(SHADINGS), get: () => r().shading, set: (v) => (r().shading = v), changed });
  select(p, { id: 'view', label: 'image', options: names(VIEWS), get: () => ui().view, set: (v) => (ui().view = v), changed });
  // Term images (ambient, diffuse, specular) shown brighter: by stops, or normalised.
  slider(p, { id: 'exposure', label: 'term exposure', min: EXPOSURE_STOPS[0], max: EXPOSURE_STOPS[1], step: 0.5,
    get: () => ui().exposure, set: (v) => (ui().exposure = v), changed });
  checkbox(p, { id: 'normalize', label: 'auto-normalise terms', get: () => ui().normalize, set: (v) => (ui().normalize = v), changed });
  select(p, { id: 'specular', label: 'specular', options: [['phong', 'Phong (V·R)'], ['blinn', 'Blinn-Phong (n·H)']],
    get: () => r().specular, set: (v) => (r().specular = v), changed });
  checkbox(p, { id: 'split', label: 'flat | Gouraud | Phong', get: () => ui().split, set: (v) => (ui().split = v), changed });
  checkbox(p, { id: 'wire', label: 'wireframe', get: () => ui().wire, set: (v) => (ui().wire = v), changed });
  // Drawn over the image only (never in what is saved or compared); grab a handle to move a light.
  checkbox(p, { id: 'gizmos', label: 'light gizmos (drag to move a light)', get: () => ui().gizmos, set: (v) => (ui().gizmos = v),
    changed: () => app.overlayChanged() });
  checkbox(p, { id: 'rotate', label: 'auto-rotate', get: () => ui().rotate, set: (v) => (ui().rotate = v), changed });
  // A size typed in is kept: it stops the size following the window.
  const size = (key) => (v) => { r()[key] = Math.round(v); ui().fit = false; refreshAll(); };
  number(p, { id: 'width', label: 'width', min: MIN_SIDE, max: MAX_SIDE, step: 1, get: () => r().width, set: size('width'), changed });
  number(p, { id: 'height', label: 'height', min: MIN_SIDE, max: MAX_SIDE, step: 1, get: () => r().height, set: size('height'), changed });
  checkbox(p, { id: 'fit', label: 'size follows the window', get: () => ui().fit, set: (v) => (ui().fit = v),
    changed: () => { app.followBox(); changed(); } });
  select(p, { id: 'samples', label: 'samples', options: names(SAMPLE_COUNTS.map(String)),
    get: () => String(r().samples ?? 1), set: (v) => (r().samples = Number(v)), changed });
  color(p, { id: 'background', label: 'background', get: () => r().background, set: (v) => (r().background = v), changed });
}

/** The map sizes offered (any size the scene gives is offered too). */
const MAP_SIZES = [256, 512, 1024, 2048, 4096];

/** render.shadows, shadow_filter and shadow_map_size (SPEC §7). WebGL draws shadow maps; rays
 * are the CPU renderer's only, so "ray" shows maps here and rays in the CPU reference (the
 * status line says so). */
function shadowControls(p, r, changed) {
  select(p, { id: 'shadows', label: 'shadows', get: () => r().shadows ?? 'none', set: (v) => (r().shadows = v), changed,
    options: [['none', 'none'], ['map', 'shadow maps'], ['ray', 'ray (CPU reference; WebGL draws maps)']] });
  select(p, { id: 'shadow-filter', label: 'filter', get: () => r().shadow_filter ?? 'pcf',
    set: (v) => (r().shadow_filter = v), changed, options: [['pcf', 'PCF (4×4 kernel)'], ['hard', 'hard']] });
  select(p, { id: 'shadow-map-size', label: 'map size', get: () => String(r().shadow_map_size ?? 2048),
    set: (v) => (r().shadow_map_size = Number(v)), changed,
    options: () => [...new Set([...MAP_SIZES, r().shadow_map_size ?? 2048])].sort((a, b) => a - b).map((n) => [String(n), `${n}²`]) });
}

function cameraPanel(app, p, changed) {
  const c = () => app.scene.camera;
  slider(p, { id: 'fov', label: 'fov y (°)', min: 5, max: 150, step: 0.5, get: () => c().fov_y, set: (v) => (c().fov_y = v), changed });
  number(p, { id: 'near', label: 'near', min: 1e-4, step: 0.01, get: () => c().near,
    set: (v) => (c().near = Math.min(v, c().far * 0.999)), changed });
  number(p, { id: 'far', label: 'far', min: 1e-3, step: 1, get: () => c().far,
    set: (v) => (c().far = Math.max(v, c().near * 1.001)), changed });
}

function modelName(o) {
  return o.mesh ? `mesh:${o.mesh}` : `primitive:${o.primitive}`;
}

function setModel(o, value) {
  const [kind, name] = [value.slice(0, value.indexOf(':')), value.slice(value.indexOf(':') + 1)];
  delete o.resolution;
  if (kind === 'mesh') {
    delete o.primitive;
    o.mesh = name;
  } else {
    delete o.mesh;
    o.primitive = name;
  }
}

function materialPanel(app, p, changed) {
  // A scene without objects shows (and edits) a stand-in that is never drawn.
  const o = () => app.scene.objects[Math.min(app.ui.object, app.scene.objects.length - 1)] ?? NO_OBJECT;
  // The object's own keys (what a slider sets: a key given replaces it on every face, SPEC §6),
  // shown over the material of its first faces where the object does not give a key.
  const m = () => o().material;
  const shown = (k) => objectMaterial(app.renderer, o())[k];
  select(p, { id: 'object', label: 'object', get: () => String(app.ui.object),
    options: () => app.scene.objects.map((x, i) => [String(i), `${i + 1}: ${x.mesh || x.primitive}`]),
    set: (v) => (app.ui.object = Number(v)), changed: () => { refreshAll(); changed(); } });
  select(p, { id: 'model', label: 'model', get: () => modelName(o()), set: (v) => setModel(o(), v), changed,
    options: () => {
      const meshes = new Set([...app.scene.objects.filter((x) => x.mesh).map((x) => x.mesh), ...app.uploads]);
      return [...PRIMITIVES.map((s) => [`primitive:${s}`, s]), ...[...meshes].map((n) => [`mesh:${n}`, n])];
    } });
  // Mesh simplification: the share of the object's triangles kept (the server re-simplifies
  // the mesh with the library's quadric edge collapse, as `simplify = R` does in a scene).
  slider(p, { id: 'simplify', label: 'triangles %', min: 1, max: 100, step: 1,
    get: () => (typeof o().simplify === 'number' ? Math.round(o().simplify * 100) : 100),
    set: (v) => { if (v >= 100) delete o().simplify; else o().simplify = v / 100; }, changed });
  for (const k of ['ka', 'kd', 'ks']) {
    slider(p, { id: k, label: k, min: 0, max: 1, step: 0.01, get: () => shown(k), set: (v) => (m()[k] = v), changed });
  }
  slider(p, { id: 'shininess', label: 'shininess', min: 0, max: 256, step: 1, get: () => shown('shininess'), set: (v) => (m().shininess = v), changed });
  color(p, { id: 'ambient-color', label: 'ambient Ca', get: () => shown('ambient_color'), set: (v) => (m().ambient_color = v), changed });
  color(p, { id: 'diffuse-color', label: 'diffuse Cd', get: () => shown('color'), set: (v) => (m().color = v), changed });
  color(p, { id: 'specular-color', label: 'specular Cs', get: () => shown('specular_color'), set: (v) => (m().specular_color = v), changed });
}

function ambientPanel(app, p, changed) {
  const a = () => app.scene.ambient;
  color(p, { id: 'ambient-light', label: 'colour', get: () => a().color, set: (v) => (a().color = v), changed });
  slider(p, { id: 'ambient-intensity', label: 'intensity Ia', min: 0, max: 1, step: 0.01, get: () => a().intensity, set: (v) => (a().intensity = v), changed });
}

function actions(app) {
  const p = document.getElementById('actions');
  button(p, { id: 'cpu-reference', label: 'CPU reference', click: () => app.reference() });
  button(p, { id: 'save-png', label: 'save PNG', click: () => app.savePng() });
  button(p, { id: 'export-toml', label: 'export TOML', click: () => app.exportToml() });
}

/** Points the camera at object `o` (with vertex data `mesh`), framing its bounding sphere like
 * scene::mesh_scene does for a bare mesh. */
export function frameObject(app, o, mesh) {
  const box = worldBox(mesh.positions, worldFromObject(o.translate, o.rotate, o.scale));
  const c = app.scene.camera;
  const framed = framedCamera(c, box, 1);
  for (const k of ['target', 'position', 'near', 'far']) c[k] = framed[k];
}

/** Builds every panel; returns a function that re-reads them all from the state. */
export function buildPanels(app, deps) {
  const changed = () => app.changed();
  viewPanel(app, document.getElementById('view-panel'), deps, changed);
  shadowControls(document.getElementById('shadow-panel'), () => app.scene.render, changed);
  cameraPanel(app, document.getElementById('camera-panel'), changed);
  materialPanel(app, document.getElementById('material-panel'), changed);
  ambientPanel(app, document.getElementById('ambient-panel'), changed);
  actions(app);
  const lights = document.getElementById('lights-panel');
  deps.buildLights(lights, app);
  return () => {
    deps.buildLights(lights, app);
    refreshAll();
  };
}
