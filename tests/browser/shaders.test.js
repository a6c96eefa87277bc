// The GLSL editor in headless Chromium: a compile error names the file and the line of the text
// shown (not of the expanded source the compiler reads), in the error box and the status line,
// and marks that line in the editor's gutter of line numbers; "reset shaders" puts the shipped
// texts back and the image with them.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene, pixels } from './harness.js';

let server;
let chrome;
let page;
let errors;
let shipped;

before(async () => {
  server = await startServer();
  chrome = await launch();
  const scene = await smallDefaultScene(server.url, 160, 90);
  scene.render.samples = 1;
  ({ page, errors } = await openPage(chrome.browser, server.url, hashFor(scene)));
  await page.click('#shaders > summary');
  shipped = {
    frag: await (await fetch(`${server.url}phong.frag`)).text(),
    vert: await (await fetch(`${server.url}phong.vert`)).text(),
  };
});

after(async () => {
  await chrome?.close();
  server?.stop();
});

/** Types `text` into editor `id` as a whole and waits for the recompile and a frame. */
async function edit(id, text) {
  await page.evaluate(([i, t]) => {
    const area = document.getElementById(i);
    area.value = t;
    area.dispatchEvent(new Event('input'));
  }, [id, text]);
  await page.waitForTimeout(400);
  await settle(page);
}

/** The 1-based line of `text` holding `needle`. */
const lineOf = (text, needle) => text.split('\n').findIndex((l) => l.includes(needle)) + 1;

/** The error box, the status line and the gutter lines marked bad, per file. */
const shown = () => page.evaluate(() => ({
  errors: document.getElementById('shader-errors').textContent,
  status: document.getElementById('status').textContent,
  bad: Object.fromEntries(['frag-src', 'vert-src'].map((id) => [id,
    [...document.getElementById(id).parentElement.querySelectorAll('.gutter .bad')].map((s) => Number(s.textContent))])),
  gutter: Object.fromEntries(['frag-src', 'vert-src'].map((id) => [id,
    document.getElementById(id).parentElement.querySelectorAll('.gutter span').length])),
}));

test('the editors show a line number for every line of the text', async () => {
  const s = await shown();
  assert.equal(s.gutter['frag-src'], shipped.frag.split('\n').length);
  assert.equal(s.gutter['vert-src'], shipped.vert.split('\n').length);
  assert.equal(await page.inputValue('#frag-src'), shipped.frag);
});

test('an error in phong.vert after the model is pasted in names its line in phong.vert', async () => {
  const line = lineOf(shipped.vert, 'v_uv = a_uv;');
  // Well past the include line: the expanded source has the model's lines before it.
  assert.ok(line > lineOf(shipped.vert, '#include "phong.frag" model'));
  await edit('vert-src', shipped.vert.replace('v_uv = a_uv;', 'v_uv = a_uvx;'));
  const s = await shown();
  assert.match(s.errors, new RegExp(`ERROR: phong\\.vert:${line}:`), s.errors);
  assert.doesNotMatch(s.errors, /ERROR: \d+:\d+:/);
  assert.match(s.status, new RegExp(`^shader error: phong\\.vert: ERROR: phong\\.vert:${line}:`));
  assert.deepEqual(s.bad['vert-src'], [line]);
  assert.deepEqual(s.bad['frag-src'], []);
  await edit('vert-src', shipped.vert);
  const fixed = await shown();
  assert.equal(fixed.errors, '');
  assert.doesNotMatch(fixed.status, /shader error/);
});

test('an error in the model region names its line in phong.frag, where it is shown', async () => {
  const line = lineOf(shipped.frag, 'float n_dot_l');
  await edit('frag-src', shipped.frag.replace('float n_dot_l', 'flot n_dot_l'));
  const s = await shown();
  // The vertex shader, which includes the model, fails first: the line is still phong.frag's.
  assert.match(s.errors, new RegExp(`ERROR: phong\\.frag:${line}( \\(the model region phong\\.vert includes\\))?:`), s.errors);
  assert.deepEqual(s.bad['frag-src'], [line]);
  assert.match(s.status, /^shader error: /);
});

test('"reset shaders" puts the shipped texts and the image back', async () => {
  await edit('frag-src', shipped.frag);
  const base = await pixels(page);
  await edit('frag-src', shipped.frag.replace('return t.ambient + t.diffuse + t.specular;', 'return t.diffuse;'));
  await edit('vert-src', `${shipped.vert}\n// an edit`);
  assert.ok(!(await pixels(page)).data.equals(base.data), 'the edit did not change the image');
  await page.click('#shader-reset');
  await settle(page);
  assert.equal(await page.inputValue('#frag-src'), shipped.frag);
  assert.equal(await page.inputValue('#vert-src'), shipped.vert);
  assert.equal((await shown()).errors, '');
  assert.ok((await pixels(page)).data.equals(base.data), 'the image is not the shipped shaders\' one');
  assert.deepEqual(errors, []);
});
