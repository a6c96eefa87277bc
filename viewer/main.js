// main.js: the page. Loads the scene (from the URL hash, else the server), the meshes (decoded
// and built by mesh-worker.js) and the shaders; builds the panels; draws on demand (when
// something changes, or while auto-rotating); keeps the hash current; CPU reference, PNG save,
// TOML export, mesh upload.

import { fetchLimits, fetchObjectMesh, fetchTexture, renderCpu, toToml, uploadMesh, uploadMeshSet } from './api.js';
import { attachControls, orbit } from './camera.js';
import { Renderer, SAMPLE_COUNTS, SHADINGS, TERM_VIEWS, VIEWS, WIRE_MAX_TRIANGLES, clearColor, drawFrame, frameReady, meshKey,
  present, readCanvas, readImage, splitColumns, wireSkipped } from './gl.js';
import { MeshClient } from './meshclient.js';
import { GizmoLayer } from './gizmos.js';
import { gizmoPointer } from './gizmodrag.js';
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
      .then((bytes) => app.builder.decode(key, bytes))
      .then((decoded) => app.renderer.addMesh(key, decoded))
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

/** What the status line said before it said which buffers are being built; null when it does
 * not say so. */
let beforeBuilding = null;

/** Says in the status line which per-corner buffers a frame waits for (`jobs`, see
 * Renderer.needCorners); with none, puts back what the line said before. */
function sayBuilding(jobs) {
  const line = document.getElementById('status');
  if (jobs.length === 0) {
    if (beforeBuilding) status(beforeBuilding.text, beforeBuilding.error);
    beforeBuilding = null;
    return;
  }
  beforeBuilding ??= { text: line.textContent, error: line.classList.contains('error') };
  status(`building the per-corner buffers of ${jobs.map((j) => `${j.key} (${j.triangles} triangles)`).join(', ')}…`);
}

/** Asks for a frame of the latest state (see frames.js). */
function requestFrame() {
  app.scheduler.request();
}

/** Draws the state as it is now (called by the scheduler); false when nothing was drawn (no
 * scene yet, or buffers it needs are still being built: the canvas keeps the last frame). */
