// Term images in headless Chromium: the linear depth view (the CLI's depth_linear: the
// distance along the view axis from near = black to far = white) against the CPU reference,
// and the exposure and auto-normalise settings of the term images (ambient, diffuse,
// specular), which leave every other image as the CPU writes it.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene, pixels } from './harness.js';

let server;
let chrome;
let page;
let errors;

before(async () => {
  server = await startServer();
  chrome = await launch();
  const scene = await smallDefaultScene(server.url, 320, 180);
  scene.render.samples = 1;
  ({ page, errors } = await openPage(chrome.browser, server.url, hashFor(scene)));
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

/** Sets the page's settings `ui` and waits for the frames they ask for. */
async function show(ui) {
  await page.evaluate((u) => {
    Object.assign(window.phongViewer.ui, u);
    window.phongViewer.refresh();
    window.phongViewer.changed();
  }, ui);
  await settle(page);
  return pixels(page);
}

/** Mean of the red channel over the pixels where `mask(i)` holds. */
function meanRed(img, mask = () => true) {
  let sum = 0;
  let n = 0;
  for (let i = 0; i < img.w * img.h; i++) {
    if (!mask(i)) continue;
    sum += img.data[i * 4];
    n++;
  }
  return sum / n;
}

test('the linear depth view matches the CPU\'s depth_linear and is no near-white window depth', async () => {
  // The camera's planes tight around the scene, so the gradient spans the image.
  await page.evaluate(() => {
    const c = window.phongViewer.scene.camera;
    Object.assign(c, { near: 4, far: 20 });
  });
  const depth = await show({ view: 'depth' });
  const linear = await show({ view: 'depth_linear' });
  const drawn = (i) => depth.data[i * 4] < 255;
  const windowMean = meanRed(depth, drawn);
  const linearMean = meanRed(linear, drawn);
  console.log(`mean grey where drawn: window depth ${windowMean.toFixed(1)}, linear depth ${linearMean.toFixed(1)}`);
  assert.ok(linearMean < windowMean - 40, `linear ${linearMean} vs window ${windowMean}`);
  const ref = await page.evaluate(async () => (await window.phongViewer.reference()).psnr);
  console.log(`depth_linear WebGL vs CPU (default scene, 320x180, near 4, far 20): ${ref.toFixed(2)} dB`);
  assert.ok(ref >= 35, `PSNR ${ref}`);
});

test('exposure brightens the term images by its stops, and no other image', async () => {
  await page.evaluate(() => window.phongViewer.scene.camera && Object.assign(window.phongViewer.scene.camera, { near: 0.1, far: 100 }));
  const base = await show({ view: 'ambient', exposure: 0, normalize: false });
  const brighter = await show({ view: 'ambient', exposure: 2 });
  // Where the ambient image is lit and stays unclipped, 4× (within the rounding of both).
  const bg = [base.data[0], base.data[1], base.data[2]];
  let checked = 0;
  const wrong = [];
  for (let i = 0; i < base.w * base.h; i++) {
    const v = base.data[i * 4];
    if (v === bg[0] || v < 8 || v * 4 > 250) continue;
    checked++;
    if (Math.abs(brighter.data[i * 4] - v * 4) > 3) wrong.push(`${i}: ${v} -> ${brighter.data[i * 4]}`);
  }
  assert.ok(checked > 1000, `${checked} pixels compared`);
  assert.deepEqual(wrong.slice(0, 5), []);
  assert.match(await page.textContent('#status'), /ambient shown ×4/);
  // The final image ignores it.
  const final0 = await show({ view: 'final', exposure: 0 });
  const final2 = await show({ view: 'final', exposure: 2 });
  assert.ok(final0.data.equals(final2.data));
  // The CPU reference of a term compares the image as the CPU writes it.
  await show({ view: 'ambient', exposure: 2 });
  const ref = await page.evaluate(async () => (await window.phongViewer.reference()).psnr);
  assert.ok(ref >= 35, `ambient PSNR with exposure set: ${ref}`);
});

test('auto-normalise makes the brightest pixel of a term image just white', async () => {
  const base = await show({ view: 'ambient', exposure: 0, normalize: false });
  const bg = [base.data[0], base.data[1], base.data[2]];
  const brightestOf = (img) => {
    let m = 0;
    for (let i = 0; i < img.w * img.h; i++) {
      const px = [img.data[i * 4], img.data[i * 4 + 1], img.data[i * 4 + 2]];
      if (px.every((c, k) => Math.abs(c - bg[k]) <= 1)) continue;
      m = Math.max(m, ...px);
    }
    return m;
  };
  const before = brightestOf(base);
  assert.ok(before < 128, `the ambient image is already bright: ${before}`);
  for (const view of ['ambient', 'specular', 'diffuse']) {
    const img = await show({ view, normalize: true });
    const max = brightestOf(img);
    assert.ok(max >= 245 && max <= 254, `${view}: brightest ${max} after auto-normalise`);
  }
  await show({ view: 'final', normalize: false });
  assert.deepEqual(errors, []);
});
