// main.js: the page. Loads the scene (from the URL hash, else the server), the meshes and the
// shaders; builds the panels; draws on demand (when something changes, or while auto-rotating);
// keeps the hash current; CPU reference, PNG save, TOML export, mesh upload.

import { fetchLimits, fetchObjectMesh, fetchTexture, toToml, uploadMesh, uploadMeshSet } from './api.js';
import { attachControls, orbit } from './camera.js';
import { Renderer, SAMPLE_COUNTS, SHADINGS, TERM_VIEWS, VIEWS, clearColor, drawFrame, meshKey, readImage, splitColumns } from './gl.js';
import { brightest, nextAutoFactor, stopsFactor } from './exposure.js';
import { buildLights } from './lights.js';
import { compare } from './reference.js';
import { defaultUi, encodeHash } from './state.js';
import { openState } from './hashcheck.js';
import { buildPanels, frameObject } from './panels.js';
import { MAX_SIDE, MIN_SIDE, boxImageSize, coverCanvas, fitCanvas, watchBox } from './fit.js';
import { refreshAll } from './ui.js';
import { FrameScheduler } from './frames.js';
import { setUpEditor } from './editor.js';

const app = {
  scene: null,
  ui: defaultUi(),
  uploads: [],
  frames: 0,
  pending: 0,
  lastTime: null,
  frameNote: '',
  /** The factor auto-normalise found last (see exposure.js). */
  autoExposure: 1,
  changed: () => {},
};
window.phongViewer = app;

/** Says `text` in the status line (in the error colour when `error`). */
function status(text, error = false) {
  const line = document.getElementById('status');
  line.textContent = text;
  line.classList.toggle('error', error);
}

/** Objects (by index) and mesh keys whose vertex data is being fetched, and keys whose fetch
 * failed since the last change. One fetch at a time per object: a slider that changes an
 * object's mesh many times (triangles %) waits for the fetch in flight, then fetches only the
 * latest; until it arrives the object is drawn with its old mesh (Renderer.shownMesh). */
const fetching = { objects: new Set(), keys: new Set(), failed: new Set() };

/** Starts fetching the vertex data of every object whose mesh the renderer lacks (as above),
 * and the textures the objects' materials name. */
function loadMeshes() {
  app.scene.objects.forEach((o, i) => {
    const key = meshKey(o);
    const skip = app.renderer.meshes.has(key) || fetching.objects.has(i) || fetching.keys.has(key) || fetching.failed.has(key);
    if (skip) return;
    fetching.objects.add(i);
    fetching.keys.add(key);
    app.pending++;
    fetchObjectMesh(o)
      .then((mesh) => app.renderer.addMesh(key, mesh))
      .catch((e) => {
        fetching.failed.add(key);
        status(`cannot load ${key}: ${e.message}`);
      })
      .finally(() => {
        fetching.objects.delete(i);
        fetching.keys.delete(key);
        app.pending--;
        loadMeshes();
        requestFrame();
      });
  });
  const textures = new Set(app.scene.objects.map((o) => o.material && o.material.texture)
    .filter((t) => typeof t === 'string' && t !== 'none' && !app.renderer.sceneTextures.has(t)));
  for (const name of textures) {
    if (fetching.keys.has(`texture:${name}`) || fetching.failed.has(`texture:${name}`)) continue;
    fetching.keys.add(`texture:${name}`);
    app.pending++;
    fetchTexture(name)
      .then((data) => app.renderer.addSceneTexture(name, data))
      .catch((e) => {
        fetching.failed.add(`texture:${name}`);
        status(`cannot load texture ${name}: ${e.message}`);
      })
      .finally(() => {
        fetching.keys.delete(`texture:${name}`);
        app.pending--;
        requestFrame();
      });
  }
}

/** Asks for a frame of the latest state (see frames.js). */
function requestFrame() {
  app.scheduler.request();
}

/** Draws the state as it is now (called by the scheduler). */
function frame(time) {
  if (!app.scene) return;
  if (app.ui.rotate) {
    if (app.lastTime !== null) orbit(app.scene.camera, ((time - app.lastTime) / 1000) * 0.5, 0);
    app.lastTime = time;
    requestFrame();
  } else {
    app.lastTime = null;
  }
  resize();
  const r = app.renderer;
  const normalizing = app.ui.normalize && TERM_VIEWS.includes(app.ui.view);
  r.exposure = normalizing ? app.autoExposure : stopsFactor(app.ui.exposure);
  drawFrame(r, app.scene, app.ui);
  if (normalizing) {
    // Drawn at the last factor found; a frame more when this image asks for another.
    const bg = clearColor(app.scene, app.ui.view).map((c) => Math.round(c * 255));
    const next = nextAutoFactor(r.exposure, brightest(readImage(r), bg));
    if (next !== r.exposure) {
      app.autoExposure = next;
      requestFrame();
    }
  }
  showNotes();
  app.frames++;
}

