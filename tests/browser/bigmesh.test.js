// A mesh of 1.2 million triangles (the shared bunny_1m.ply) in headless Chromium: opening it
// (the page's "open mesh": uploaded, decoded, uploaded to the GPU, framed, drawn) and switching
// it to flat shading never hold the page's thread for longer than MAX_TASK at a time
// (PerformanceObserver long tasks: the file is sent as it lies, decoding and building the
// buffers run in mesh-worker.js, GL uploads go a piece per task, frames are shown once the GPU
// has drawn them); its wireframe is declined with a message (gl.js's WIRE_MAX_TRIANGLES) and
// the image left as without it. The page's own start (a sphere) is printed beside.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene, pixels } from './harness.js';

// The shared meshes, found by the one helper (`phong-testdata`, run by scripts/browser_test.sh,
// which passes the folder on); the tests that need them are skipped, and say so, without them.
const MESHES = process.env.PHONG_MESHES && existsSync(process.env.PHONG_MESHES) ? process.env.PHONG_MESHES : null;
const skip = MESHES ? false : 'needs the shared meshes (PHONG_MESHES)';
/** The longest task allowed on the page's thread (ms). */
const MAX_TASK = 200;

let server;
let chrome;
let page;
let errors;

before(async () => {
  if (!MESHES) return;
  server = await startServer();
  chrome = await launch();
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

/** The page's long tasks so far ([{start, duration}] in ms), from its buffered entries. */
const longTasks = () => page.evaluate(() => new Promise((resolve) => {
  const tasks = [];
  const observer = new PerformanceObserver((list) => {
    for (const e of list.getEntries()) tasks.push({ start: Math.round(e.startTime), duration: Math.round(e.duration) });
  });
  observer.observe({ type: 'longtask', buffered: true });
  // Buffered entries come in the observer's first callback, a task after observe().
  setTimeout(() => {
    observer.disconnect();
    resolve(tasks);
  }, 100);
}));

/** Asserts that no task since `from` (ms, page time) took over MAX_TASK; prints the longest. */
async function assertNoLongTask(what, from = 0) {
  const tasks = (await longTasks()).filter((t) => t.start >= from);
  const longest = tasks.reduce((m, t) => Math.max(m, t.duration), 0);
  console.log(`bunny_1m, ${what}: ${tasks.length} tasks over 50 ms, the longest ${longest} ms`);
  assert.ok(longest <= MAX_TASK, `${what}: a task of ${longest} ms (${JSON.stringify(tasks)})`);
}

const now = () => page.evaluate(() => performance.now());

/** Puts the file at `path` in the page as `window.testFile` (a File), fetched from a route this
 * file answers: what the page does with a picked file is measured, not how the test hands it
 * over (playwright's setInputFiles decodes the whole file in one of the page's tasks). */
async function fileInPage(path) {
  const name = path.split('/').pop();
  await page.route('**/test-file', (route) => route.fulfill({ body: readFileSync(path), contentType: 'application/octet-stream' }));
  await page.evaluate(async (n) => {
    window.testFile = new File([await (await fetch('/test-file')).blob()], n);
  }, name);
  await page.unroute('**/test-file');
}

test('opening bunny_1m holds the page for no more than 200 ms at a time', { skip }, async () => {
  // Small and one sample: the GPU's time per frame is not what is measured. One object, so
  // that the wireframe test sees only the bunny's.
  const scene = await smallDefaultScene(server.url, 160, 120);
  Object.assign(scene.render, { samples: 1, shadows: 'none' });
  scene.objects = [scene.objects.find((o) => o.primitive === 'sphere')];
  ({ page, errors } = await openPage(chrome.browser, server.url, hashFor(scene)));
  const start = await longTasks();
  console.log(`the page's start (a sphere): ${start.length} tasks over 50 ms, the longest ${Math.max(0, ...start.map((t) => t.duration))} ms`);
  await fileInPage(join(MESHES, 'bunny_1m.ply'));
  const from = await now();
  await page.evaluate(() => window.phongViewer.openFiles([window.testFile]));
  await page.waitForFunction(() => /^opened bunny_1m\.ply/.test(document.getElementById('status').textContent), null, { timeout: 120000 });
  await settle(page);
  const triangles = await page.evaluate(() => window.phongViewer.renderer.meshes.get('mesh:bunny_1m.ply').count / 3);
  assert.ok(triangles > 1e6, `${triangles} triangles`);
  // Drawn: the bunny, framed, covers a good part of the image.
  const img = await pixels(page);
  const bg = img.data.subarray(0, 3).join(',');
  let covered = 0;
  for (let i = 0; i < img.data.length; i += 4) if (img.data.subarray(i, i + 3).join(',') !== bg) covered++;
  assert.ok(covered > img.w * img.h * 0.1, `${covered} pixels of the bunny`);
  await assertNoLongTask('opened', from);
});

test('the wireframe of bunny_1m is declined with a message; the image is drawn as without it', { skip }, async () => {
  const without = await pixels(page);
  await page.check('#wire');
  await settle(page);
  const status = await page.textContent('#status');
  assert.match(status, /wireframe not drawn for bunny_1m\.ply \(\d+ triangles\): over 300000 triangles/);
  assert.equal(await page.textContent('label[for=wire]'), 'wireframe (not for meshes over 300000 triangles)');
  assert.deepEqual((await pixels(page)).data, without.data);
  assert.deepEqual(errors, []);
  // Off again (drawn with the next test's frame).
  await page.uncheck('#wire');
});

test('switching bunny_1m to flat shading holds the page for no more than 200 ms at a time', { skip }, async () => {
  const before = await pixels(page);
  const from = await now();
  await page.selectOption('#shading', 'flat');
  await settle(page);
  const after = await pixels(page);
  assert.notDeepEqual(after.data, before.data, 'the flat image is the Phong image');
  await assertNoLongTask('switched to flat', from);
  assert.deepEqual(errors, []);
});
