// gizmoshapes.js: what the light gizmos are made of. Each light gives segments (pairs of world
// points, each with an offset in CSS pixels, so that marks keep their size on screen while
// lines reach where they reach in the scene) and handles (the world points a pointer grabs):
// - a point light: a square mark at its position (a handle);
// - a spot light: the same, a line along its direction ending in a ring (the aim handle), and
//   its outer cone: a circle where the line ends, and four lines from the light to it;
// - a directional light: an arrow pointing at the camera's target (the scene's centre as the
//   view frames it), its tip ringed and its tail marked, both handles that turn it about the
//   centre.
// The spot's line and the arrow are a fixed share of the camera's distance to its target long,
// so they look the same size whatever the scene's scale (and stay put while a light is dragged).

import { add, cross, length, normalize, scale, sub } from './mat.js';

/** Half the side of a position mark (CSS pixels). */
export const MARK = 6;
/** The radius of a direction handle's ring (CSS pixels). */
export const RING = 4;
/** The spot's line and the directional arrow, as a share of the camera's distance to its
 * target. */
const REACH = 0.3;
/** Where the arrow's tip is, as a share of its length short of the centre. */
const TIP = 0.2;
/** Segments of a cone's circle. */
const CIRCLE = 32;

/** The gizmos' colour for light `l`: its colour scaled so its largest channel is 1 (a dim light
 * is drawn as visibly as a bright one), grey for a black light. */
export function gizmoColour(l) {
  const top = Math.max(...l.color);
  return top > 0 ? l.color.map((c) => c / top) : [0.6, 0.6, 0.6];
}

/** The length of the spot's line and of the directional arrow for `camera`. */
export const reach = (camera) => REACH * length(sub(camera.position, camera.target));

const lightType = (l) => l.type || 'point';

/** The handles of light `l` (index `i`): [{light, kind, point}], kind 'position' (moves a point
 * or spot light), 'aim' (turns a spot about its position) or 'direction' (turns a directional
 * light about the camera's target). */
export function lightHandles(l, i, camera) {
  const r = reach(camera);
  if (lightType(l) === 'directional') {
    const d = normalize(l.direction);
    const centre = camera.target;
    return [
      { light: i, kind: 'direction', point: sub(centre, scale(d, r * TIP)) },
      { light: i, kind: 'direction', point: sub(centre, scale(d, r)) },
    ];
  }
  const handles = [{ light: i, kind: 'position', point: l.position }];
  if (lightType(l) === 'spot') handles.push({ light: i, kind: 'aim', point: add(l.position, scale(normalize(l.direction), r)) });
  return handles;
}

/** A point without an offset. */
const at = (p) => ({ p, o: [0, 0] });

/** A square mark around `p`. */
function square(p) {
  const c = [[-MARK, -MARK], [MARK, -MARK], [MARK, MARK], [-MARK, MARK]];
  return c.map((o, k) => [{ p, o }, { p, o: c[(k + 1) % 4] }]);
}

/** A ring around `p`. */
function ring(p) {
  const o = (k) => [RING * Math.cos((k * Math.PI) / 4), RING * Math.sin((k * Math.PI) / 4)];
  return Array.from({ length: 8 }, (_, k) => [{ p, o: o(k) }, { p, o: o(k + 1) }]);
}

/** Two unit vectors perpendicular to the unit `d` and to each other. */
function across(d) {
  const other = Math.abs(d[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const u = normalize(cross(d, other));
  return [u, cross(d, u)];
}

/** The segments of light `l` for `camera`: [[{p, o}, {p, o}]…]. */
export function lightSegments(l, camera) {
  const r = reach(camera);
  if (lightType(l) === 'directional') {
    const d = normalize(l.direction);
    const tail = sub(camera.target, scale(d, r));
    const tip = sub(camera.target, scale(d, r * TIP));
    // The head's barbs lie across the arrow as seen from the eye.
    const seen = cross(d, sub(camera.position, tip));
    const side = length(seen) > 1e-9 ? normalize(seen) : across(d)[0];
    const back = sub(tip, scale(d, r * 0.15));
    const barbs = [1, -1].map((s) => [at(tip), at(add(back, scale(side, s * r * 0.07)))]);
    return [[at(tail), at(tip)], ...barbs, ...ring(tip), ...square(tail)];
  }
  const segments = square(l.position);
  if (lightType(l) !== 'spot') return segments;
  const d = normalize(l.direction);
  const end = add(l.position, scale(d, r));
  const [u, v] = across(d);
  const radius = r * Math.tan((Math.min(l.outer_angle ?? 30, 89) * Math.PI) / 180);
  const rim = (k) => {
    const a = (2 * Math.PI * k) / CIRCLE;
    return add(end, add(scale(u, radius * Math.cos(a)), scale(v, radius * Math.sin(a))));
  };
  segments.push([at(l.position), at(end)], ...ring(end));
  for (let k = 0; k < CIRCLE; k++) segments.push([at(rim(k)), at(rim(k + 1))]);
  for (let k = 0; k < CIRCLE; k += CIRCLE / 4) segments.push([at(l.position), at(rim(k))]);
  return segments;
}
