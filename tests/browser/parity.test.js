// WebGL (SwiftShader) against the CPU renderer: the default scene, Spot (its MTL material and
// 1024² texture: mipmapped trilinear filtering in both) and bunny.ply through `phong view` on
// the mesh (the automatic camera of scene::mesh_scene), for every shading and every term, with
// 1 sample per pixel and with 4 (SPEC §8; WebGL draws multisampled then); each pair must reach
// PSNR >= 35 dB. Prints the table.

import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { startServer, launch, openPage, hashFor, smallDefaultScene, ROOT } from './harness.js';

const SHADINGS = ['flat', 'gouraud', 'phong'];
const TERMS = ['final', 'ambient', 'diffuse', 'specular', 'unlit', 'normal', 'depth'];
const SAMPLES = [1, 4];
const MIN_PSNR = 35;
const rows = [];

/** The shared meshes: $PHONG_MESHES, or a shared/meshes folder above the checkout. */
// The shared meshes, found by the one helper (`phong-testdata`, run by scripts/browser_test.sh,
// which passes the folder on); the test that needs them is skipped, and says so, without them.
const MESHES = process.env.PHONG_MESHES && existsSync(process.env.PHONG_MESHES) ? process.env.PHONG_MESHES : null;

/** PSNR of the page's WebGL image against its CPU reference with `render` settings and image
 * `view`; checks that WebGL drew with the scene's sample count. */
async function measure(page, render, view) {
  const { psnr, drawn } = await page.evaluate(async ([r, v]) => {
    const app = window.phongViewer;
    Object.assign(app.scene.render, r);
    app.ui.view = v;
    app.changed();
    await app.settle();
    return { psnr: (await app.reference()).psnr, drawn: app.renderer.samples.drawn };
  }, [render, view]);
  assert.equal(drawn, render.samples, `WebGL drew ${drawn} samples, the scene asks ${render.samples}`);
  return psnr;
}

async function parity(name, args) {
  const server = await startServer(args);
  const chrome = await launch();
  try {
    const scene = await smallDefaultScene(server.url, 320, 240);
    const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
    for (const samples of SAMPLES) {
      const base = { samples, encoding: 'linear', specular: 'phong' };
      for (const shading of SHADINGS) {
        for (const term of TERMS) {
          const psnr = await measure(page, { ...base, shading }, term);
          rows.push({ name, samples, shading, term, psnr });
        }
      }
      // The options the table does not cover, on Phong shading.
      for (const [label, render] of [['srgb', { encoding: 'srgb' }], ['blinn', { specular: 'blinn' }]]) {
        for (const term of ['final', 'specular']) {
          const psnr = await measure(page, { ...base, shading: 'phong', ...render }, term);
          rows.push({ name: `${name} (${label})`, samples, shading: 'phong', term, psnr });
        }
      }
    }
    assert.deepEqual(errors, []);
  } finally {
    await chrome.close();
    server.stop();
  }
}

after(() => {
  const fmt = (v) => (Number.isFinite(v) ? v.toFixed(2) : 'inf');
  const lines = ['WebGL vs CPU PSNR (dB), 320x240:', `| scene | samples | shading | ${TERMS.join(' | ')} |`,
    `|---|---:|---|${TERMS.map(() => '---:').join('|')}|`];
  for (const name of [...new Set(rows.map((r) => r.name))]) {
    for (const n of SAMPLES) {
      for (const s of SHADINGS) {
        const group = rows.filter((r) => r.name === name && r.samples === n && r.shading === s);
        if (group.length === 0) continue;
        const cells = TERMS.map((t) => {
          const row = group.find((r) => r.term === t);
          return row ? fmt(row.psnr) : '';
        });
        lines.push(`| ${name} | ${n} | ${s} | ${cells.join(' | ')} |`);
      }
    }
  }
  console.log(lines.join('\n'));
});

function assertAll(name) {
  const low = rows.filter((r) => r.name.startsWith(name) && !(r.psnr >= MIN_PSNR));
  assert.deepEqual(low.map((r) => `${r.samples} samples, ${r.shading}/${r.term}: ${r.psnr.toFixed(2)}`), [], `below ${MIN_PSNR} dB`);
}

test('default scene: WebGL matches the CPU renderer (PSNR >= 35 dB) for every shading and term, 1 and 4 samples', async () => {
  await parity('default', []);
  assertAll('default');
});

test('Spot, textured: WebGL matches the CPU renderer (PSNR >= 35 dB) for every shading and term, 1 and 4 samples', async () => {
  await parity('spot (textured)', [join(ROOT, 'assets/meshes/spot/spot_triangulated.obj')]);
  assertAll('spot');
});

test('a scene texturing primitives by its texture key: WebGL matches the CPU renderer (PSNR >= 35 dB) for every shading and term, 1 and 4 samples', async () => {
  await parity('textured scene', [join(ROOT, 'crates/phong/tests/scenes/textured.toml')]);
  assertAll('textured scene');
});

test('bunny.ply: WebGL matches the CPU renderer (PSNR >= 35 dB) for every shading and term, 1 and 4 samples',
  { skip: MESHES ? false : 'needs the shared meshes (PHONG_MESHES)' }, async () => {
  await parity('bunny.ply', [join(MESHES, 'bunny.ply')]);
  assertAll('bunny.ply');
});
