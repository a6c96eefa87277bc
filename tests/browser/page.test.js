// The page end to end in headless Chromium (WebGL2 on SwiftShader): loads cleanly, every control
// changes the image, multisampling, lights and modes, shader editing, CPU reference, TOML export
// reproduced by `phong render` byte for byte, mesh upload, slider-to-frame latency.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene, ROOT, PHONG } from './harness.js';

let server;
let chrome;
let page;
let errors;

before(async () => {
  server = await startServer();
  chrome = await launch();
  const scene = await smallDefaultScene(server.url, 320, 180);
  ({ page, errors } = await openPage(chrome.browser, server.url, hashFor(scene)));
  await page.evaluate(() => {
    const app = window.phongViewer;
    app.base = JSON.stringify({ scene: app.scene, ui: app.ui });
    /** A cheap digest of the canvas pixels and its size. */
    app.digest = () => {
      const img = app.readImage();
      let h = 2166136261;
      for (let i = 0; i < img.data.length; i++) h = Math.imul(h ^ img.data[i], 16777619);
      return `${img.width}x${img.height}:${h >>> 0}`;
    };
    /** Puts back the state the tests started from. */
    app.restore = () => {
      const s = JSON.parse(app.base);
      app.scene = s.scene;
      app.ui = s.ui;
      app.refresh();
      app.changed();
    };
    /** Sets a control the way a person would (its input or change event). */
    app.setControl = (id, value) => {
      const el = document.getElementById(id);
      if (!el) throw new Error(`no control #${id}`);
      if (el.type === 'checkbox') {
        el.checked = value;
        el.dispatchEvent(new Event('change'));
      } else if (el.type === 'button' || el.tagName === 'BUTTON') {
        el.click();
      } else {
        el.value = value;
        el.dispatchEvent(new Event(el.tagName === 'SELECT' || el.type === 'number' ? 'change' : 'input'));
      }
    };
  });
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

/** The digest of the image once the frame after the last change is drawn. */
async function settledDigest() {
  await settle(page);
  return page.evaluate(() => window.phongViewer.digest());
}

async function digestAfter(steps) {
  for (const [id, value] of steps) await page.evaluate(([i, v]) => window.phongViewer.setControl(i, v), [id, value]);
  return settledDigest();
}

test('the page loads with no console errors and draws', async () => {
  assert.deepEqual(errors, []);
  const info = await page.evaluate(() => ({ frames: window.phongViewer.frames, err: window.phongViewer.shaderError }));
  assert.ok(info.frames > 0);
  assert.equal(info.err, null);
});

// [setup steps, control, new value]: every control, each from a state where it matters.
const CONTROLS = [
  [[], 'shading', 'flat'], [[], 'shading', 'gouraud'],
  [[], 'view', 'ambient'], [[], 'view', 'diffuse'], [[], 'view', 'specular'], [[], 'view', 'unlit'],
  [[], 'view', 'normal'], [[], 'view', 'depth'], [[], 'specular', 'blinn'],
  [[], 'split', true], [[], 'wire', true], [[], 'width', '240'], [[], 'height', '200'],
  [[], 'samples', '1'], [[['samples', '1']], 'samples', '4'],
  [[['samples', '1']], 'split', true], [[['samples', '1']], 'wire', true],
  [[['fov', '120']], 'background', '#ff0000'], [[], 'fov', '60'], [[], 'near', '6'], [[], 'far', '8'],
  [[], 'model', 'primitive:torus'], [[], 'simplify', '5'], [[], 'ka', '0'], [[], 'kd', '0'], [[], 'ks', '0'], [[], 'shininess', '100'],
  [[], 'ambient-color', '#00ff00'], [[], 'diffuse-color', '#00ff00'], [[], 'specular-color', '#00ff00'],
  [[['object', '2']], 'kd', '0'],
  [[], 'ambient-light', '#0000ff'], [[], 'ambient-intensity', '1'],
  [[], 'light0-type', 'directional'], [[], 'light0-type', 'spot'], [[], 'light0-color', '#00ff00'],
  [[], 'light0-intensity', '3'], [[], 'light0-pos-x', '2'], [[], 'light0-pos-y', '1'], [[], 'light0-pos-z', '-3'],
  [[], 'light0-att', 'none'], [[], 'light0-att', 'inverse_square'], [[], 'light0-radius', '5'],
  [[['light0-att', 'quadratic']], 'light0-kc', '0.2'], [[['light0-att', 'quadratic']], 'light0-kl', '0.5'],
  [[['light0-att', 'quadratic']], 'light0-kq', '0.3'],
  [[['light0-type', 'directional']], 'light0-dir-x', '0.8'], [[['light0-type', 'directional']], 'light0-dir-z', '-0.5'],
  [[['light0-type', 'spot']], 'light0-dir-x', '0.5'], [[['light0-type', 'spot']], 'light0-outer', '10'],
  [[['light0-type', 'spot'], ['light0-outer', '60']], 'light0-inner', '2'],
  [[], 'light0-remove', null], [[], 'light-add', null],
  // Shadows (SPEC §7), from either default of the built-in scene.
  [[['shadows', 'none']], 'shadows', 'map'], [[['shadows', 'map']], 'shadows', 'none'],
  [[['shadows', 'map']], 'shadow-filter', 'hard'], [[['shadows', 'map']], 'shadow-map-size', '256'],
  [[['shadows', 'map']], 'light0-shadows', false], [[['shadows', 'map']], 'view', 'shadow'],
];

/** The digest of the image of the restored state after `steps`, all set in one task so that
 * no frame is drawn before the last: one frame for the state. */
async function digestFromRestored(steps) {
  await page.evaluate((s) => {
    const app = window.phongViewer;
    app.restore();
    for (const [id, value] of s) app.setControl(id, value);
  }, steps);
  return settledDigest();
}

test('every control changes the image', async () => {
  const unchanged = [];
  // The image of each setup (the restored state with its steps), drawn once: every state is
  // drawn deterministically, so a setup's image is the same each time it is restored.
  const setupDigests = new Map();
  for (const [setup, id, value] of CONTROLS) {
    const key = JSON.stringify(setup);
    if (!setupDigests.has(key)) setupDigests.set(key, await digestFromRestored(setup));
    const afterChange = await digestFromRestored([...setup, [id, value]]);
    if (setupDigests.get(key) === afterChange) unchanged.push(`${id}=${value}`);
  }
  await page.evaluate(() => window.phongViewer.restore());
  assert.deepEqual(unchanged, [], 'controls that did not change the image');
});

/** The samples control set to `n`, then the canvas and the sample count drawn (checking that
 * WebGL raised no error). */
async function withSamples(n) {
  await page.evaluate((v) => window.phongViewer.setControl('samples', v), String(n));
  await settle(page);
  const shot = await page.evaluate(() => {
    const app = window.phongViewer;
    const error = app.renderer.gl.getError();
    const img = app.readImage();
    return { digest: app.digest(), width: img.width, data: Array.from(img.data), drawn: app.renderer.samples.drawn, error };
  });
  assert.equal(shot.error, 0, `WebGL error ${shot.error} at ${n} samples`);
  return shot;
}

/** The RGB value of pixel `p` of RGBA `data`. */
const rgb = (data, p) => [data[p * 4], data[p * 4 + 1], data[p * 4 + 2]];

/** The distinct RGB values of RGBA `data`, as 'r,g,b' strings. */
function colours(data) {
  const seen = new Set();
  for (let p = 0; p * 4 < data.length; p++) seen.add(rgb(data, p).join(','));
  return [...seen];
}

/** Whether pixel `p` of `shot` has a 4-neighbour of another value. */
function onEdge(shot, p) {
  const { width, data } = shot;
  const x = p % width;
  const near = [p - 1, p + 1, p - width, p + width]
    .filter((q) => q >= 0 && q * 4 < data.length && Math.abs((q % width) - x) <= 1);
  return near.some((q) => rgb(data, q).join(',') !== rgb(data, p).join(','));
}

test('4 samples anti-alias a silhouette that 1 sample draws with two values', async () => {
  // One sphere, unlit (its colour Cd wherever it is drawn), on the background.
  await page.evaluate(() => {
    const app = window.phongViewer;
    app.scene.objects = [app.scene.objects[1]];
    app.ui.view = 'unlit';
    app.refresh();
    app.changed();
  });
  const one = await withSamples(1);
  const four = await withSamples(4);
  assert.equal(four.drawn, 4);
  assert.notEqual(one.digest, four.digest);
  const two = colours(one.data);
  assert.equal(two.length, 2, `1 sample: ${two.join(' ')}`);
  const [a, b] = two.map((c) => c.split(',').map(Number));
  // Every 4-sample pixel holds k of 4 samples of one value and the rest of the other (to within
  // one level of rounding); the mixed ones (0 < k < 4) lie where the 1-sample image changes.
  let mixed = 0;
  const wrong = [];
  for (let p = 0; p * 4 < four.data.length; p++) {
    const v = rgb(four.data, p);
    const k = [0, 1, 2, 3, 4].find((n) => v.every((x, c) => Math.abs(x - (a[c] + ((b[c] - a[c]) * n) / 4)) <= 1));
    const inside = k === 0 || k === 4;
    if (k === undefined || (!inside && !onEdge(one, p))) wrong.push(`${p % four.width},${Math.floor(p / four.width)}: ${v}`);
    else if (!inside) mixed++;
  }
  assert.deepEqual(wrong.slice(0, 10), [], 'pixels that are no 4-sample mixture at the silhouette');
  assert.ok(mixed > 50, `${mixed} anti-aliased pixels`);
  console.log(`silhouette of one sphere (320x180, unlit): 1 sample ${two.length} values; 4 samples ${colours(four.data).length} values, ${mixed} mixed pixels`);
  await page.evaluate(() => window.phongViewer.restore());
});

test('the samples control lands in the URL hash; more samples than MAX_SAMPLES are said in the status line', async () => {
  const max = await page.evaluate(() => window.phongViewer.renderer.maxSamples);
  for (const n of [1, 16, 4]) {
    const shot = await withSamples(n);
    assert.equal(await page.inputValue('#samples'), String(n));
    assert.equal(shot.drawn, Math.min(n, max));
    const status = await page.textContent('#status');
    if (n > max) assert.equal(status, `${n} samples asked, ${max} drawn (MAX_SAMPLES ${max})`);
    else assert.doesNotMatch(status, /asked/);
    await page.waitForFunction((v) => {
      const m = location.hash.match(/^#v=([A-Za-z0-9_-]+)$/);
      if (!m) return false;
      const json = new TextDecoder().decode(Uint8Array.from(atob(m[1].replace(/-/g, '+').replace(/_/g, '/')), (c) => c.charCodeAt(0)));
      return JSON.parse(json).scene.render.samples === v;
    }, n, { timeout: 5000 });
  }
  await page.evaluate(() => window.phongViewer.restore());
});

test('auto-rotate turns the view between frames', async () => {
  const a = await digestAfter([]);
  await page.evaluate(() => window.phongViewer.setControl('rotate', true));
  await page.waitForFunction((f) => window.phongViewer.frames > f + 3, await page.evaluate(() => window.phongViewer.frames));
  await page.evaluate(() => window.phongViewer.setControl('rotate', false));
  assert.notEqual(await digestAfter([]), a);
  await page.evaluate(() => window.phongViewer.restore());
});

test('adding a light and switching modes work', async () => {
  await digestAfter([['light-add', null]]);
  const n = await page.evaluate(() => window.phongViewer.scene.lights.length);
  assert.equal(n, 3);
  assert.ok(await page.$('#light2-plot'));
  const seen = new Set();
  for (const s of ['flat', 'gouraud', 'phong']) seen.add(await digestAfter([['shading', s]]));
  assert.equal(seen.size, 3);
  await page.evaluate(() => window.phongViewer.restore());
});

test('edited GLSL recompiles live and compile errors are shown', async () => {
  const base = await digestAfter([]);
  const edit = async (f) => {
    await page.evaluate((src) => {
      const t = document.getElementById('frag-src');
      t.value = src;
      t.dispatchEvent(new Event('input'));
    }, f);
    await page.waitForTimeout(400);
    await settle(page);
  };
  const frag = await page.evaluate(() => document.getElementById('frag-src').value);
  await edit(frag.replace('return t.ambient + t.diffuse + t.specular;', 'return t.diffuse;'));
  assert.notEqual(await page.evaluate(() => window.phongViewer.digest()), base);
  await edit(frag.replace('float n_dot_l', 'flot n_dot_l'));
  assert.match(await page.textContent('#shader-errors'), /phong\.(frag|vert)/);
  await edit(frag);
  assert.equal(await page.textContent('#shader-errors'), '');
  assert.equal(await page.evaluate(() => window.phongViewer.digest()), base);
});

test('the CPU reference shows an image and a PSNR; exported TOML renders to the same bytes', async () => {
  await page.click('#cpu-reference');
  await page.waitForFunction(() => window.phongViewer.lastReference, null, { timeout: 60000 });
  const psnr = await page.textContent('#psnr');
  assert.match(psnr, /dB|identical/);
  assert.ok(await page.isVisible('#ref-cpu'));
  const png = Buffer.from(await page.evaluate(() => Array.from(window.phongViewer.lastReference.png)));
  const toml = await page.evaluate(() => window.phongViewer.exportToml());
  const dir = mkdtempSync(join(tmpdir(), 'phong-view-'));
  writeFileSync(join(dir, 'scene.toml'), toml);
  execFileSync(PHONG, ['render', 'scene.toml', '-o', 'out.png'], { cwd: dir });
  assert.ok(readFileSync(join(dir, 'out.png')).equals(png), 'phong render of the exported TOML differs from the page\'s CPU reference');
  console.log(`CPU reference PSNR (default scene, 320x180, phong, final): ${psnr}`);
});

test('the exported TOML says the samples set with the control and renders to the CPU reference', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'phong-view-'));
  for (const n of ['1', '4']) {
    await withSamples(n);
    const png = Buffer.from(await page.evaluate(async () => Array.from((await window.phongViewer.reference()).png)));
    const toml = await page.evaluate(() => window.phongViewer.exportToml());
    assert.match(toml, new RegExp(`^samples = ${n}$`, 'm'));
    writeFileSync(join(dir, `scene-${n}.toml`), toml);
    execFileSync(PHONG, ['render', `scene-${n}.toml`, '-o', `out-${n}.png`], { cwd: dir });
    assert.ok(readFileSync(join(dir, `out-${n}.png`)).equals(png), `samples = ${n}: phong render of the exported TOML differs from the CPU reference`);
  }
  await page.evaluate(() => window.phongViewer.restore());
});