/** Says in the status line when the frame differs from what the scene asks: fewer samples
 * (the GPU's MAX_SAMPLES is lower, or it cannot draw that many), shadow maps for
 * `shadows = "ray"` (rays are the CPU reference's) or smaller maps; and when that stops. */
function showNotes() {
  const { asked, drawn, max } = app.renderer.samples;
  const samples = drawn !== asked ? `${asked} samples asked, ${drawn} drawn (MAX_SAMPLES ${max})` : '';
  const r = app.renderer;
  const exposure = TERM_VIEWS.includes(app.ui.view) && r.exposure !== 1 ? `${app.ui.view} shown ×${Number(r.exposure.toPrecision(3))}` : '';
  const note = [samples, r.shadowFrame.note, exposure].filter(Boolean).join('; ');
  if (note === app.frameNote) return;
  app.frameNote = note;
  status(note || `${drawn} sample${drawn === 1 ? '' : 's'}`);
}

/** Gives the canvas the image's size and shows it fitted to the view box. */
function resize() {
  const c = app.renderer.canvas;
  const { width, height } = app.scene.render;
  if (c.width !== width || c.height !== height) {
    c.width = width;
    c.height = height;
  }
  fitCanvas(c, document.getElementById('view-box'));
  showSplitLabels();
}

/** Side by side: the three labels and the dividers between them, each over its third (the
 * image's columns of splitColumns). */
function showSplitLabels() {
  const labels = document.getElementById('split-labels');
  labels.hidden = !app.ui.split;
  if (!app.ui.split) return;
  const c = app.renderer.canvas;
  coverCanvas(labels, c);
  [...labels.children].forEach((span, i) => {
    const [x0, x1] = splitColumns(c.width, i);
    Object.assign(span.style, { left: `${(100 * x0) / c.width}%`, width: `${(100 * (x1 - x0)) / c.width}%` });
  });
}

/** With "size follows the window", makes the image the view box's size in device pixels. */
function followBox() {
  if (!app.ui.fit || !app.scene) return;
  const [width, height] = boxImageSize(document.getElementById('view-box'));
  const r = app.scene.render;
  if (r.width === width && r.height === height) return;
  Object.assign(r, { width, height });
  refreshAll();
  changed();
}
app.followBox = followBox;

let hashTimer = null;
/** Called after every change: redraw, load what is missing, update the URL (debounced). */
function changed() {
  fetching.failed.clear();
  loadMeshes();
  requestFrame();
  clearTimeout(hashTimer);
  hashTimer = setTimeout(() => history.replaceState(null, '', encodeHash(app)), 250);
}
app.changed = changed;

/** Resolves once every mesh is loaded and a frame after the last change is drawn. */
app.settle = async () => {
  for (let i = 0; i < 600 && (app.pending > 0 || app.scheduler.busy); i++) {
    await new Promise((r) => setTimeout(r, 10));
  }
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  return app.frames;
};

/** The scene exactly as the CPU should render the current (single) view. */
app.cpuScene = () => {
  const s = structuredClone(app.scene);
  s.render.width = app.renderer.canvas.width;
  s.render.height = app.renderer.canvas.height;
  return s;
};

/** Renders the current view on the CPU and compares it with a fresh WebGL frame. */
app.reference = async () => {
  status('rendering on the CPU…');
  // As the CPU writes the image: one view, term images at their own brightness.
  app.renderer.exposure = 1;
  drawFrame(app.renderer, app.scene, { ...app.ui, split: false });
  const glImage = readImage(app.renderer);
  requestFrame();
  try {
    app.lastReference = await compare(app.cpuScene(), app.ui.view, glImage, document.getElementById('reference'));
    status(`PSNR ${app.lastReference.psnr.toFixed(2)} dB`);
  } catch (e) {
    status(e.message);
  }
  return app.lastReference;
};

app.exportToml = async () => {
  app.lastToml = await toToml(app.cpuScene());
  download(new Blob([app.lastToml], { type: 'application/toml' }), 'scene.toml');
  return app.lastToml;
};

/** The canvas pixels as ImageData (row 0 at the top). */
app.readImage = () => readImage(app.renderer);

app.savePng = () => app.renderer.canvas.toBlob((b) => download(b, 'phong-view.png'));

