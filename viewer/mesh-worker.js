// mesh-worker.js: a module Worker that turns the server's vertex data into the arrays the page
// uploads, so that a mesh of a million triangles never holds the page's thread: it decodes the
// bytes (vertexdata.js) and builds the unique-edge wireframe, and on request the per-corner
// arrays of one placement (meshbuild.js). It keeps each decoded mesh, by the page's key, to
// build those from. Requests are {id, op, …}; each answer is {id, …} or {id, error}.

import { parseVertexData } from './vertexdata.js';
import { cornerArrays, uniqueEdges } from './meshbuild.js';

const meshes = new Map();

/** The buffers of `arrays` (an object of typed arrays), handed over without a copy. */
const buffersOf = (arrays) => Object.values(arrays).map((a) => a.buffer);

const ops = {
  /** {key, bytes} → {mesh, edges}: both handed over to the page (no copy on its side); the
   * worker keeps a copy of the mesh to build from. */
  decode({ key, bytes }) {
    meshes.set(key, parseVertexData(bytes.slice(0)));
    const mesh = parseVertexData(bytes);
    const edges = uniqueEdges(mesh.indices, mesh.positions.length / 3);
    return [{ mesh, edges }, [bytes, edges.buffer]];
  },
  /** {key, m} → {arrays}: cornerArrays of mesh `key` placed by `m`. */
  corners({ key, m }) {
    const mesh = meshes.get(key);
    if (!mesh) throw new Error(`${key} is not decoded`);
    const arrays = cornerArrays(mesh, m);
    return [{ arrays }, buffersOf(arrays)];
  },
  /** {key} → {}: the mesh is no longer needed. */
  forget({ key }) {
    meshes.delete(key);
    return [{}, []];
  },
};

self.onmessage = ({ data }) => {
  try {
    const [answer, transfer] = ops[data.op](data);
    self.postMessage({ id: data.id, ...answer }, transfer);
  } catch (e) {
    self.postMessage({ id: data.id, error: e.message });
  }
};
