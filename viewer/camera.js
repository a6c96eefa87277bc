// camera.js: orbit (left drag or arrow keys), pan (right / shift drag), zoom (wheel or +/-)
// about the camera's target; the camera stays the scene's [camera] (position, target, up). A
// left press on a light's handle drags the light instead (gizmodrag.js).

import { add, cross, length, lookAt, mul, normalize, perspective, scale, sub } from './mat.js';

/** clip_from_world of `camera` for an image of `aspect` (width / height), in the canvas's own
 * orientation (gl.js flips it for a multisampled target; the gizmos draw and pick with it). */
export function clipFromWorld(camera, aspect) {
  return mul(perspective(camera.fov_y, aspect, camera.near, camera.far), lookAt(camera.position, camera.target, camera.up));
}

/** Rotates the eye about the target: `yaw` about the up axis, `pitch` about the right axis. */
export function orbit(cam, yaw, pitch) {
  const up = normalize(cam.up);
  let off = sub(cam.position, cam.target);
  off = rotate(off, up, yaw);
  const right = normalize(cross(up, off));
  const next = rotate(off, right, pitch);
  // Keep away from the poles so the view never flips.
  if (Math.abs(dotUnit(next, up)) < 0.995) off = next;
  cam.position = add(cam.target, off);
}

/** Moves the eye towards (factor < 1) or away from the target. */
export function zoom(cam, factor) {
  const off = sub(cam.position, cam.target);
  cam.position = add(cam.target, scale(off, Math.max(factor, 1e-3)));
}

/** Moves eye and target in the view plane by (dx, dy) in units of the distance. */
export function pan(cam, dx, dy) {
  const off = sub(cam.position, cam.target);
  const d = length(off);
  const fwd = normalize(scale(off, -1));
  const right = normalize(cross(fwd, cam.up));
  const up = cross(right, fwd);
  const move = add(scale(right, -dx * d), scale(up, dy * d));
  cam.position = add(cam.position, move);
  cam.target = add(cam.target, move);
}

function dotUnit(a, b) {
  const n = normalize(a);
  return n[0] * b[0] + n[1] * b[1] + n[2] * b[2];
}

/** Rodrigues' rotation of v about the unit axis k by `angle` radians. */
function rotate(v, k, angle) {
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const kv = k[0] * v[0] + k[1] * v[1] + k[2] * v[2];
  const kxv = cross(k, v);
  return [0, 1, 2].map((i) => v[i] * c + kxv[i] * s + k[i] * kv * (1 - c));
}

/** Wires mouse and keyboard on `canvas`; `changed()` is called after each move. `handles`
 * (gizmodrag.js) may take a left press first: `grab(e)` returns a drag ({move(e)}) that gets
 * the moves instead of the camera, or null; `over(e)` says whether a press there would grab
 * (the cursor shows it). */
export function attachControls(canvas, getCamera, changed, handles = { grab: () => null, over: () => false }) {
  let drag = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    const held = e.button === 0 && !e.shiftKey ? handles.grab(e) : null;
    drag = held ? { held } : { x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey };
    if (held) canvas.style.cursor = 'grabbing';
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointerup', (e) => {
    drag = null;
    canvas.style.cursor = handles.over(e) ? 'grab' : '';
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) {
      canvas.style.cursor = handles.over(e) ? 'grab' : '';
      return;
    }
    if (drag.held) {
      drag.held.move(e);
      return;
    }
    const dx = (e.clientX - drag.x) / canvas.clientHeight;
    const dy = (e.clientY - drag.y) / canvas.clientHeight;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) pan(getCamera(), dx, dy);
    else orbit(getCamera(), -dx * Math.PI, -dy * Math.PI);
    changed();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    zoom(getCamera(), Math.exp(e.deltaY * 0.001));
    changed();
  }, { passive: false });
  canvas.addEventListener('keydown', (e) => {
    const step = Math.PI / 36;
    const keys = {
      ArrowLeft: () => orbit(getCamera(), -step, 0),
      ArrowRight: () => orbit(getCamera(), step, 0),
      ArrowUp: () => orbit(getCamera(), 0, -step),
      ArrowDown: () => orbit(getCamera(), 0, step),
      '+': () => zoom(getCamera(), 0.9),
      '=': () => zoom(getCamera(), 0.9),
      '-': () => zoom(getCamera(), 1 / 0.9),
    };
    if (!keys[e.key]) return;
    e.preventDefault();
    keys[e.key]();
    changed();
  });
}
