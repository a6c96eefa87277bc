// meshbuild.js: the vertex arrays a mesh is drawn with beyond its indexed ones, built from its
// decoded vertex data (vertexdata.js) by mesh-worker.js, off the page's thread.

/** Each edge of the triangles `indices` once (the two vertex indices, smaller first), as LINES
 * indices: an edge two triangles share is drawn once, and an edge of a degenerate triangle
 * that joins a vertex to itself not at all. `vertices` is the vertex count (edges are sorted by
 * lo · vertices + hi, exact in a double for fewer than 2^26 vertices). */
export function uniqueEdges(indices, vertices) {
  const keys = new Float64Array(indices.length);
  let n = 0;
  for (let t = 0; t < indices.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = indices[t + k];
      const b = indices[t + ((k + 1) % 3)];
      if (a !== b) keys[n++] = a < b ? a * vertices + b : b * vertices + a;
    }
  }
  const sorted = keys.subarray(0, n).sort();
  let unique = 0;
  for (let i = 0; i < n; i++) if (i === 0 || sorted[i] !== sorted[i - 1]) unique++;
  const edges = new Uint32Array(unique * 2);
  for (let i = 0, e = 0; i < n; i++) {
    if (i > 0 && sorted[i] === sorted[i - 1]) continue;
    const lo = Math.floor(sorted[i] / vertices);
    edges[e++] = lo;
    edges[e++] = sorted[i] - lo * vertices;
  }
  return edges;
}

/** The mesh {positions, normals, uvs, indices} with one vertex per triangle corner, placed by
 * `m` (world from object, column-major): {positions, normals, uvs} of each corner (object
 * space) and {centroids, faces}: the triangle's world centroid and unit face normal at each of
 * its corners, as flat.rs's flat_sample computes them (corners placed in doubles and rounded to
 * floats, then the centroid and the normalised cross product in doubles; the same operations
 * in the same order as mat.js's transformPoint, sub, cross and normalize). Flat shading draws
 * these, and so do Phong and Gouraud shading under shadows (the lookup takes the face normal,
 * SPEC §7). */
export function cornerArrays({ positions, normals, uvs, indices }, m) {
  const n = indices.length;
  const pos = new Float32Array(n * 3);
  const nor = new Float32Array(n * 3);
  const uv = new Float32Array(n * 2);
  const cen = new Float32Array(n * 3);
  const face = new Float32Array(n * 3);
  const w = new Float64Array(9);
  for (let t = 0; t < n; t += 3) {
    for (let k = 0; k < 3; k++) {
      const v = indices[t + k];
      const [x, y, z] = [positions[v * 3], positions[v * 3 + 1], positions[v * 3 + 2]];
      w[k * 3] = Math.fround(m[0] * x + m[4] * y + m[8] * z + m[12]);
      w[k * 3 + 1] = Math.fround(m[1] * x + m[5] * y + m[9] * z + m[13]);
      w[k * 3 + 2] = Math.fround(m[2] * x + m[6] * y + m[10] * z + m[14]);
      const c = t + k;
      pos[c * 3] = x;
      pos[c * 3 + 1] = y;
      pos[c * 3 + 2] = z;
      nor[c * 3] = normals[v * 3];
      nor[c * 3 + 1] = normals[v * 3 + 1];
      nor[c * 3 + 2] = normals[v * 3 + 2];
      uv[c * 2] = uvs[v * 2];
      uv[c * 2 + 1] = uvs[v * 2 + 1];
    }
    const cx = (w[0] + w[3] + w[6]) / 3;
    const cy = (w[1] + w[4] + w[7]) / 3;
    const cz = (w[2] + w[5] + w[8]) / 3;
    const [ax, ay, az] = [w[3] - w[0], w[4] - w[1], w[5] - w[2]];
    const [bx, by, bz] = [w[6] - w[0], w[7] - w[1], w[8] - w[2]];
    let fx = ay * bz - az * by;
    let fy = az * bx - ax * bz;
    let fz = ax * by - ay * bx;
    const l = Math.hypot(fx, fy, fz);
    if (l > 0) {
      const s = 1 / l;
      [fx, fy, fz] = [fx * s, fy * s, fz * s];
    } else {
      [fx, fy, fz] = [0, 0, 0];
    }
    for (let k = 0; k < 3; k++) {
      const c = (t + k) * 3;
      cen[c] = cx;
      cen[c + 1] = cy;
      cen[c + 2] = cz;
      face[c] = fx;
      face[c + 1] = fy;
      face[c + 2] = fz;
    }
  }
  return { positions: pos, normals: nor, uvs: uv, centroids: cen, faces: face };
}
