// WebGL (SwiftShader) against the CPU renderer: the default scene, Spot (its MTL material and
// 1024² texture: mipmapped trilinear filtering in both) and bunny.ply through `phong view` on
// the mesh (the automatic camera of scene::mesh_scene), for every shading and every term with
// 1 sample per pixel, and with 4 (SPEC §8; WebGL draws multisampled then) every term on Phong
// shading and the final image of the others (the resolve is one rule for every term but depth,
// which Phong's row covers; what the shading changes, the final image shows); shadow maps (SPEC §7)
// on the default scene, on a scene lit by a spot and a directional light and on the README's
// materials scene (textures, a mesh of six material groups), both filters; each pair must reach
// PSNR >= 35 dB, and each shadow image (a visibility) have at most 1% of its pixels more than
// 0.25 apart. Prints the table.

import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { startServer, launch, openPage, hashFor, smallDefaultScene, ROOT } from './harness.js';

const SHADINGS = ['flat', 'gouraud', 'phong'];
const TERMS = ['final', 'ambient', 'diffuse', 'specular', 'unlit', 'normal', 'depth', 'shadow'];
const SAMPLES = [1, 4];
const MIN_PSNR = 35;
/** What the parity tests of a scene measure (see measure and parity below). */
const EVERY_TERM = 'for every shading and term (4 samples: every term on Phong, the final image of the others)';
// The shadow image is a visibility, mostly 0 or 1: one texel decided the other way costs a
// whole step, so PSNR says little there. It is held to SPEC §7's own measure instead: the share
// of pixels whose values differ by more than 0.25 (64 codes).
const MAX_SHADOW_MISMATCH = 0.01;
const rows = [];

/** The shared meshes: $PHONG_MESHES, or a shared/meshes folder above the checkout. */
// The shared meshes, found by the one helper (`phong-testdata`, run by scripts/browser_test.sh,
// which passes the folder on); the test that needs them is skipped, and says so, without them.
const MESHES = process.env.PHONG_MESHES && existsSync(process.env.PHONG_MESHES) ? process.env.PHONG_MESHES : null;

/** PSNR of the page's WebGL image against its CPU reference with `render` settings and image
 * `view`, and the share of pixels more than 64 codes apart in red; checks that WebGL drew with
 * the scene's sample count. The reference draws its own WebGL frame; one is drawn before it
 * (and the buffers the settings need built: flat shading's per-face arrays, a multisampled
 * target) only when the render settings change, since a new term needs nothing built. */
async function measure(page, render, view) {
  const { psnr, mismatch, drawn } = await page.evaluate(async ([r, v]) => {
    const app = window.phongViewer;
    const renderChanged = Object.entries(r).some(([key, value]) => app.scene.render[key] !== value);
    Object.assign(app.scene.render, r);
    app.ui.view = v;
    if (renderChanged) {
      app.changed();
      await app.settle();
    }
    const { psnr, cpu } = await app.reference();
    const gl = app.readImage();
    let apart = 0;
    for (let i = 0; i < gl.data.length; i += 4) if (Math.abs(gl.data[i] - cpu.data[i]) > 64) apart++;
    return { psnr, mismatch: apart / (gl.width * gl.height), drawn: app.renderer.samples.drawn };
  }, [render, view]);
  assert.equal(drawn, render.samples, `WebGL drew ${drawn} samples, the scene asks ${render.samples}`);
  return { psnr, mismatch };
}

async function parity(name, args) {
  const server = await startServer(args);
  const chrome = await launch();
  try {
    const scene = await smallDefaultScene(server.url, 320, 240);
    const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
    // Without shadows the shadow image is white in both: not worth the time.
    const terms = (scene.render.shadows ?? 'none') === 'none' ? TERMS.filter((t) => t !== 'shadow') : TERMS;
    for (const samples of SAMPLES) {
      const base = { samples, encoding: 'linear', specular: 'phong' };
      for (const shading of SHADINGS) {
        for (const term of samples === 1 || shading === 'phong' ? terms : ['final']) {
          rows.push({ name, samples, shading, term, ...await measure(page, { ...base, shading }, term) });
        }
      }
      // The options the table does not cover, on Phong shading.
      for (const [label, render] of [['srgb', { encoding: 'srgb' }], ['blinn', { specular: 'blinn' }]]) {
        for (const term of samples === 1 ? ['final', 'specular'] : ['final']) {
          rows.push({ name: `${name} (${label})`, samples, shading: 'phong', term,
            ...await measure(page, { ...base, shading: 'phong', ...render }, term) });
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
          if (!row) return '';
          return row.term === 'shadow' ? `${fmt(row.psnr)} (${(100 * row.mismatch).toFixed(2)}% apart)` : fmt(row.psnr);
        });
        lines.push(`| ${name} | ${n} | ${s} | ${cells.join(' | ')} |`);
      }
    }
  }
  console.log(lines.join('\n'));
});

