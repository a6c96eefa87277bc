// framing.js: a camera that frames one object: looking at the centre of its world bounding
// box from the camera's own direction, at the distance where the box's bounding sphere fits
// the narrower of the two fields of view (scene::mesh_scene frames a bare mesh so). The
// near and far planes widen to hold the sphere.

import { length, sub } from './mat.js';

/** Bounds already found, per mesh, by placement. */
const found = new WeakMap();

/** The world bounding box {lo, hi} of `positions` (object space, xyz…) placed by
 * `worldFromObject`. */
export function worldBox(positions, worldFromObject) {
  const id = Array.from(worldFromObject).join(',');
  const byPlacement = found.get(positions) ?? new Map();
  found.set(positions, byPlacement);
  if (byPlacement.has(id)) return byPlacement.get(id);
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  // mat.js's transformPoint, written out: no array per vertex (meshes have a million).
  const m = worldFromObject;
  for (let i = 0; i < positions.length; i += 3) {
    const [x, y, z] = [positions[i], positions[i + 1], positions[i + 2]];
    for (let k = 0; k < 3; k++) {
      const w = m[k] * x + m[4 + k] * y + m[8 + k] * z + m[12 + k];
      if (w < lo[k]) lo[k] = w;
      if (w > hi[k]) hi[k] = w;
    }
  }
  const box = { lo, hi };
  byPlacement.set(id, box);
  return box;
}

/** `camera` moved to frame `box` in a view of width / height `aspect` (its up, fov and
 * direction kept). */
export function framedCamera(camera, box, aspect) {
  const centre = box.lo.map((v, k) => (v + box.hi[k]) / 2);
  const radius = Math.max(length(sub(box.hi, box.lo)) / 2, 1e-6);
  const tanY = Math.tan((camera.fov_y * Math.PI) / 360);
  const halfAngle = Math.atan(Math.min(tanY, tanY * aspect));
  const d = (radius / Math.sin(halfAngle)) * 1.05;
  const dir = sub(camera.position, camera.target);
  const l = length(dir) || 1;
  return {
    ...camera,
    target: centre,
    position: centre.map((v, k) => v + (dir[k] / l) * d),
    near: Math.max((d - radius) * 0.5, d * 1e-3),
    far: d + radius * 2,
  };
}
