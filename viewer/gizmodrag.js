// gizmodrag.js: grabbing the light gizmos. A pointer pressed within GRAB CSS pixels of a
// light's handle (the nearest, by its projected position) takes it instead of the camera:
// dragging a position handle moves the light in the plane through it parallel to the image
// plane, so the handle stays exactly under the pointer (at the offset it was grabbed at); an
// aim handle turns a spot towards the pointer's point in that plane, a directional light's
// handles turn it about the camera's target. Each move writes the scene, re-reads the panels and
// goes through the page's `changed()` (the frame scheduler draws only the latest state; the
// hash follows), as the panel's own inputs do.

import { add, cross, dot, normalize, scale, sub } from './mat.js';
import { lightHandles } from './gizmoshapes.js';
import { clipFromWorld } from './camera.js';

/** How near a handle a press must be to grab it (CSS pixels). */
export const GRAB = 8;

/** The view the canvas shows: {camera, rect (its box on the page), m (clip from world)}. */
function viewOf(camera, canvas) {
  return { camera, rect: canvas.getBoundingClientRect(), m: clipFromWorld(camera, canvas.width / canvas.height) };
}

/** Where world point `p` is on the canvas, in CSS pixels from its top left corner; null when
 * it is behind the eye. */
export function project(view, p) {
  const { m, rect } = view;
  const x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
  const y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
  const w = m[3] * p[0] + m[7] * p[1] + m[11] * p[2] + m[15];
  if (w <= 0) return null;
  return [((x / w + 1) / 2) * rect.width, ((1 - y / w) / 2) * rect.height];
}

/** The point of the plane through `on` parallel to the image plane that is seen at canvas
 * point `q` (CSS pixels): where the eye's ray through `q` meets it. */
export function pointAt(view, q, on) {
  const { camera: c, rect } = view;
  const f = normalize(sub(c.target, c.position));
  const s = normalize(cross(f, c.up));
  const u = cross(s, f);
  const tanY = Math.tan((c.fov_y * Math.PI) / 360);
  const aspect = rect.width / rect.height;
  const ndc = [(2 * q[0]) / rect.width - 1, 1 - (2 * q[1]) / rect.height];
  const ray = add(f, add(scale(s, ndc[0] * tanY * aspect), scale(u, ndc[1] * tanY)));
  const t = dot(sub(on, c.position), f) / dot(ray, f);
  return add(c.position, scale(ray, t));
}

/** Writes handle `h`'s new place `x` (world) into its light. */
function apply(app, h, x) {
  const l = app.scene.lights[h.light];
  if (h.kind === 'position') l.position = x;
  else if (h.kind === 'aim') l.direction = normalize(sub(x, l.position));
  else l.direction = normalize(sub(app.scene.camera.target, x));
}

/** The pointer hooks for camera.js's attachControls: `grab(e)` returns a drag ({move(e)}) when
 * `e` presses near a handle, else null; `over(e)` says whether `e` is over one. Only while the
 * gizmos are shown (`shown()`: single view, gizmos on). `refresh()` re-reads the panels. */
export function gizmoPointer(app, canvas, { shown, refresh }) {
  const nearest = (e) => {
    if (!shown()) return null;
    const view = viewOf(app.scene.camera, canvas);
    const at = [e.clientX - view.rect.left, e.clientY - view.rect.top];
    let best = null;
    app.scene.lights.forEach((l, i) => {
      for (const h of lightHandles(l, i, app.scene.camera)) {
        const q = project(view, h.point);
        const d = q && Math.hypot(q[0] - at[0], q[1] - at[1]);
        if (q && d <= GRAB && (!best || d < best.d)) best = { h, q, d, at, view };
      }
    });
    return best;
  };
  return {
    over: (e) => nearest(e) !== null,
    grab(e) {
      const hit = nearest(e);
      if (!hit) return null;
      const { h, view } = hit;
      // Kept between the pointer and the handle, so the handle does not jump to the pointer.
      const offset = [hit.q[0] - hit.at[0], hit.q[1] - hit.at[1]];
      return {
        move(ev) {
          const q = [ev.clientX - view.rect.left + offset[0], ev.clientY - view.rect.top + offset[1]];
          apply(app, h, pointAt(view, q, h.point));
          refresh();
          app.changed();
        },
      };
    },
  };
}