test('the shadow controls land in the exported TOML, which renders to the CPU reference; "ray" is said to be drawn as maps', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'phong-view-'));
  await digestAfter([['samples', '1'], ['shadows', 'map'], ['shadow-filter', 'hard'], ['shadow-map-size', '512'],
    ['light1-shadows', false]]);
  const png = Buffer.from(await page.evaluate(async () => Array.from((await window.phongViewer.reference()).png)));
  const toml = await page.evaluate(() => window.phongViewer.exportToml());
  assert.match(toml, /^shadows = "map"$/m);
  assert.match(toml, /^shadow_filter = "hard"$/m);
  assert.match(toml, /^shadow_map_size = 512$/m);
  assert.match(toml, /^shadows = false$/m, 'the second light casts no shadows');
  writeFileSync(join(dir, 'shadows.toml'), toml);
  execFileSync(PHONG, ['render', 'shadows.toml', '-o', 'shadows.png'], { cwd: dir });
  assert.ok(readFileSync(join(dir, 'shadows.png')).equals(png), 'phong render of the exported TOML differs from the CPU reference');
  // The drawn maps are the size asked (the status line would say otherwise).
  assert.equal(await page.evaluate(() => window.phongViewer.renderer.shadowFrame.size), 512);
  assert.doesNotMatch(await page.textContent('#status'), /ray|shadow maps drawn/);
  await digestAfter([['shadows', 'ray']]);
  assert.match(await page.textContent('#status'), /"ray" is the CPU reference's: WebGL draws shadow maps/);
  await digestAfter([['shadows', 'none']]);
  assert.doesNotMatch(await page.textContent('#status'), /ray/);
  await page.evaluate(() => window.phongViewer.restore());
});

