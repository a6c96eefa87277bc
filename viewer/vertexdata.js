// vertexdata.js: the server's "PHM2" vertex data and texture blocks, decoded into typed arrays
// over the bytes received (no copy). Used by mesh-worker.js (meshes) and api.js (textures).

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

