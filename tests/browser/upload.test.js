// Uploads in headless Chromium: a file larger than the server takes is refused by the page
// before a byte is sent; an OBJ picked together with its MTL and texture keeps its materials,
// in WebGL and in the CPU reference.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene, ROOT } from './harness.js';

let server;
let chrome;
let page;
let errors;
const uploads = [];

before(async () => {
  server = await startServer();
  chrome = await launch();
  const scene = await smallDefaultScene(server.url, 240, 135);
  Object.assign(scene.render, { samples: 1, shadows: 'none' });
  ({ page, errors } = await openPage(chrome.browser, server.url, hashFor(scene)));
  page.on('request', (r) => { if (r.url().includes('/api/upload')) uploads.push(r.url()); });
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

const statusLine = () => page.textContent('#status');

test('a file over the server\'s limit is refused before it is sent', async () => {
  const limit = (await (await fetch(`${server.url}api/limits`)).json()).upload_bytes;
  await page.evaluate((n) => {
    const dt = new DataTransfer();
    dt.items.add(new File([new Uint8Array(n)], 'big.obj'));
    document.getElementById('gl').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, limit + 1);
  await page.waitForFunction(() => /big\.obj is/.test(document.getElementById('status').textContent));
  assert.equal(await statusLine(), `big.obj is larger than the 64 MiB the server takes (${limit + 1} bytes): not sent`);
  assert.deepEqual(uploads, []);
  // A set whose files add up to more is refused the same way.
  await page.evaluate((n) => {
    const dt = new DataTransfer();
    dt.items.add(new File([new Uint8Array(n)], 'a.obj'));
    dt.items.add(new File([new Uint8Array(n)], 'a.png'));
    document.getElementById('gl').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, Math.ceil(limit / 2) + 1);
  await page.waitForFunction(() => /these 2 files are larger together than the 64 MiB/.test(document.getElementById('status').textContent));
  assert.deepEqual(uploads, []);
});

test('an OBJ opened with its MTL and texture keeps its materials', async () => {
  const spot = join(ROOT, 'assets', 'meshes', 'spot');
  await page.setInputFiles('#open-mesh', ['spot_triangulated.obj', 'spot.mtl', 'spot_texture.png'].map((f) => join(spot, f)));
  await page.waitForFunction(() => /opened spot_triangulated\.obj/.test(document.getElementById('status').textContent), null, { timeout: 60000 });
  assert.match(await statusLine(), /^opened spot_triangulated\.obj: \d+ triangles, 1 material$/);
  assert.equal(uploads.length, 1);
  assert.match(uploads[0], /\/api\/upload-set\/spot_triangulated\.obj$/);
  await settle(page);
  const mesh = await page.evaluate(() => {
    const m = window.phongViewer.renderer.meshes.get('mesh:spot_triangulated.obj');
    return { textures: m.textures.length, material: m.materials[0].name };
  });
  assert.deepEqual(mesh, { textures: 1, material: 'Spot' });
  const psnr = await page.evaluate(async () => (await window.phongViewer.reference()).psnr);
  console.log(`spot uploaded with its MTL and texture: WebGL vs CPU ${psnr.toFixed(2)} dB`);
  assert.ok(psnr >= 35, `PSNR ${psnr}`);
  assert.deepEqual(errors, []);
});