function download(blob, name) {
  const a = Object.assign(document.createElement('a'), { href: URL.createObjectURL(blob), download: name });
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

/** `bytes` in MiB, as the server's messages say it. */
const mib = (bytes) => `${Number((bytes / 2 ** 20).toFixed(1))} MiB`;

/** The mesh files the page opens, by extension; the others go with them (MTL, textures,
 * glTF buffers). */
const MESH_FILE = /\.(obj|ply|stl|gltf|glb)$/i;

/** Uploads a mesh file, with the files it names when several are picked or dropped together
 * (an OBJ with its MTL and textures keeps its materials), makes it the selected object's model
 * and frames it. A set larger than the server takes is refused here, before it is sent. */
app.openFiles = async (list) => {
  const files = [...list];
  const meshes = files.filter((f) => MESH_FILE.test(f.name));
  if (meshes.length === 0) {
    status(`no mesh file among ${files.map((f) => f.name).join(', ')}: open an OBJ, PLY, STL, glTF or GLB`, true);
    return;
  }
  const file = meshes[0];
  const size = files.reduce((sum, f) => sum + f.size, 0);
  const limit = app.limits.upload_bytes;
  if (size > limit) {
    const what = files.length > 1 ? `these ${files.length} files are larger together` : `${file.name} is larger`;
    status(`${what} than the ${mib(limit)} the server takes (${size} bytes): not sent`, true);
    return;
  }
  const taken = app.scene.objects.some((o) => o.mesh === file.name);
  const name = taken ? `upload-${file.name}` : file.name;
  status(`uploading ${files.map((f) => f.name).join(', ')}…`);
  try {
    const mesh = files.length === 1
      ? await uploadMesh(file.name, await file.arrayBuffer())
      : await uploadMeshSet(file.name, await Promise.all(files.map(async (f) => [f.name, await f.arrayBuffer()])));
    app.renderer.addMesh(`mesh:${name}`, mesh);
    if (!app.uploads.includes(name)) app.uploads.push(name);
    const o = app.scene.objects[app.ui.object];
    delete o.primitive;
    delete o.resolution;
    delete o.simplify;
    o.mesh = name;
    frameObject(app, o, mesh);
    const others = meshes.length > 1 ? ` (the other mesh files were not opened: ${meshes.slice(1).map((f) => f.name).join(', ')})` : '';
    const materials = mesh.materials.length ? `, ${mesh.materials.length} material${mesh.materials.length === 1 ? '' : 's'}` : '';
    status(`opened ${name}: ${mesh.indices.length / 3} triangles${materials}${others}`);
  } catch (e) {
    status(e.message, true);
  }
  app.refresh();
  changed();
};

async function main() {
  const canvas = document.getElementById('gl');
  app.renderer = new Renderer(canvas);
  app.scheduler = new FrameScheduler(app.renderer.gl, frame);
  app.limits = await fetchLimits();
  document.getElementById('upload-limit').textContent = mib(app.limits.upload_bytes);
  const [vert, frag] = await Promise.all(['/phong.vert', '/phong.frag'].map(async (u) => (await fetch(u)).text()));
  setUpEditor({
    shipped: { vert, frag },
    compile: (v, f) => app.renderer.setShaders(v, f),
    status,
    compiled: (failure) => {
      app.shaderError = failure ? failure.message : null;
      requestFrame();
    },
  });
  const gl = app.renderer.gl;
  const maxSide = Math.min(MAX_SIDE, gl.getParameter(gl.MAX_RENDERBUFFER_SIZE), ...gl.getParameter(gl.MAX_VIEWPORT_DIMS));
  const sides = { views: VIEWS, minSide: MIN_SIDE, maxSide };
  const opened = await openState(location.hash, sides);
  app.scene = opened.scene;
  app.ui = opened.ui;
  app.refresh = buildPanels(app, { SHADINGS, VIEWS, SAMPLE_COUNTS, buildLights });
  attachControls(canvas, () => app.scene.camera, changed);
  watchBox(document.getElementById('view-box'), () => {
    fitCanvas(canvas, document.getElementById('view-box'));
    showSplitLabels();
    followBox();
  });
  canvas.addEventListener('dragover', (e) => e.preventDefault());
  canvas.addEventListener('drop', (e) => {
    e.preventDefault();
    if (e.dataTransfer.files.length) app.openFiles(e.dataTransfer.files);
  });
  document.getElementById('open-mesh').addEventListener('change', (e) => {
    if (e.target.files.length) app.openFiles(e.target.files);
  });
  // A link pasted into the address bar: opened like the first one, but a state that is
  // refused leaves the page as it is (and says why).
  window.addEventListener('hashchange', async () => {
    const next = await openState(location.hash, sides);
    if (!next.refused) {
      Object.assign(app, { scene: next.scene, ui: next.ui });
      app.refresh();
      changed();
    }
    status(next.messages.join('; ') || 'ready', next.refused);
  });
  changed();
  app.ready = true;
  app.openMessages = opened.messages;
  status(opened.messages.join('; ') || 'ready', opened.refused);
}

main().catch((e) => status(`error: ${e.message}`));
