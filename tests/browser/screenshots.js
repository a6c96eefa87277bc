// screenshots.js: the viewer's pictures in the README, taken in headless Chromium and written to
// the folder given as the first argument (scripts/readme_images.sh passes docs/images). Not a
// test: it checks nothing the tests do not, so the test run does not pay for it.
//
// Usage: PHONG_BIN=target/release/phong node tests/browser/screenshots.js OUT_DIR

import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { startServer, launch, openPage, settle, hashFor, smallDefaultScene } from './harness.js';

const dir = process.argv[2];
if (!dir) {
  console.error('usage: node tests/browser/screenshots.js OUT_DIR');
  process.exit(2);
}
mkdirSync(dir, { recursive: true });

const server = await startServer();
const chrome = await launch();
try {
  const scene = await smallDefaultScene(server.url, 640, 360);
  const { page } = await openPage(chrome.browser, server.url, hashFor(scene));
  await page.setViewportSize({ width: 1100, height: 760 });
  await settle(page);
  await page.screenshot({ path: join(dir, 'viewer.png') });
  // flat | Gouraud | Phong on a coarse sphere (12 segments), with the wireframe over it.
  await page.evaluate(() => {
    const app = window.phongViewer;
    app.scene.objects[1].resolution = 12;
    Object.assign(app.ui, { split: true, wire: true });
    app.refresh();
    app.changed();
  });
  await settle(page);
  await (await page.$('#gl')).screenshot({ path: join(dir, 'viewer-split.png') });
  await page.evaluate(() => {
    const app = window.phongViewer;
    delete app.scene.objects[1].resolution;
    Object.assign(app.ui, { split: false, wire: false });
    app.refresh();
    app.changed();
  });
  await settle(page);
  await page.evaluate(() => window.phongViewer.reference());
  await (await page.$('#reference')).screenshot({ path: join(dir, 'viewer-reference.png') });
  // Light gizmos: the first light made a spot in view, aimed at the middle sphere (its mark,
  // aim line and cone), the second a directional light (its arrow).
  await page.evaluate(() => {
    const app = window.phongViewer;
    app.scene.lights[0] = { type: 'spot', position: [-1.6, 3.0, 2.2], direction: [1.6, -2.0, -2.2],
      inner_angle: 14, outer_angle: 22, color: [1, 0.85, 0.7], intensity: 1.6,
      attenuation: { model: 'window', radius: 14 } };
    app.scene.lights[1] = { type: 'directional', direction: [-0.5, -1, -0.4], color: [0.55, 0.7, 1], intensity: 0.5 };
    app.refresh();
    app.changed();
  });
  await settle(page);
  await (await page.$('#gl')).screenshot({ path: join(dir, 'viewer-gizmos.png') });
} finally {
  await chrome.close();
  server.stop();
}
