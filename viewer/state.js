// state.js: the whole view in the URL hash, so a link reopens it: the scene (SPEC §5 keys, as
// the API takes it) and the page's own settings, as base64url JSON.

/** The page's own settings, with their defaults. */
export function defaultUi() {
  return { view: 'final', split: false, wire: false, rotate: false, object: 0, fit: false, exposure: 0, normalize: false, gizmos: true };
}

function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(s) {
  const bin = atob(s.replace(/-/g, '+').replace(/_/g, '/'));
  return new TextDecoder().decode(Uint8Array.from(bin, (c) => c.charCodeAt(0)));
}

/** `#v=...` for the state. */
export function encodeHash(state) {
  return `#v=${toBase64Url(JSON.stringify({ scene: state.scene, ui: state.ui }))}`;
}

/** The state in `hash`: null when the hash holds none (no `#v=`), else {state: {scene, ui}}
 * or, when it cannot be read (not base64url, not JSON, no scene object), {error: why}. The
 * scene is as the link wrote it: check it (hashcheck.js) before building on it. */
export function readHash(hash) {
  if (!hash.startsWith('#v=')) return null;
  const m = hash.match(/^#v=([A-Za-z0-9_-]+)$/);
  if (!m) return { error: 'it is not base64url' };
  let v;
  try {
    v = JSON.parse(fromBase64Url(m[1]));
  } catch (e) {
    return { error: `it is not base64url JSON (${e.message})` };
  }
  if (!v || typeof v !== 'object' || !v.scene || typeof v.scene !== 'object' || Array.isArray(v.scene)) {
    return { error: 'it holds no scene object' };
  }
  return { state: { scene: v.scene, ui: v.ui && typeof v.ui === 'object' ? v.ui : {} } };
}

/** The page's settings `ui` (from a link) made valid: each known setting of its type and range,
 * else its default; `views` are the images offered, `objects` the scene's object count. */
export function saneUi(ui, views, objects) {
  const d = defaultUi();
  const bool = (k) => (typeof ui[k] === 'boolean' ? ui[k] : d[k]);
  const object = Number.isInteger(ui.object) && ui.object >= 0 && ui.object < objects ? ui.object : 0;
  return {
    ...d, view: views.includes(ui.view) ? ui.view : d.view, split: bool('split'), wire: bool('wire'),
    rotate: bool('rotate'), fit: bool('fit'), normalize: bool('normalize'), gizmos: bool('gizmos'), object,
    exposure: Number.isFinite(ui.exposure) && Math.abs(ui.exposure) <= 16 ? ui.exposure : d.exposure,
  };
}
