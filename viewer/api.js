// api.js: the server's API (see crates/phong-cli/src/view/api.rs).

async function check(res) {
  if (!res.ok) throw new Error((await res.text()) || `${res.status} ${res.statusText}`);
  return res;
}

/** Decodes the "PHM2" vertex data (see crates/phong-cli/src/view/vertex.rs): {positions,
 * normals, uvs, indices} typed arrays, `groups` ([{first, count, material}] runs of triangles),
 * the file's `materials` and their `textures` ({width, height, texels} RGBA8, row 0 at v = 0). */
export function parseVertexData(buf) {
  const magic = new TextDecoder().decode(new Uint8Array(buf, 0, 4));
  if (magic !== 'PHM2') throw new Error('not vertex data');
  const [nv, nt, ng, jsonLen, nTex] = new Uint32Array(buf, 4, 5);
  let at = 24;
  const take = (Type, count) => {
    const a = new Type(buf, at, count);
    at += count * 4;
    return a;
  };
  const positions = take(Float32Array, nv * 3);
  const normals = take(Float32Array, nv * 3);
  const uvs = take(Float32Array, nv * 2);
  const indices = take(Uint32Array, nt * 3);
  const g = take(Uint32Array, ng * 3);
  const groups = [];
  for (let i = 0; i < ng; i++) {
    groups.push({ first: g[i * 3], count: g[i * 3 + 1], material: g[i * 3 + 2] === 0xffffffff ? null : g[i * 3 + 2] });
  }
  const materials = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, at, jsonLen)));
  at += jsonLen;
  const textures = [];
  for (let i = 0; i < nTex; i++) {
    const texture = parseTexture(buf, at);
    at += 8 + texture.texels.length;
    textures.push(texture);
  }
  return { positions, normals, uvs, indices, groups, materials, textures };
}

/** A texture block: u32 width, u32 height, RGBA8 texels. */
export function parseTexture(buf, at = 0) {
  const [width, height] = new Uint32Array(buf, at, 2);
  return { width, height, texels: new Uint8Array(buf, at + 8, width * height * 4) };
}

/** A texture the scene names in an object's `material.texture`. */
export async function fetchTexture(name) {
  return parseTexture(await (await check(await fetch(`/api/texture/${encodeURIComponent(name)}`))).arrayBuffer());
}

/** What the server accepts (GET /api/limits): {upload_bytes, scene_bytes, max_pixels,
 * max_image_side}. */
export async function fetchLimits() {
  return (await check(await fetch('/api/limits'))).json();
}

/** The opened scene (SPEC §5 keys). */
export async function fetchScene() {
  return (await check(await fetch('/api/scene'))).json();
}

/** The scene checked by the server's scene rules (POST /api/check): {scene, warnings} with
 * every key filled in, or {error} with the message the CLI prints for it. */
export async function checkScene(scene) {
  const res = await fetch('/api/check', { method: 'POST', body: JSON.stringify(scene, null, 1) });
  const verdict = await (await check(res)).json();
  return verdict.error ? { error: verdict.error.trim() } : verdict;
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
  if (o.normals) q.set('normals', o.normals);
  if (o.crease_angle !== undefined && o.crease_angle !== null) q.set('crease_angle', o.crease_angle);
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

/** Uploads mesh file `name` with the files it names (`files`: [[name, ArrayBuffer]…], the mesh
 * among them) as one body: u32 count, then per file u32 name length, the name (UTF-8), u32 size,
 * the bytes, little-endian (see crates/phong-cli/src/view/upload_set.rs). */
export async function uploadMeshSet(name, files) {
  const encoded = files.map(([n, bytes]) => [new TextEncoder().encode(n), new Uint8Array(bytes)]);
  const size = 4 + encoded.reduce((sum, [n, b]) => sum + 8 + n.length + b.length, 0);
  const body = new Uint8Array(size);
  const view = new DataView(body.buffer);
  view.setUint32(0, files.length, true);
  let at = 4;
  for (const [n, b] of encoded) {
    view.setUint32(at, n.length, true);
    body.set(n, at + 4);
    at += 4 + n.length;
    view.setUint32(at, b.length, true);
    body.set(b, at + 4);
    at += 4 + b.length;
  }
  const res = await fetch(`/api/upload-set/${encodeURIComponent(name)}`, { method: 'POST', body });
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
