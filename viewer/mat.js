// mat.js: the little linear algebra the viewer needs, column-major like WebGL and glam.
// Matrices are Float64Array(16) (converted to float32 when uploaded); vectors are [x, y, z].

export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a, b) => [
  a[1] * b[2] - a[2] * b[1],
  a[2] * b[0] - a[0] * b[2],
  a[0] * b[1] - a[1] * b[0],
];
export const length = (a) => Math.hypot(a[0], a[1], a[2]);
export function normalize(a) {
  const l = length(a);
  return l > 0 ? scale(a, 1 / l) : [0, 0, 0];
}

/** c = a·b (column-major 4×4). */
export function mul(a, b) {
  const c = new Float64Array(16);
  for (let col = 0; col < 4; col++) {
    for (let row = 0; row < 4; row++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = s;
    }
  }
  return c;
}

/** view_from_world: glam's Mat4::look_at_rh. */
export function lookAt(eye, target, up) {
  return lookTo(eye, sub(target, eye), up);
}

/** view_from_world looking from `eye` along `dir`: glam's Mat4::look_to_rh. */
export function lookTo(eye, dir, up) {
  const f = normalize(dir);
  const s = normalize(cross(f, up));
  const u = cross(s, f);
  return Float64Array.from([
    s[0], u[0], -f[0], 0,
    s[1], u[1], -f[1], 0,
    s[2], u[2], -f[2], 0,
    -dot(s, eye), -dot(u, eye), dot(f, eye), 1,
  ]);
}

/** clip_from_view: glam's Mat4::perspective_rh_gl (depth to [−1, 1]). */
export function perspective(fovYDeg, aspect, near, far) {
  return perspectiveTan(Math.tan((fovYDeg * Math.PI) / 360), aspect, near, far);
}

/** clip_from_view of a symmetric frustum whose half-angle has tangent `tanHalf`: glam's
 * Mat4::perspective_rh_gl with fov_y = 2·atan(tanHalf) (depth to [−1, 1]). */
export function perspectiveTan(tanHalf, aspect, near, far) {
  const f = 1 / tanHalf;
  const nf = 1 / (near - far);
  return Float64Array.from([
    f / aspect, 0, 0, 0,
    0, f, 0, 0,
    0, 0, (far + near) * nf, -1,
    0, 0, 2 * far * near * nf, 0,
  ]);
}

/** clip_from_view of the box [left, right] × [bottom, top] × [−far, −near]: glam's
 * Mat4::orthographic_rh_gl (depth to [−1, 1]). */
export function orthographic(left, right, bottom, top, near, far) {
  const rl = 1 / (right - left);
  const tb = 1 / (top - bottom);
  const fn = 1 / (far - near);
  return Float64Array.from([
    2 * rl, 0, 0, 0,
    0, 2 * tb, 0, 0,
    0, 0, -2 * fn, 0,
    -(right + left) * rl, -(top + bottom) * tb, -(far + near) * fn, 1,
  ]);
}

/** ObjectDef::world_from_object: translate · Rz · Ry · Rx · scale (angles in degrees). */
export function worldFromObject(translate, rotate, scl) {
  const s = typeof scl === 'number' ? [scl, scl, scl] : scl;
  const [ax, ay, az] = rotate.map((d) => (d * Math.PI) / 180);
  const rx = [1, 0, 0, 0, Math.cos(ax), Math.sin(ax), 0, -Math.sin(ax), Math.cos(ax)];
  const ry = [Math.cos(ay), 0, -Math.sin(ay), 0, 1, 0, Math.sin(ay), 0, Math.cos(ay)];
  const rz = [Math.cos(az), Math.sin(az), 0, -Math.sin(az), Math.cos(az), 0, 0, 0, 1];
  const r = mul3(rz, mul3(ry, rx));
  const m = new Float64Array(16);
  for (let col = 0; col < 3; col++) {
    for (let row = 0; row < 3; row++) m[col * 4 + row] = r[col * 3 + row] * s[col];
  }
  m[12] = translate[0];
  m[13] = translate[1];
  m[14] = translate[2];
  m[15] = 1;
  return m;
}

function mul3(a, b) {
  const c = new Array(9).fill(0);
  for (let col = 0; col < 3; col++) {
    for (let row = 0; row < 3; row++) {
      for (let k = 0; k < 3; k++) c[col * 3 + row] += a[k * 3 + row] * b[col * 3 + k];
    }
  }
  return c;
}

/** The inverse transpose of m's upper 3×3 (column-major 3×3), for normals: the cofactor
 * matrix divided by the determinant. */
export function normalFromObject(m) {
  const a = [m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]];
  const c = Array.from({ length: 9 }, (_, i) => cofactor(a, i));
  const det = a[0] * c[0] + a[3] * c[3] + a[6] * c[6];
  return Float64Array.from(c, (v) => v / det);
}

/** Cofactor i (column-major) of the 3×3 a. */
function cofactor(a, i) {
  const col = Math.floor(i / 3);
  const row = i % 3;
  const at = (r, c) => a[c * 3 + r];
  const r0 = (row + 1) % 3;
  const r1 = (row + 2) % 3;
  const c0 = (col + 1) % 3;
  const c1 = (col + 2) % 3;
  return at(r0, c0) * at(r1, c1) - at(r0, c1) * at(r1, c0);
}

/** m · (p, 1), the affine part. */
export function transformPoint(m, p) {
  return [
    m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
    m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
    m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14],
  ];
}
