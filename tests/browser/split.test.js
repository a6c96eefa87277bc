// Side by side in headless Chromium: each third is labelled with its shading, dividers part
// them, and each third frames the selected object (whole, at its centre), whichever it is.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene, pixels } from './harness.js';

let server;
let chrome;
let page;
let errors;
/** Each object's unlit colour: its code in the unlit image. */
const COLOURS = [[0.2, 0.2, 0.2], [1, 0, 0], [0, 1, 0], [0, 0, 1]];

before(async () => {
  server = await startServer();
  chrome = await launch();
  const scene = await smallDefaultScene(server.url, 480, 180);
  Object.assign(scene.render, { samples: 1, shadows: 'none' });
  assert.equal(scene.objects.length, COLOURS.length);
  scene.objects.forEach((o, i) => { o.material = { ...o.material, color: COLOURS[i] }; });
  ({ page, errors } = await openPage(chrome.browser, server.url, hashFor(scene, { view: 'unlit', split: true })));
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

const code = (rgb) => rgb.map((c) => Math.round(c * 255));

test('each third frames the selected object, whole and at its centre', async () => {
  for (const object of [1, 3]) {
    await page.evaluate((k) => {
      window.phongViewer.ui.object = k;
      window.phongViewer.changed();
    }, object);
    await settle(page);
    const img = await pixels(page);
    const want = code(COLOURS[object]).join(',');
    const at = (x, y) => [0, 1, 2].map((c) => img.data[(y * img.w + x) * 4 + c]).join(',');
    for (let third = 0; third < 3; third++) {
      const [x0, x1] = [third * 160, third * 160 + 160];
      assert.equal(at((x0 + x1) >> 1, 90), want, `object ${object}, third ${third}: centre pixel`);
      // Whole: none of it in the outer tenth of the third, or in the top and bottom rows.
      let edge = 0;
      let inside = 0;
      for (let y = 0; y < img.h; y++) {
        for (let x = x0; x < x1; x++) {
          if (at(x, y) !== want) continue;
          if (x < x0 + 16 || x >= x1 - 16 || y === 0 || y === img.h - 1) edge++;
          else inside++;
        }
      }
      assert.equal(edge, 0, `object ${object}, third ${third}: ${edge} of its pixels at the third's edges`);
      assert.ok(inside > 160 * 180 * 0.15, `object ${object}, third ${third}: only ${inside} pixels`);
    }
  }
});

test('the thirds are labelled flat, Gouraud, Phong, with dividers between them', async () => {
  const labels = await page.evaluate(() => {
    const canvas = document.getElementById('gl').getBoundingClientRect();
    return {
      hidden: document.getElementById('split-labels').hidden,
      canvas: [canvas.left, canvas.width],
      spans: [...document.querySelectorAll('#split-labels > span')].map((s) => {
        const r = s.getBoundingClientRect();
        return { text: s.textContent, left: r.left, width: r.width, top: r.top, bottom: r.bottom,
          divider: parseFloat(getComputedStyle(s).borderLeftWidth), visible: r.width > 0 && getComputedStyle(s).visibility !== 'hidden' };
      }),
    };
  });
  assert.equal(labels.hidden, false);
  assert.deepEqual(labels.spans.map((s) => s.text), ['flat', 'Gouraud', 'Phong']);
  const [left, width] = labels.canvas;
  labels.spans.forEach((s, i) => {
    assert.ok(Math.abs(s.left - (left + (i * width) / 3)) <= 1, `label ${s.text} at ${s.left}`);
    assert.ok(Math.abs(s.width - width / 3) <= 1, `label ${s.text} ${s.width} wide`);
    assert.ok(s.visible);
  });
  assert.deepEqual(labels.spans.map((s) => s.divider), [0, 2, 2]);
  // Off when the view is single.
  await page.evaluate(() => {
    window.phongViewer.ui.split = false;
    window.phongViewer.changed();
  });
  await settle(page);
  assert.equal(await page.evaluate(() => document.getElementById('split-labels').hidden), true);
  assert.deepEqual(errors, []);
});
