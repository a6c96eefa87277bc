// A link's state checked before the page builds on it, in headless Chromium: a scene the
// scene rules refuse, or a hash that cannot be read, opens the default scene and says why in
// the status line (the server's message, the CLI's); a scene that passes is opened with every
// key filled in (and the CLI's warnings); image sizes are clamped to what the viewer draws;
// the page's own settings are made valid. None of it leaves a console error.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage } from './harness.js';

let server;
let chrome;
let defaultScene;

before(async () => {
  server = await startServer();
  chrome = await launch();
  defaultScene = await (await fetch(`${server.url}api/scene`)).json();
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

const hashOf = (state) => `#v=${Buffer.from(JSON.stringify(state)).toString('base64url')}`;

/** What the server's scene check says of `scene` (the page must show exactly this). */
async function refusal(scene) {
  // Posted as the page posts it (one key a line, so the message's line and column help).
  const res = await fetch(`${server.url}api/check`, { method: 'POST', body: JSON.stringify(scene, null, 1) });
  const verdict = await res.json();
  assert.ok(verdict.error, `the server passes ${JSON.stringify(scene).slice(0, 80)}`);
  return verdict.error.trim();
}

/** Opens the page on `hash`; resolves with its status line, scene, ui and console errors. */
async function open(hash) {
  const { page, errors } = await openPage(chrome.browser, server.url, hash);
  const shown = await page.evaluate(() => ({
    status: document.getElementById('status').textContent,
    error: document.getElementById('status').classList.contains('error'),
    scene: window.phongViewer.scene,
    ui: window.phongViewer.ui,
    frames: window.phongViewer.frames,
  }));
  await page.close();
  return { ...shown, errors };
}

/** The default scene at a small size, changed by `edit`. */
function small(edit = () => {}) {
  const scene = structuredClone(defaultScene);
  Object.assign(scene.render, { width: 160, height: 90, samples: 1, shadows: 'none' });
  edit(scene);
  return scene;
}

for (const [what, edit] of [
  ['shininess "shiny"', (s) => { s.objects[1].material.shininess = 'shiny'; }],
  ['ka = -5', (s) => { s.objects[1].material.ka = -5; }],
  ['a light of no known type', (s) => { s.lights[0].type = 'laser'; }],
  ['a mesh the server does not have', (s) => { s.objects[0] = { mesh: '/etc/passwd' }; }],
]) {
  test(`a link whose scene has ${what} opens the default scene and says the CLI's message`, async () => {
    const scene = small(edit);
    const message = await refusal(scene);
    const shown = await open(hashOf({ scene, ui: {} }));
    assert.deepEqual(shown.errors, []);
    assert.ok(shown.status.includes(message), `status "${shown.status}" lacks "${message}"`);
    assert.match(shown.status, /refused/);
    assert.ok(shown.error, 'the status line is not marked as an error');
    assert.deepEqual(shown.scene, defaultScene);
    assert.ok(shown.frames > 0);
  });
}

test('a link whose hash cannot be read opens the default scene and says so', async () => {
  for (const hash of ['#v=***', '#v=bm90IGpzb24', hashOf({ ui: {} }), hashOf({ scene: [1, 2] })]) {
    const shown = await open(hash);
    assert.deepEqual(shown.errors, [], hash);
    assert.match(shown.status, /the link's state cannot be read \(.+\): the default scene is shown/, hash);
    assert.deepEqual(shown.scene, defaultScene, hash);
  }
});

test('{scene: {}} opens an empty scene with every key filled in and the CLI\'s warnings', async () => {
  const shown = await open(hashOf({ scene: {} }));
  assert.deepEqual(shown.errors, []);
  assert.match(shown.status, /has no lights: only the ambient term lights the image/);
  assert.match(shown.status, /has no objects: the image is the background only/);
  assert.equal(typeof shown.scene.render.width, 'number');
  assert.equal(typeof shown.scene.camera.fov_y, 'number');
  assert.deepEqual([shown.scene.lights, shown.scene.objects], [[], []]);
  assert.ok(shown.frames > 0);
});

test('a scene without lights opens, drawn, with the CLI\'s warning', async () => {
  const scene = small((s) => { delete s.lights; });
  const shown = await open(hashOf({ scene, ui: { view: 'diffuse' } }));
  assert.deepEqual(shown.errors, []);
  assert.match(shown.status, /has no lights/);
  assert.equal(shown.error, false);
  assert.deepEqual(shown.scene.lights, []);
  assert.equal(shown.scene.objects.length, defaultScene.objects.length);
  assert.equal(shown.ui.view, 'diffuse');
});

test('a 100000 x 100000 image is clamped to the viewer\'s largest side, and said', async () => {
  // One plain sphere, so that the clamped image is cheap to draw.
  const scene = { render: { width: 100000, height: 100000, samples: 1 }, objects: [{ primitive: 'sphere', resolution: 8 }] };
  const shown = await open(hashOf({ scene }));
  assert.deepEqual(shown.errors, []);
  const side = Math.min(shown.scene.render.width, shown.scene.render.height);
  assert.ok(side <= 4096 && side >= 16, `${shown.scene.render.width}x${shown.scene.render.height}`);
  assert.equal(shown.scene.render.width, shown.scene.render.height);
  assert.match(shown.status, new RegExp(`render\\.width 100000 is outside the viewer's \\[16, ${side}\\]: ${side}`));
});

test('the page\'s own settings from a link are made valid', async () => {
  const scene = small();
  const shown = await open(hashOf({ scene, ui: { view: 'bogus', object: 99, split: 'yes', wire: true } }));
  assert.deepEqual(shown.errors, []);
  assert.deepEqual([shown.ui.view, shown.ui.object, shown.ui.split, shown.ui.wire], ['final', 0, false, true]);
});
