// The layout in headless Chromium at 1280×720 and 1920×1080: the whole image stays in the
// window while any control is used (the last light's, the GLSL editor's), the canvas fills the
// space the controls leave, no label or value overflows its cell or wraps, and the groups
// fold. Screenshots go to $PHONG_SCREENSHOTS, else to a temporary folder.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene } from './harness.js';

let server;
let chrome;
const shots = process.env.PHONG_SCREENSHOTS || mkdtempSync(join(tmpdir(), 'phong-layout-'));

before(async () => {
  mkdirSync(shots, { recursive: true });
  server = await startServer();
  chrome = await launch();
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

/** The rectangle of `selector` and whether it lies wholly inside the viewport. */
function inView(page, selector) {
  return page.evaluate((sel) => {
    const r = document.querySelector(sel).getBoundingClientRect();
    const inside = r.left >= 0 && r.top >= 0 && r.right <= window.innerWidth && r.bottom <= window.innerHeight;
    return { left: r.left, top: r.top, right: r.right, bottom: r.bottom, width: r.width, height: r.height, inside };
  }, selector);
}

/** Labels and values of the control rows that overflow their cell or take more than a line. */
function overflowing(page) {
  return page.evaluate(() => [...document.querySelectorAll('#panels .row > label, #panels .row > output')]
    .filter((el) => el.offsetParent !== null)
    .filter((el) => {
      const lineHeight = parseFloat(getComputedStyle(el).lineHeight) || 18;
      return el.scrollWidth > el.clientWidth + 1 || el.getBoundingClientRect().height > lineHeight * 1.5;
    })
    .map((el) => `${el.htmlFor || el.parentElement.querySelector('input, select')?.id}: "${el.textContent}"`));
}

for (const [width, height] of [[1280, 720], [1920, 1080]]) {
  test(`at ${width}x${height} the image stays in view while every control is used`, async () => {
    // Three lights, so that the last one's controls are well below the first screenful.
    const scene = await smallDefaultScene(server.url, 960, 540);
    scene.lights.push({ ...scene.lights[0], type: 'spot', direction: [0, -1, 0], inner_angle: 20, outer_angle: 30 });
    scene.render.samples = 1;
    scene.render.shadows = 'none';
    const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
    await page.setViewportSize({ width, height });
    await settle(page);
    assert.deepEqual(errors, []);
    // The page itself never scrolls: the controls column does.
    const page_ = await page.evaluate(() => ({ scroll: document.documentElement.scrollHeight, inner: window.innerHeight }));
    assert.ok(page_.scroll <= page_.inner, `the page is ${page_.scroll} px tall in a ${page_.inner} px window`);
    const panels = await page.evaluate(() => {
      const p = document.getElementById('panels');
      return { scrollable: p.scrollHeight > p.clientHeight };
    });
    assert.ok(panels.scrollable, 'the controls do not need their own scrolling at this size: the test shows nothing');

    // The canvas fills the view box in one direction (its aspect kept).
    const fit = await page.evaluate(() => {
      const box = document.getElementById('view-box').getBoundingClientRect();
      const c = document.getElementById('gl').getBoundingClientRect();
      return { boxW: box.width, boxH: box.height, w: c.width, h: c.height };
    });
    assert.ok(Math.abs(fit.w - fit.boxW) <= 2 || Math.abs(fit.h - fit.boxH) <= 2, `canvas ${fit.w}x${fit.h} in a ${fit.boxW}x${fit.boxH} box`);
    assert.ok(Math.abs(fit.w / fit.h - 960 / 540) < 0.01, `aspect ${fit.w / fit.h}`);
    assert.ok(fit.w >= width * 0.5, `the canvas is ${fit.w} px wide in a ${width} px window`);

    // The last light's last control, scrolled into view and used: the image is whole and in view.
    const last = '#light2-remove';
    await page.locator('#light2-outer').scrollIntoViewIfNeeded();
    await page.locator(last).scrollIntoViewIfNeeded();
    const control = await inView(page, '#light2-outer');
    assert.ok(control.inside, `the control is not in view: ${JSON.stringify(control)}`);
    const frames = await page.evaluate(() => window.phongViewer.frames);
    await page.focus('#light2-outer');
    await page.keyboard.press('ArrowLeft');
    await settle(page);
    assert.ok(await page.evaluate((f) => window.phongViewer.frames > f, frames), 'the control drew no frame');
    const canvas = await inView(page, '#gl');
    assert.ok(canvas.inside, `canvas out of view with the last light's controls in view: ${JSON.stringify(canvas)}`);
    await page.screenshot({ path: join(shots, `layout-${width}x${height}-last-light.png`) });

    // The GLSL editor opened and scrolled to its end: the image is still whole and in view.
    await page.click('#shaders > summary');
    await page.locator('#shader-errors').scrollIntoViewIfNeeded();
    await page.locator('#vert-src').scrollIntoViewIfNeeded();
    assert.ok((await inView(page, '#vert-src')).top < height, 'the vertex shader editor is not in view');
    const withEditor = await inView(page, '#gl');
    assert.ok(withEditor.inside, `canvas out of view with the editor open: ${JSON.stringify(withEditor)}`);
    assert.ok(withEditor.height >= 160, `canvas ${withEditor.height} px high with the editor open`);
    await page.screenshot({ path: join(shots, `layout-${width}x${height}-editor.png`) });
    await page.click('#shaders > summary');

    // Nothing overflows or wraps: hex colours, "flat | Gouraud | Phong", every label.
    assert.deepEqual(await overflowing(page), []);
    const hex = await page.$eval('#diffuse-color + output', (o) => o.value);
    assert.match(hex, /^#[0-9a-f]{6}$/);

    // Groups fold: folding the view group brings the camera group up.
    const before = (await inView(page, '#camera-panel')).top;
    await page.evaluate(() => document.getElementById('panels').scrollTo(0, 0));
    const top0 = (await inView(page, '#camera-panel')).top;
    await page.click('#view-panel > summary');
    const top1 = (await inView(page, '#camera-panel')).top;
    assert.ok(top1 < top0 - 100, `the camera group moved from ${top0} to ${top1} (was ${before})`);
    await page.click('#view-panel > summary');
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('"size follows the window" makes the image the view box in device pixels, and back', async () => {
  const scene = await smallDefaultScene(server.url, 320, 180);
  scene.render.samples = 1;
  scene.render.shadows = 'none';
  const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
  await page.setViewportSize({ width: 1280, height: 720 });
  await settle(page);
  await page.check('#fit');
  await settle(page);
  const box = await page.evaluate(() => {
    const b = document.getElementById('view-box');
    return [Math.round(b.clientWidth * devicePixelRatio), Math.round(b.clientHeight * devicePixelRatio)];
  });
  const size = await page.evaluate(() => [window.phongViewer.scene.render.width, window.phongViewer.scene.render.height]);
  assert.deepEqual(size, box);
  assert.equal(await page.inputValue('#width'), String(box[0]));
  // A larger window: the image follows.
  await page.setViewportSize({ width: 1600, height: 900 });
  await page.waitForFunction((w) => window.phongViewer.scene.render.width > w, box[0]);
  await settle(page);
  const img = await page.evaluate(() => { const i = window.phongViewer.readImage(); return [i.width, i.height]; });
  assert.deepEqual(img, await page.evaluate(() => [window.phongViewer.scene.render.width, window.phongViewer.scene.render.height]));
  // A size typed in stops the following.
  await page.fill('#width', '400');
  await page.dispatchEvent('#width', 'change');
  await settle(page);
  assert.equal(await page.isChecked('#fit'), false);
  await page.setViewportSize({ width: 1280, height: 720 });
  await settle(page);
  assert.equal(await page.evaluate(() => window.phongViewer.scene.render.width), 400);
  assert.deepEqual(errors, []);
  await page.close();
});
