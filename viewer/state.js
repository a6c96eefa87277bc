// state.js: the whole view in the URL hash, so a link reopens it: the scene (SPEC §5 keys, as
// the API takes it) and the page's own settings, as base64url JSON.

/** The page's own settings, with their defaults. */
export function defaultUi() {
  return { view: 'final', split: false, wire: false, rotate: false, object: 0, fit: false };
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

/** The state in `hash`, or null when there is none (or it does not parse). */
export function decodeHash(hash) {
  const m = hash.match(/^#v=([A-Za-z0-9_-]+)$/);
  if (!m) return null;
  try {
    const v = JSON.parse(fromBase64Url(m[1]));
    return v && v.scene ? { scene: v.scene, ui: { ...defaultUi(), ...v.ui } } : null;
  } catch {
    return null;
  }
}
