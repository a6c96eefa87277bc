// api.js: the server's API (see crates/phong-cli/src/view/api.rs). Mesh routes answer with
// "PHM2" vertex data, handed back as bytes: mesh-worker.js decodes them off the page's thread.

import { parseTexture } from './vertexdata.js';

async function check(res) {
  if (!res.ok) throw new Error((await res.text()) || `${res.status} ${res.statusText}`);
  return res;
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

/** The vertex data (bytes) of a scene object's mesh or primitive (reduced as its `simplify`
 * key asks). */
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
  return (await check(await fetch(url))).arrayBuffer();
}

/** Uploads a mesh file (a File or Blob: sent from where it lies, never read into the page);
 * the server keeps it under `name` for CPU renders. Resolves with its vertex data (bytes). */
export async function uploadMesh(name, file) {
  const res = await fetch(`/api/upload/${encodeURIComponent(name)}`, { method: 'POST', body: file });
  return (await check(res)).arrayBuffer();
}

/** A u32, little-endian. */
const u32 = (v) => {
  const b = new Uint8Array(4);
  new DataView(b.buffer).setUint32(0, v, true);
  return b;
};

/** Uploads mesh file `name` with the files it names (`files`: [[name, File or Blob]…], the
 * mesh among them) as one body: u32 count, then per file u32 name length, the name (UTF-8),
 * u32 size, the bytes, little-endian (see crates/phong-cli/src/view/upload_set.rs). The body is
 * a Blob of the files themselves, so none is read into the page. Resolves with the mesh's
 * vertex data (bytes). */
export async function uploadMeshSet(name, files) {
  const parts = [u32(files.length)];
  for (const [n, file] of files) {
    const encoded = new TextEncoder().encode(n);
    parts.push(u32(encoded.length), encoded, u32(file.size), file);
  }
  const res = await fetch(`/api/upload-set/${encodeURIComponent(name)}`, { method: 'POST', body: new Blob(parts) });
  return (await check(res)).arrayBuffer();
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
