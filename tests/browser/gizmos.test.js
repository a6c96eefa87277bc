// The light gizmos in headless Chromium: drawn over the image where the lights are (and nowhere
// else), never in what is read back, compared or saved; grabbed by a press near a handle, a
// drag moves a point light in the plane through it parallel to the image plane (to where the
// pointer puts it, computed here from the camera alone), turns a spot's aim and a directional
// light; the panel and the hash follow; a press away from every handle still orbits.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene } from './harness.js';

let server;
let chrome;
let page;
let errors;

/** The gizmo sizes the viewer draws (gizmoshapes.js, gizmodrag.js): a position mark's half
 * side and how near a press grabs (CSS pixels), the spot's line and the directional arrow as a
 * share of the camera's distance to its target, the arrow's tip short of the centre by a share
 * of that. */
const MARK = 6;
const GRAB = 8;
const REACH = 0.3;
const TIP = 0.2;
/** How far a dragged light may be from where this file computes it (world units; the scene
 * is some 10 units across, so this is far below a pixel). */
const TOLERANCE = 1e-3;

before(async () => {
  server = await startServer();
  chrome = await launch();
  const scene = await smallDefaultScene(server.url);
  Object.assign(scene.render, { samples: 1, shadows: 'none' });
  // The image is the view box's size in device pixels: one image pixel per CSS pixel.
  ({ page, errors } = await openPage(chrome.browser, server.url, hashFor(scene, { fit: true })));
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

const sub = (a, b) => a.map((v, k) => v - b[k]);
const add = (a, b) => a.map((v, k) => v + b[k]);
const scale = (a, s) => a.map((v) => v * s);
const dot = (a, b) => a.reduce((sum, v, k) => sum + v * b[k], 0);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const unit = (a) => scale(a, 1 / Math.hypot(...a));

/** The camera's frame: eye, forward f, right s, up u, tan of half the vertical field. */
function frameOf(camera) {
  const f = unit(sub(camera.target, camera.position));
  const s = unit(cross(f, camera.up));
  return { eye: camera.position, f, s, u: cross(s, f), tan: Math.tan((camera.fov_y * Math.PI) / 360) };
}

/** Where world point `p` is seen in a view `w` × `h` (pixels from the top left). */
function projectTo(camera, w, h, p) {
  const { eye, f, s, u, tan } = frameOf(camera);
  const d = sub(p, eye);
  const z = dot(d, f);
  return [(w / 2) * (1 + dot(d, s) / (z * tan * (w / h))), (h / 2) * (1 - dot(d, u) / (z * tan))];
}

/** The point at the depth of `on` (along the view axis) that is seen at `q` in a view `w` × `h`. */
function pointSeenAt(camera, w, h, q, on) {
  const { eye, f, s, u, tan } = frameOf(camera);
  const z = dot(sub(on, eye), f);
  const x = ((2 * q[0]) / w - 1) * z * tan * (w / h);
  const y = (1 - (2 * q[1]) / h) * z * tan;
  return add(add(eye, scale(f, z)), add(scale(s, x), scale(u, y)));
}

/** The page's state: the camera, the lights, the canvas's box on the page and its pixels. */
const state = () => page.evaluate(() => {
  const app = window.phongViewer;
  const r = document.getElementById('gl').getBoundingClientRect();
  return { camera: structuredClone(app.scene.camera), lights: structuredClone(app.scene.lights),
    rect: { left: r.left, top: r.top, width: r.width, height: r.height } };
});

/** Gives the scene these lights and shows or hides the gizmos; waits for the frame. */
async function setLights(lights, gizmos = true) {
  await page.evaluate(([l, g]) => {
    const app = window.phongViewer;
    app.scene.lights = l;
    app.ui.gizmos = g;
    app.refresh();
    app.changed();
  }, [lights, gizmos]);
  await settle(page);
}

/** Drags with the left button from page point `from` to `from + by` (whole CSS pixels). */
async function drag(from, by) {
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  await page.mouse.move(from[0] + by[0] / 2, from[1] + by[1] / 2);
  await page.mouse.move(from[0] + by[0], from[1] + by[1]);
  await page.mouse.up();
  await settle(page);
}

/** The state in the page's URL hash once it has caught up with `want` (a predicate). */
async function hashState(want) {
  await page.waitForFunction(() => window.phongViewer && location.hash.startsWith('#v='));
  for (let i = 0; i < 100; i++) {
    const hash = await page.evaluate(() => location.hash);
    const s = JSON.parse(Buffer.from(hash.slice(3), 'base64url').toString());
    if (want(s)) return s;
    await new Promise((r) => setTimeout(r, 50));
  }
  throw new Error('the hash never showed the new state');
}

const near = (a, b, tol, what) => a.forEach((v, k) => assert.ok(Math.abs(v - b[k]) <= tol, `${what}: ${a} vs ${b}`));
const POINT = { type: 'point', position: [1.5, 3.5, 2], color: [1, 0.5, 0.2], intensity: 1, attenuation: { model: 'window', radius: 20 } };

test('a point light\'s mark is drawn at its projected position, and nothing else is', async () => {
  await setLights([POINT]);
  const { camera, rect } = await state();
  const diff = await page.evaluate(async () => {
    const app = window.phongViewer;
    const shown = app.readShown();
    app.ui.gizmos = false;
    app.overlayChanged();
    await app.settle();
    const plain = app.readShown();
    app.ui.gizmos = true;
    app.overlayChanged();
    await app.settle();
    const px = [];
    for (let i = 0; i < shown.data.length; i += 4) {
      if ([0, 1, 2].some((c) => shown.data[i + c] !== plain.data[i + c])) px.push([(i / 4) % shown.width, Math.floor(i / 4 / shown.width)]);
    }
    return { px, size: [shown.width, shown.height] };
  });
  const [w, h] = diff.size;
  assert.ok(Math.abs(w - rect.width) <= 1, `image ${w} wide, shown ${rect.width}`);
  const [cx, cy] = projectTo(camera, w, h, POINT.position);
  // The mark: a square outline MARK from the light with a one-pixel dark rim either side.
  const reach = MARK + 2;
  const outside = diff.px.filter(([x, y]) => Math.max(Math.abs(x + 0.5 - cx), Math.abs(y + 0.5 - cy)) > reach);
  assert.deepEqual(outside, [], `pixels changed beyond the mark at ${cx}, ${cy}`);
  assert.ok(diff.px.length >= 4 * 2 * MARK, `only ${diff.px.length} pixels drawn`);
  const xs = diff.px.map(([x]) => x + 0.5);
  const ys = diff.px.map(([, y]) => y + 0.5);
  const centre = [(Math.min(...xs) + Math.max(...xs)) / 2, (Math.min(...ys) + Math.max(...ys)) / 2];
  near(centre, [cx, cy], 1.5, 'the mark\'s centre');
});

test('what is read back, compared and saved has no gizmo', async () => {
  const same = await page.evaluate(async () => {
    const app = window.phongViewer;
    const image = app.readImage();
    const png = await createImageBitmap(await app.pngBlob(), { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
    const c = new OffscreenCanvas(png.width, png.height);
    const g = c.getContext('2d');
    g.drawImage(png, 0, 0);
    const saved = g.getImageData(0, 0, png.width, png.height);
    app.ui.gizmos = false;
    app.overlayChanged();
    await app.settle();
    const plain = app.readShown();
    const hidden = app.readImage();
    app.ui.gizmos = true;
    app.overlayChanged();
    await app.settle();
    const shown = app.readShown();
    const eq = (a, b) => a.width === b.width && a.data.every((v, i) => v === b.data[i]);
    return { saved: eq(saved, image), canvas: eq(plain, image), hidden: eq(hidden, image), drawn: !eq(shown, image) };
  });
  assert.deepEqual(same, { saved: true, canvas: true, hidden: true, drawn: true });
});

test('dragging a point light\'s mark moves the light under the pointer; the panel and the hash follow', async () => {
  await setLights([POINT]);
  const { camera, rect } = await state();
  const at = projectTo(camera, rect.width, rect.height, POINT.position);
  // Pressed a few pixels off the light: the light keeps that offset from the pointer.
  const from = [Math.round(rect.left + at[0]) + 3, Math.round(rect.top + at[1]) - 2];
  await page.mouse.move(from[0], from[1]);
  assert.equal(await page.evaluate(() => document.getElementById('gl').style.cursor), 'grab');
  const by = [-60, 35];
  await drag(from, by);
  const want = pointSeenAt(camera, rect.width, rect.height, add(at, by), POINT.position);
  const now = await state();
  near(now.lights[0].position, want, TOLERANCE, 'the light');
  near(now.camera.position, camera.position, 0, 'the camera (it must not orbit)');
  const panel = await page.evaluate(() => ['x', 'y', 'z'].map((a) => ({
    out: document.querySelector(`output[for=light0-pos-${a}]`).value, slider: document.getElementById(`light0-pos-${a}`).value })));
  panel.forEach(({ out, slider }, k) => {
    assert.ok(Math.abs(parseFloat(out) - want[k]) <= 0.0005 + 1e-9, `panel ${out} for ${want[k]}`);
    assert.ok(Math.abs(parseFloat(slider) - want[k]) <= 0.005 + 1e-9, `slider ${slider} for ${want[k]}`);
  });
  const hashed = await hashState((s) => s.scene.lights[0].position[0] !== POINT.position[0]);
  assert.deepEqual(hashed.scene.lights[0].position, now.lights[0].position);
});

test('dragging a spot\'s aim and a directional arrow\'s tip turns them', async () => {
  const spot = { type: 'spot', position: [-2, 4, 2], direction: [0.3, -1, -0.2], inner_angle: 20, outer_angle: 30,
    color: [0.4, 0.8, 1], intensity: 1, attenuation: { model: 'window', radius: 20 } };
  const sun = { type: 'directional', direction: [-0.5, -1, -0.4], color: [1, 1, 0.6], intensity: 0.5 };
  await setLights([spot, sun]);
  const { camera, rect } = await state();
  const reach = REACH * Math.hypot(...sub(camera.position, camera.target));
  const aim = add(spot.position, scale(unit(spot.direction), reach));
  const tip = sub(camera.target, scale(unit(sun.direction), reach * TIP));
  const handles = [spot.position, aim, tip, sub(camera.target, scale(unit(sun.direction), reach))]
    .map((p) => projectTo(camera, rect.width, rect.height, p));
  for (const [k, h] of [[1, handles[1]], [2, handles[2]]]) {
    const others = handles.filter((_, j) => j !== k);
    assert.ok(others.every((o) => Math.hypot(o[0] - h[0], o[1] - h[1]) > 2 * GRAB), `handle ${k} is apart from the others`);
  }
  const by = [25, 30];
  await drag([Math.round(rect.left + handles[1][0]), Math.round(rect.top + handles[1][1])], by);
  const aimedAt = pointSeenAt(camera, rect.width, rect.height, add(handles[1], by), aim);
  let now = await state();
  near(now.lights[0].direction, unit(sub(aimedAt, spot.position)), TOLERANCE, 'the spot\'s direction');
  near(now.lights[0].position, spot.position, 0, 'the spot\'s position');
  await drag([Math.round(rect.left + handles[2][0]), Math.round(rect.top + handles[2][1])], [-20, -15]);
  const tipAt = pointSeenAt(camera, rect.width, rect.height, add(handles[2], [-20, -15]), tip);
  now = await state();
  near(now.lights[1].direction, unit(sub(camera.target, tipAt)), TOLERANCE, 'the directional light\'s direction');
  const dir = await page.evaluate(() => ['x', 'y', 'z'].map((a) => document.querySelector(`output[for=light1-dir-${a}]`).value));
  dir.forEach((out, k) => assert.ok(Math.abs(parseFloat(out) - now.lights[1].direction[k]) <= 0.0005 + 1e-9, `panel ${out}`));
  near(now.camera.position, camera.position, 0, 'the camera');
});

test('a drag that starts away from every gizmo orbits the camera', async () => {
  await setLights([POINT]);
  const { camera, rect, lights } = await state();
  const mark = projectTo(camera, rect.width, rect.height, POINT.position);
  const from = [20, rect.height - 20];
  assert.ok(Math.hypot(from[0] - mark[0], from[1] - mark[1]) > 4 * GRAB);
  await drag([rect.left + from[0], rect.top + from[1]], [40, 0]);
  const now = await state();
  assert.ok(Math.hypot(...sub(now.camera.position, camera.position)) > 0.1, 'the camera did not orbit');
  assert.deepEqual(now.lights, lights);
  assert.deepEqual(errors, []);
});
