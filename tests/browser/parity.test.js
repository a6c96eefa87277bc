// WebGL (SwiftShader) against the CPU renderer: the default scene, and bunny.ply through
// `phong view` on the mesh (the automatic camera of scene::mesh_scene), for every shading and
// every term; each pair must reach PSNR >= 35 dB. Prints the table.

import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { startServer, launch, openPage, hashFor, smallDefaultScene, ROOT } from './harness.js';

const SHADINGS = ['flat', 'gouraud', 'phong'];
const TERMS = ['final', 'ambient', 'diffuse', 'specular', 'unlit', 'normal', 'depth'];
const MIN_PSNR = 35;
const rows = [];

/** The shared meshes: $PHONG_MESHES, or a shared/meshes folder above the checkout. */
// The shared meshes, found by the one helper (`phong-testdata`, run by scripts/browser_test.sh,
// which passes the folder on); the test that needs them is skipped, and says so, without them.
const MESHES = process.env.PHONG_MESHES && existsSync(process.env.PHONG_MESHES) ? process.env.PHONG_MESHES : null;

async function parity(name, args) {
  const server = await startServer(args);
  const chrome = await launch();
  try {
    const scene = await smallDefaultScene(server.url, 320, 240);
    const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
    for (const shading of SHADINGS) {
      for (const term of TERMS) {
        const psnr = await page.evaluate(async ([s, t]) => {
          const app = window.phongViewer;
          app.scene.render.shading = s;
          app.ui.view = t;
          app.changed();
          await app.settle();
          return (await app.reference()).psnr;
        }, [shading, term]);
        rows.push({ name, shading, term, psnr });
      }
    }
    // The options the table does not cover, on Phong shading.
    for (const [label, render] of [['srgb', { encoding: 'srgb' }], ['blinn', { specular: 'blinn' }]]) {
      for (const term of ['final', 'specular']) {
        const psnr = await page.evaluate(async ([r, t]) => {
          const app = window.phongViewer;
          Object.assign(app.scene.render, { shading: 'phong', encoding: 'linear', specular: 'phong' }, r);
          app.ui.view = t;
          app.changed();
          await app.settle();
          return (await app.reference()).psnr;
        }, [render, term]);
        rows.push({ name: `${name} (${label})`, shading: 'phong', term, psnr });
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
  const lines = ['WebGL vs CPU PSNR (dB), 320x240:', `| scene | shading | ${TERMS.join(' | ')} |`, `|---|---|${TERMS.map(() => '---:').join('|')}|`];
  for (const name of [...new Set(rows.map((r) => r.name))]) {
    for (const s of SHADINGS.filter((sh) => rows.some((r) => r.name === name && r.shading === sh))) {
      const cells = TERMS.map((t) => {
        const row = rows.find((r) => r.name === name && r.shading === s && r.term === t);
        return row ? fmt(row.psnr) : '';
      });
      lines.push(`| ${name} | ${s} | ${cells.join(' | ')} |`);
    }
  }
  console.log(lines.join('\n'));
});

function assertAll(name) {
  const low = rows.filter((r) => r.name.startsWith(name) && !(r.psnr >= MIN_PSNR));
  assert.deepEqual(low.map((r) => `${r.shading}/${r.term}: ${r.psnr.toFixed(2)}`), [], `below ${MIN_PSNR} dB`);
}

test('default scene: WebGL matches the CPU renderer (PSNR >= 35 dB) for every shading and term', async () => {
  await parity('default', []);
  assertAll('default');
});

test('bunny.ply: WebGL matches the CPU renderer (PSNR >= 35 dB) for every shading and term',
  { skip: MESHES ? false : 'needs the shared meshes (PHONG_MESHES)' }, async () => {
  await parity('bunny.ply', [join(MESHES, 'bunny.ply')]);
  assertAll('bunny.ply');
});
