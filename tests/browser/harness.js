// harness.js: starts `phong view` on a free loopback port and headless Chromium (SwiftShader
// WebGL2) with the project's fixed flags, and reads the page's state and pixels.

import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const PHONG = process.env.PHONG_BIN || join(ROOT, 'target', 'release', 'phong');

/** Starts `phong view ARGS…`; resolves with its URL once it prints it. */
export function startServer(args = [], cwd = ROOT) {
  const proc = spawn(PHONG, ['view', ...args], { cwd, stdio: ['ignore', 'pipe', 'pipe'] });
  return new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`phong view did not start: ${out}`)), 30000);
    const onData = (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) {
        clearTimeout(timer);
        resolve({ url: m[0], proc, stop: () => proc.kill('SIGTERM') });
      }
    };
    proc.stdout.on('data', onData);
    proc.stderr.on('data', (d) => { out += d; if (process.env.VIEW_LOG) process.stderr.write(d); });
    proc.on('exit', (code) => reject(new Error(`phong view exited with ${code}: ${out}`)));
  });
}

const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--enable-unsafe-swiftshader'];

/** Launches Chromium with a fresh profile folder; `close()` removes it. */
export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'phong-chromium-'));
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    // Exactly the project's flags, plus the pipe playwright talks over.
    args: [...FLAGS, `--user-data-dir=${profile}`, '--remote-debugging-pipe'],
    ignoreDefaultArgs: true,
    timeout: 60000,
  });
  return {
    browser,
    close: async () => {
      await browser.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** base64url of the state hash the page reads (see viewer/state.js). */
export function hashFor(scene, ui = {}) {
  const json = JSON.stringify({ scene, ui: { view: 'final', split: false, wire: false, rotate: false, object: 0, ...ui } });
  return `#v=${Buffer.from(json).toString('base64url')}`;
}

/** Opens the page (optionally with a state hash); collects console errors; waits until ready.
 * A fresh headless Chromium sometimes never starts its first navigation, so a navigation that
 * has not committed within 10 s is retried on a new page (at most three tries). */
export async function openPage(browser, url, hash = '') {
  for (let attempt = 1; ; attempt++) {
    const page = await browser.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    if (process.env.VIEW_LOG) {
      page.on('request', (r) => console.error('request', r.url().slice(0, 60)));
      page.on('requestfinished', (r) => console.error('finished', r.url().slice(0, 60)));
      page.on('console', (m) => console.error('console', m.text()));
    }
    try {
      await page.goto(url + hash, { waitUntil: 'commit', timeout: 10000 });
    } catch (e) {
      await page.close().catch(() => {});
      if (attempt >= 3) throw e;
      continue;
    }
    await page.waitForFunction(() => window.phongViewer && window.phongViewer.ready, null, { timeout: 60000 });
    await settle(page);
    return { page, errors };
  }
}

/** Waits for the meshes and the next frame. */
export const settle = (page) => page.evaluate(() => window.phongViewer.settle());

/** The canvas pixels (RGBA, row 0 at the top) as a Buffer, with its size. */
export async function pixels(page) {
  const { w, h, data } = await page.evaluate(() => {
    const img = window.phongViewer.readImage();
    return { w: img.width, h: img.height, data: Array.from(img.data) };
  });
  return { w, h, data: Buffer.from(data) };
}

/** The default scene at a small size (the server's, resized). */
export async function smallDefaultScene(url, width = 320, height = 180) {
  const scene = await (await fetch(`${url}api/scene`)).json();
  scene.render.width = width;
  scene.render.height = height;
  return scene;
}
