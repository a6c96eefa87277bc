// frames.js: draws only the latest state. A change asks for a frame; the frame is drawn at the
// next animation frame, and only once the GPU has finished the frame before it (a fence), so
// the changes that come in while a frame is being drawn fold into the next one: however many
// slider moves arrive, the page draws the state as it is when the GPU is free, never a queue
// of the states in between.

export class FrameScheduler {
  /** `draw(time)` draws the current state; it may call `request()` to ask for another frame
   * (auto-rotation). */
  constructor(gl, draw) {
    this.gl = gl;
    this.draw = draw;
    /** A change has not been drawn yet. */
    this.dirty = false;
    /** An animation frame callback is pending. */
    this.scheduled = false;
    /** The fence after the last frame's commands; null once the GPU has passed it. */
    this.fence = null;
  }

  /** Asks for a frame of the state as it will be then. */
  request() {
    this.dirty = true;
    this.schedule();
  }

  /** Whether a change is still to be drawn. */
  get busy() {
    return this.dirty;
  }

  schedule() {
    if (this.scheduled) return;
    this.scheduled = true;
    requestAnimationFrame((time) => this.run(time));
  }

  /** Whether the GPU has finished the previous frame (polls without blocking). */
  previousDone() {
    if (!this.fence) return true;
    const gl = this.gl;
    if (gl.clientWaitSync(this.fence, 0, 0) === gl.TIMEOUT_EXPIRED) return false;
    gl.deleteSync(this.fence);
    this.fence = null;
    return true;
  }

  run(time) {
    this.scheduled = false;
    if (!this.dirty) return;
    if (!this.previousDone()) {
      this.schedule();
      return;
    }
    this.dirty = false;
    this.draw(time);
    const gl = this.gl;
    this.fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
    gl.flush();
  }
}