test('a mesh file opened in the page is drawn and rendered on the CPU', async () => {
  await page.setInputFiles('#open-mesh', join(ROOT, 'assets', 'meshes', 'teapot.obj'));
  await page.waitForFunction(() => /opened teapot\.obj/.test(document.getElementById('status').textContent), null, { timeout: 30000 });
  await settle(page);
  const models = await page.$$eval('#model option', (os) => os.map((o) => o.value));
  assert.ok(models.includes('mesh:teapot.obj'));
  const r = await page.evaluate(async () => (await window.phongViewer.reference()).psnr);
  assert.ok(r >= 35, `teapot PSNR ${r}`);
  console.log(`uploaded teapot.obj: PSNR ${r.toFixed(2)} dB`);
  await page.evaluate(() => window.phongViewer.restore());
});

/** Median and max time of 5 ka slider moves to the new frame drawn (and finished). */
function measureLatency() {
  return page.evaluate(async () => {
    const app = window.phongViewer;
    const gl = app.renderer.gl;
    const times = [];
    for (let i = 0; i < 5; i++) {
      await app.settle();
      const f = app.frames;
      const t0 = performance.now();
      app.setControl('ka', String((i % 10) / 10));
      while (app.frames === f) await new Promise((r) => requestAnimationFrame(r));
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
      times.push(performance.now() - t0);
    }
    times.sort((a, b) => a - b);
    return { median: times[2], max: times[4] };
  });
}