function frame(time) {
  if (!app.scene) return false;
  if (app.ui.rotate) {
    if (app.lastTime !== null) orbit(app.scene.camera, ((time - app.lastTime) / 1000) * 0.5, 0);
    app.lastTime = time;
    requestFrame();
  } else {
    app.lastTime = null;
  }
  resize();
  const r = app.renderer;
  if (!frameReady(r, app.scene, app.ui)) {
    sayBuilding([...r.building.values()]);
    return false;
  }
  sayBuilding([]);
  const normalizing = app.ui.normalize && TERM_VIEWS.includes(app.ui.view);
  r.exposure = frameExposure();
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

/** The factor a frame scales a term image by: auto-normalise's last, or the exposure's stops;
 * the final image is never scaled. */
function frameExposure() {
  if (!TERM_VIEWS.includes(app.ui.view)) return 1;
  return app.ui.normalize ? app.autoExposure : stopsFactor(app.ui.exposure);
}

/** Says in the status line when the frame differs from what the scene asks: fewer samples
 * (the GPU's MAX_SAMPLES is lower, or it cannot draw that many), shadow maps for
 * `shadows = "ray"` (rays are the CPU reference's) or smaller maps; and when that stops. */
function showNotes() {
  const { asked, drawn, max } = app.renderer.samples;
  const samples = drawn !== asked ? `${asked} samples asked, ${drawn} drawn (MAX_SAMPLES ${max})` : '';
  const r = app.renderer;
  const exposure = TERM_VIEWS.includes(app.ui.view) && r.exposure !== 1 ? `${app.ui.view} shown ×${Number(r.exposure.toPrecision(3))}` : '';
  const note = [samples, r.shadowFrame.note, exposure, wireNote()].filter(Boolean).join('; ');
  if (note === app.frameNote) return;
  app.frameNote = note;
  status(note || `${drawn} sample${drawn === 1 ? '' : 's'}`);
}

/** With the wireframe on, which objects are drawn without it and why; the checkbox's label
 * says the same. */
function wireNote() {
  const skipped = app.ui.wire ? wireSkipped(app.renderer, app.scene) : [];
  const note = skipped.length === 0 ? '' : `wireframe not drawn for ${skipped.map((s) => `${s.name} (${s.triangles} triangles)`).join(', ')}: over ${WIRE_MAX_TRIANGLES} triangles`;
  const label = document.querySelector('label[for=wire]');
  label.textContent = skipped.length === 0 ? 'wireframe' : `wireframe (not for meshes over ${WIRE_MAX_TRIANGLES} triangles)`;
  label.title = note;
  return note;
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
/** Updates the URL (debounced). */
function keepHash() {
  clearTimeout(hashTimer);
  hashTimer = setTimeout(() => history.replaceState(null, '', encodeHash(app)), 250);
}

/** Called after every change: redraw, load what is missing, update the URL. */
function changed() {
  fetching.failed.clear();
  loadMeshes();
  requestFrame();
  keepHash();
}
app.changed = changed;

/** Whether the light gizmos are drawn (and can be grabbed): on, and the view single (each
 * third of side by side has a camera of its own). */
const gizmosShown = () => Boolean(app.scene && app.ui.gizmos && !app.ui.split);

/** Called when only what is drawn over the image changed (the gizmos shown or hidden): the
 * last frame is shown again, not redrawn. */
app.overlayChanged = () => {
  app.scheduler.requestPresent();
  keepHash();
};

/** Shows the last frame drawn: its image on the canvas, the gizmos over it. */
function show() {
  present(app.renderer);
  const canvas = app.renderer.canvas;
  if (gizmosShown()) app.gizmos.draw(app.scene, canvas, canvas.getBoundingClientRect().width);
}

/** What the canvas shows (the image with the gizmos over it), as ImageData, row 0 at the top. */
app.readShown = () => readCanvas(app.renderer);

/** Resolves once every mesh is loaded and a frame after the last change is drawn. */
app.settle = async () => {
  for (let i = 0; i < 600 && (app.pending > 0 || app.renderer.building.size > 0 || app.scheduler.busy); i++) {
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
  // Asked first: the server renders while WebGL draws.
  const cpuPng = renderCpu(app.cpuScene(), app.ui.view);
  // As the CPU writes the image: one view, term images at their own brightness.
  const r = app.renderer;
  r.exposure = 1;
  drawFrame(r, app.scene, { ...app.ui, split: false });
  const glImage = readImage(r);
  // The page's frame is this one unless it is side by side or scales a term image: then it is
  // drawn again, else this one is shown.
  if (app.ui.split || frameExposure() !== 1) requestFrame();
  else app.scheduler.requestPresent();
  try {
    app.lastReference = await compare(cpuPng, glImage, document.getElementById('reference'));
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

/** The frame's image as ImageData (row 0 at the top): what is compared and saved, without
 * the gizmos. */
app.readImage = () => readImage(app.renderer);

/** The frame's image as PNG bytes (a Blob): the image alone, never what is drawn over it. */
app.pngBlob = () => {
  const image = readImage(app.renderer);
  const c = new OffscreenCanvas(image.width, image.height);
  c.getContext('2d').putImageData(image, 0, 0);
  return c.convertToBlob({ type: 'image/png' });
};

app.savePng = async () => download(await app.pngBlob(), 'phong-view.png');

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
    const bytes = files.length === 1
      ? await uploadMesh(file.name, file)
      : await uploadMeshSet(file.name, files.map((f) => [f.name, f]));
    const decoded = await app.builder.decode(`mesh:${name}`, bytes);
    await app.renderer.addMesh(`mesh:${name}`, decoded);
    const { mesh } = decoded;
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
  app.builder = new MeshClient();
  // Fetched before the GL context is made: each wait ends a task, so the page's start is cut
  // into tasks that each do one part.
  app.limits = await fetchLimits();
  const [vert, frag] = await Promise.all(['/phong.vert', '/phong.frag'].map(async (u) => (await fetch(u)).text()));
  app.renderer = new Renderer(canvas, app.builder);
  app.renderer.built = (key, error) => {
    if (error) status(`cannot build the buffers of ${key}: ${error.message}`, true);
    requestFrame();
  };
  app.gizmos = new GizmoLayer(app.renderer.gl, (type, source) => app.renderer.compile(type, source));
  app.scheduler = new FrameScheduler(app.renderer.gl, frame, show);
  document.getElementById('upload-limit').textContent = mib(app.limits.upload_bytes);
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
  attachControls(canvas, () => app.scene.camera, changed, gizmoPointer(app, canvas, { shown: gizmosShown, refresh: refreshAll }));
  watchBox(document.getElementById('view-box'), () => {
    fitCanvas(canvas, document.getElementById('view-box'));
    showSplitLabels();
    // The gizmos' marks keep their size in CSS pixels.
    app.scheduler.requestPresent();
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
