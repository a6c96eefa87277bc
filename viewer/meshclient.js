// meshclient.js: the page's side of mesh-worker.js: each request a promise of the worker's
// answer.

export class MeshClient {
  constructor() {
    this.worker = new Worker(new URL('./mesh-worker.js', import.meta.url), { type: 'module' });
    this.next = 1;
    this.waiting = new Map();
    this.worker.onmessage = ({ data }) => {
      const { resolve, reject } = this.waiting.get(data.id);
      this.waiting.delete(data.id);
      if (data.error) reject(new Error(data.error));
      else resolve(data);
    };
  }

  request(op, args, transfer = []) {
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker.postMessage({ id, op, ...args }, transfer);
    });
  }

  /** The vertex data `bytes` (handed over) decoded, kept as `key`: {mesh, edges}. */
  decode(key, bytes) {
    return this.request('decode', { key, bytes }, [bytes]);
  }

  /** The per-corner arrays of mesh `key` placed by `m` (see meshbuild.js's cornerArrays). */
  async corners(key, m) {
    return (await this.request('corners', { key, m: Array.from(m) })).arrays;
  }
}