test('an object with simplify is drawn with the triangles the CPU draws', async () => {
  const r = await page.evaluate(async () => {
    const app = window.phongViewer;
    app.scene.objects[1].simplify = 0.1;
    app.changed();
    await app.settle();
    const [key, mesh] = [...app.renderer.meshes].find(([k]) => k.endsWith('|0.1'));
    return { key, triangles: mesh.count / 3, psnr: (await app.reference()).psnr };
  });
  // The default sphere has about 4000 triangles; a tenth is kept.
  assert.ok(r.triangles <= 420, `${r.key}: ${r.triangles} triangles`);
  assert.ok(r.psnr >= 35, `PSNR ${r.psnr}`);
  await page.evaluate(() => window.phongViewer.restore());
});

test('a mesh dropped on the image is opened; save PNG downloads the view', async () => {
  await page.evaluate(() => {
    const obj = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n';
    const dt = new DataTransfer();
    dt.items.add(new File([obj], 'tetra.obj'));
    document.getElementById('gl').dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  });
  await page.waitForFunction(() => /opened tetra\.obj: 4 triangles/.test(document.getElementById('status').textContent), null, { timeout: 30000 });
  await settle(page);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#save-png')]);
  const dir = mkdtempSync(join(tmpdir(), 'phong-view-'));
  const file = join(dir, download.suggestedFilename());
  await download.saveAs(file);
  const png = readFileSync(file);
  assert.equal(png.subarray(1, 4).toString(), 'PNG');
  assert.deepEqual([png.readUInt32BE(16), png.readUInt32BE(20)], [320, 180]);
  await page.evaluate(() => window.phongViewer.restore());
});

