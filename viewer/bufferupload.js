// bufferupload.js: GL buffers filled a piece per task. A large bufferData holds the page's
// thread while the bytes go to the GPU process, and longer still when that process is busy
// drawing (the copy waits for room in the shared transfer memory). So a large array is given
// its storage first, then copied a piece at a time, each piece in its own task and only once
// the GPU has taken the previous one (a fence, polled without waiting): the thread never
// waits on the GPU, and frames can be drawn between the pieces.

/** Bytes copied per task. */
const PIECE = 1 << 22;

/** Resolves once the GPU has run every command given so far, polling once a task. */
async function gpuPassed(gl) {
  const fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
  gl.flush();
  try {
    // The fence's state is updated between tasks, so each poll is a task of its own.
    do await new Promise((resolve) => setTimeout(resolve, 4));
    while (gl.clientWaitSync(fence, 0, 0) === gl.TIMEOUT_EXPIRED);
  } finally {
    gl.deleteSync(fence);
  }
}

/** A new buffer for `target` holding `data` (a typed array), filled as above. */
export async function uploadBuffer(gl, target, data) {
  const buffer = gl.createBuffer();
  gl.bindBuffer(target, buffer);
  if (data.byteLength <= PIECE) {
    gl.bufferData(target, data, gl.STATIC_DRAW);
    return buffer;
  }
  gl.bufferData(target, data.byteLength, gl.STATIC_DRAW);
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  for (let at = 0; at < bytes.length; at += PIECE) {
    await gpuPassed(gl);
    gl.bindBuffer(target, buffer);
    gl.bufferSubData(target, at, bytes.subarray(at, Math.min(at + PIECE, bytes.length)));
  }
  await gpuPassed(gl);
  return buffer;
}

/** Buffers for each typed array of `arrays` ({name: array}), uploaded one after another:
 * {name: buffer}. */
export async function uploadBuffers(gl, target, arrays) {
  const out = {};
  for (const [name, data] of Object.entries(arrays)) out[name] = await uploadBuffer(gl, target, data);
  return out;
}
