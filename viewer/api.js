// api.js: the server's API (see crates/phong-cli/src/view/api.rs).

async function check(res) {
  if (!res.ok) throw new Error((await res.text()) || `${res.status} ${res.statusText}`);
  return res;
}

/** Decodes the "PHM1" vertex data: {positions, normals, indices} typed arrays. */
export function parseVertexData(buf) {
  const magic = new TextDecoder().decode(new Uint8Array(buf, 0, 4));
  if (magic !== 'PHM1') throw new Error('not vertex data');
  const head = new Uint32Array(buf, 4, 2);
  const [nv, nt] = head;
  return {
    positions: new Float32Array(buf, 12, nv * 3),
    normals: new Float32Array(buf, 12 + nv * 12, nv * 3),
    indices: new Uint32Array(buf, 12 + nv * 24, nt * 3),
  };
}

/** The opened scene (SPEC §5 keys). */
export async function fetchScene() {
  return (await check(await fetch('/api/scene'))).json();
}

/** The `simplify` query parameter for an object's `simplify` key (a ratio or {triangles}). */
export function simplifyParam(s) {
  if (s === undefined || s === null) return '';
  return typeof s === 'number' ? String(s) : `triangles:${s.triangles}`;
}

/** Vertex data of a scene object's mesh or primitive (reduced as its `simplify` key asks). */
export async function fetchObjectMesh(o) {
  const q = new URLSearchParams();
  if (o.resolution && !o.mesh) q.set('resolution', o.resolution);
  if (o.simplify !== undefined) q.set('simplify', simplifyParam(o.simplify));
  const query = q.toString() ? `?${q}` : '';
  const url = o.mesh
    ? `/api/mesh/${encodeURIComponent(o.mesh)}${query}`
    : `/api/primitive/${o.primitive}${query}`;
  return parseVertexData(await (await check(await fetch(url))).arrayBuffer());
}

/** Uploads a mesh file; the server keeps it under `name` for CPU renders. */
export async function uploadMesh(name, bytes) {
  const res = await fetch(`/api/upload/${encodeURIComponent(name)}`, { method: 'POST', body: bytes });
  return parseVertexData(await (await check(res)).arrayBuffer());
}

/** The CPU renderer's PNG (bytes) of `scene` for one term. */
export async function renderCpu(scene, aov) {
  const res = await fetch(`/api/render?aov=${aov}`, { method: 'POST', body: JSON.stringify(scene) });
  return new Uint8Array(await (await check(res)).arrayBuffer());
}

/** The scene as the TOML `phong render` reads. */
export async function toToml(scene) {
  const res = await fetch('/api/toml', { method: 'POST', body: JSON.stringify(scene) });
  return (await check(res)).text();
}
