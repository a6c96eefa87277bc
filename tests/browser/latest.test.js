// Drawing only the latest state, in headless Chromium: slider moves that come faster than
// SwiftShader draws fold into far fewer frames, the last of which is the final state (the
// same pixels as a fresh page opened on it); an object whose simplified mesh is still being
// fetched stays drawn with its old mesh; a run of triangles % moves fetches far fewer meshes
// than moves.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene, pixels } from './harness.js';

let server;
let chrome;

before(async () => {
  server = await startServer();
  chrome = await launch();
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

/** Moves slider `id` through `values` at 20 Hz, as a hand on a slider does: the moves are sent
 * from outside the page (as input is), so they arrive while the page is busy drawing, and
 * wait for it as input does. Resolves with the frames drawn from the first move until the
 * page has settled, and the time that took. */
async function sweep(page, id, values) {
  const f0 = await page.evaluate(async () => {
    await window.phongViewer.settle();
    return window.phongViewer.frames;
  });
  const t0 = Date.now();
  const moves = [];
  for (const v of values) {
    moves.push(page.evaluate(([sliderId, value]) => {
      const el = document.getElementById(sliderId);
      el.value = value;
      el.dispatchEvent(new Event('input'));
    }, [id, v]));
    await new Promise((r) => setTimeout(r, 50));
  }
  await Promise.all(moves);
  const frames = await page.evaluate(async (f) => {
    await window.phongViewer.settle();
    return window.phongViewer.frames - f;
  }, f0);
  return { frames, ms: Date.now() - t0 };
}

test('30 slider moves draw far fewer than 30 frames, the last of them the final state', async () => {
  // The default scene (shadow maps) at 480x270, one sample: a frame that costs several times
  // the spacing of the moves on SwiftShader, so moves arrive while a frame is being drawn.
  const scene = await smallDefaultScene(server.url, 480, 270);
  scene.render.samples = 1;
  const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
  const values = Array.from({ length: 30 }, (_, i) => String((((i * 7) % 30) + 2) / 100));
  const { frames, ms } = await sweep(page, 'ka', values);
  console.log(`30 ka moves at 20 Hz (480x270, 1 sample, shadow maps, SwiftShader): ${frames} frames drawn, ${ms.toFixed(0)} ms to the last`);
  assert.ok(frames <= 15, `${frames} frames drawn for 30 moves`);
  assert.ok(frames >= 1);
  const ka = await page.evaluate(() => window.phongViewer.scene.objects[0].material.ka);
  assert.equal(ka, Number(values[29]));
  // The image shown is the final state's: a fresh page opened on that state draws the same.
  const final = await pixels(page);
  const state = await page.evaluate(() => ({ scene: window.phongViewer.scene, ui: window.phongViewer.ui }));
  const fresh = await openPage(chrome.browser, server.url, hashFor(state.scene, state.ui));
  const freshPixels = await pixels(fresh.page);
  assert.equal(final.w, freshPixels.w);
  assert.ok(final.data.equals(freshPixels.data), 'the last frame drawn is not the final state');
  assert.deepEqual([...errors, ...fresh.errors], []);
  await fresh.page.close();
  await page.close();
});

test('an object stays drawn with its old mesh while its simplified mesh is fetched', async () => {
  const scene = await smallDefaultScene(server.url, 320, 180);
  scene.render.samples = 1;
  const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
  const before = await pixels(page);
  // Hold every simplified mesh until released.
  let release;
  const held = new Promise((r) => (release = r));
  let asked = 0;
  await page.route(/\/api\/primitive\/.*simplify=/, async (route) => {
    asked++;
    await held;
    await route.continue();
  });
  const frames = await page.evaluate(() => window.phongViewer.frames);
  await page.evaluate(() => {
    const el = document.getElementById('simplify');
    el.value = '5';
    el.dispatchEvent(new Event('input'));
  });
  await page.waitForFunction((f) => window.phongViewer.frames > f, frames);
  await page.waitForFunction(() => window.phongViewer.pending > 0);
  // A frame drawn while the mesh is on its way: the old mesh, so the same image as before.
  await page.evaluate(() => window.phongViewer.changed());
  await page.waitForFunction((f) => window.phongViewer.frames > f + 1, frames);
  const during = await pixels(page);
  assert.ok(during.data.equals(before.data), 'the object changed (or vanished) while its new mesh was fetched');
  release();
  await settle(page);
  const after_ = await pixels(page);
  assert.ok(!after_.data.equals(before.data), 'the simplified mesh was never drawn');
  assert.equal(asked, 1);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a run of triangles % moves fetches far fewer meshes than moves, ending on the last', async () => {
  const scene = await smallDefaultScene(server.url, 320, 180);
  scene.render.samples = 1;
  const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
  // The route below holds each simplified mesh back for longer than the spacing of the moves
  // (a big mesh, a busy server), so moves arrive while a fetch is in flight; if each move
  // fetched its own, 30 moves would fetch 30 meshes.
  const urls = [];
  await page.route(/\/api\/primitive\/.*simplify=/, async (route) => {
    urls.push(route.request().url());
    await new Promise((r) => setTimeout(r, 300));
    await route.continue();
  });
  const values = Array.from({ length: 30 }, (_, i) => String(60 - i));
  await sweep(page, 'simplify', values);
  console.log(`30 triangles % moves: ${urls.length} meshes fetched`);
  assert.ok(urls.length <= 10, `${urls.length} fetches for 30 moves`);
  assert.match(urls.at(-1), /simplify=0\.31(&|$)/);
  const drawn = await page.evaluate(() => window.phongViewer.renderer.shown[0]);
  assert.match(drawn, /\|0\.31$/);
  assert.deepEqual(errors, []);
  await page.close();
});