// The latency is a measurement, printed (headless Chromium composites the fitted canvas in
// software, which a GPU does not); what is asserted is that every move is followed by its frame
// within a minute, so a viewer that stops drawing fails here rather than hanging.
test('slider to frame latency on SwiftShader', async () => {
  try {
    for (const [w, h] of [[320, 180], [960, 540]]) {
      await digestAfter([['width', String(w)], ['height', String(h)]]);
      const ms = await measureLatency();
      console.log(`slider -> frame latency (${w}x${h}, default scene, SwiftShader): median ${ms.median.toFixed(1)} ms, max ${ms.max.toFixed(1)} ms`);
      assert.ok(ms.max < 60000, `a frame took ${ms.max} ms`);
    }
  } finally {
    await page.evaluate(() => window.phongViewer.restore());
  }
});

test('controls and the view work from the keyboard', async () => {
  const base = await digestAfter([]);
  await page.focus('#ka');
  await page.keyboard.press('ArrowLeft');
  await settle(page);
  assert.equal(await page.inputValue('#ka'), '0.59');
  assert.notEqual(await page.evaluate(() => window.phongViewer.digest()), base);
  await page.evaluate(() => window.phongViewer.restore());
  await page.focus('#samples');
  await page.keyboard.press('ArrowUp');
  await settle(page);
  assert.equal(await page.inputValue('#samples'), '1');
  assert.equal(await page.evaluate(() => window.phongViewer.scene.render.samples), 1);
  assert.notEqual(await page.evaluate(() => window.phongViewer.digest()), base);
  await page.evaluate(() => window.phongViewer.restore());
  await page.focus('#gl');
  await page.keyboard.press('ArrowRight');
  await settle(page);
  assert.notEqual(await page.evaluate(() => window.phongViewer.digest()), base);
  await page.evaluate(() => window.phongViewer.restore());
});
