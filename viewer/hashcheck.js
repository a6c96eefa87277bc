// hashcheck.js: the state a link holds, checked before the page builds on it. The image size is
// clamped to what the viewer draws; the scene goes to the server, which checks it by the scene
// rules (the library's, as `phong render` does) and answers it with every key filled in; a
// scene it refuses, or a hash that cannot be read, gives the default scene and the reason.

import { checkScene, fetchScene } from './api.js';
import { readHash, saneUi } from './state.js';

/** Clamps render.width and height (when they are numbers) into [minSide, maxSide]; returns
 * what was changed, as sentences. */
function clampSize(scene, minSide, maxSide) {
  const said = [];
  const r = scene.render;
  if (!r || typeof r !== 'object') return said;
  for (const key of ['width', 'height']) {
    const v = r[key];
    if (typeof v !== 'number' || !Number.isFinite(v)) continue;
    const clamped = Math.min(Math.max(Math.round(v), minSide), maxSide);
    if (clamped !== v) {
      said.push(`render.${key} ${v} is outside the viewer's [${minSide}, ${maxSide}]: ${clamped}`);
      r[key] = clamped;
    }
  }
  return said;
}

/** The state to open for location hash `hash`: {scene, ui, messages, refused}. `views` are
 * the images the page offers; `minSide` and `maxSide` the image sides it draws. `refused` is
 * set when the link's state was not used (the default scene is opened instead). */
export async function openState(hash, { views, minSide, maxSide }) {
  const read = readHash(hash);
  const fallback = async (why) => {
    const scene = await fetchScene();
    return { scene, ui: saneUi({}, views, scene.objects?.length ?? 0), messages: [why], refused: true };
  };
  if (read === null) return { ...(await fallback('')), messages: [], refused: false };
  if (read.error) return fallback(`the link's state cannot be read (${read.error}): the default scene is shown`);
  const { scene, ui } = read.state;
  const clamped = clampSize(scene, minSide, maxSide);
  const checked = await checkScene(scene);
  if (checked.error) return fallback(`the link's scene is refused, the default scene is shown: ${checked.error}`);
  const ok = checked.scene;
  ok.lights ??= [];
  ok.objects ??= [];
  return { scene: ok, ui: saneUi(ui, views, ok.objects.length), messages: [...clamped, ...checked.warnings], refused: false };
}