/** The server's scene for `args` (the default scene without any) at 320×240 with
 * `shadows = "map"`, changed by `edit`, for each filter: every shading's final and shadow images
 * with 1 sample, Phong's with 4. The maps are the scene's 2048² (drawn once: they depend on
 * neither the shading nor the filter). */
async function shadowParity(name, edit, args = []) {
  const server = await startServer(args);
  const chrome = await launch();
  try {
    const scene = await smallDefaultScene(server.url, 320, 240);
    scene.render.shadows = 'map';
    edit(scene);
    const { page, errors } = await openPage(chrome.browser, server.url, hashFor(scene));
    for (const filter of ['pcf', 'hard']) {
      const base = { encoding: 'linear', specular: 'phong', shadows: 'map', shadow_filter: filter };
      for (const [samples, shadings] of [[1, SHADINGS], [4, ['phong']]]) {
        for (const shading of shadings) {
          for (const term of ['final', 'shadow']) {
            rows.push({ name: `${name} (${filter})`, samples, shading, term,
              ...await measure(page, { ...base, samples, shading }, term) });
          }
        }
      }
    }
    const drawn = await page.evaluate(() => window.phongViewer.renderer.shadowFrame);
    assert.equal(drawn.on, true);
    assert.equal(drawn.size, 2048);
    assert.deepEqual(errors, []);
  } finally {
    await chrome.close();
    server.stop();
  }
}

function assertAll(name) {
  const mine = rows.filter((r) => r.name.startsWith(name));
  const low = mine.filter((r) => r.term !== 'shadow' && !(r.psnr >= MIN_PSNR));
  assert.deepEqual(low.map((r) => `${r.name}, ${r.samples} samples, ${r.shading}/${r.term}: ${r.psnr.toFixed(2)}`), [], `below ${MIN_PSNR} dB`);
  const apart = mine.filter((r) => r.term === 'shadow' && !(r.mismatch <= MAX_SHADOW_MISMATCH));
  assert.deepEqual(apart.map((r) => `${r.name}, ${r.samples} samples, ${r.shading}: ${(100 * r.mismatch).toFixed(2)}%`), [],
    `shadow images with more than ${100 * MAX_SHADOW_MISMATCH}% of pixels 0.25 apart`);
}

test(`default scene: WebGL matches the CPU renderer (PSNR >= 35 dB) ${EVERY_TERM}`, async () => {
  await parity('default', []);
  assertAll('default');
});

test(`Spot, textured: WebGL matches the CPU renderer (PSNR >= 35 dB) ${EVERY_TERM}`, async () => {
  await parity('spot (textured)', [join(ROOT, 'assets/meshes/spot/spot_triangulated.obj')]);
  assertAll('spot');
});

test(`a scene texturing primitives by its texture key: WebGL matches the CPU renderer (PSNR >= 35 dB) ${EVERY_TERM}`, async () => {
  await parity('textured scene', [join(ROOT, 'crates/phong/tests/scenes/textured.toml')]);
  assertAll('textured scene');
});

test('shadow maps on the default scene: WebGL matches the CPU renderer (PSNR >= 35 dB, shadow images <= 1% apart), hard and PCF, every shading', async () => {
  await shadowParity('maps: default scene', () => {});
  assertAll('maps: default scene');
});

test('shadow maps from a spot and a directional light: WebGL matches the CPU renderer (PSNR >= 35 dB, shadow images <= 1% apart), hard and PCF, every shading', async () => {
  await shadowParity('maps: spot + directional', (scene) => {
    scene.lights = [
      { type: 'spot', position: [1.5, 6, 3], direction: [-0.25, -1, -0.5], inner_angle: 22, outer_angle: 34,
        color: [1, 0.9, 0.8], intensity: 1.2, attenuation: { model: 'window', radius: 20 } },
      { type: 'directional', direction: [0.5, -1, -0.35], color: [0.5, 0.6, 0.9], intensity: 0.6 },
    ];
    // A torus over the spheres: it shadows them and the floor from both lights.
    scene.objects.push({ primitive: 'torus', translate: [0.8, 2.6, 1.2], rotate: [60, 0, 20], scale: 0.9,
      material: { color: [0.3, 0.6, 0.9] } });
  });
  assertAll('maps: spot + directional');
});

test('shadow maps on the materials scene (textures, a mesh of six material groups): WebGL matches the CPU renderer (PSNR >= 35 dB, shadow images <= 1% apart), hard and PCF, every shading', async () => {
  // Gouraud under shadows reads each triangle's corners by its index in the draw: the cube's
  // runs of faces start past the first triangle.
  await shadowParity('maps: materials scene', () => {}, [join(ROOT, 'docs/scenes/materials.toml')]);
  assertAll('maps: materials scene');
});

test(`bunny.ply: WebGL matches the CPU renderer (PSNR >= 35 dB) ${EVERY_TERM}`,
  { skip: MESHES ? false : 'needs the shared meshes (PHONG_MESHES)' }, async () => {
  await parity('bunny.ply', [join(MESHES, 'bunny.ply')]);
  assertAll('bunny.ply');
});
