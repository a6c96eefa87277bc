// frames.js: draws only the latest state, and shows a frame only once the GPU has drawn it.
// A change asks for a frame; the frame is drawn (into the renderer's image) at the next
// animation frame, and only once the GPU has finished the frame before it (a fence), so the
// changes that come in while a frame is being drawn fold into the next one: however many
// slider moves arrive, the page draws the state as it is when the GPU is free, never a queue
// of the states in between. A drawn frame is presented (copied to the canvas, with what is
// drawn over it) in a later animation frame, once its fence has passed: showing a canvas waits
// for every command given before it, so presenting in the task that drew a frame would hold
// the page's thread for as long as the GPU draws; a task that presents draws nothing else.

export class FrameScheduler {
  /** `draw(time)` draws the current state (it may call `request()` to ask for another frame:
   * auto-rotation); `present()` shows the last frame drawn. */
  constructor(gl, draw, present) {
    this.gl = gl;
    this.draw = draw;
    this.present = present;
    /** A change has not been drawn yet. */
    this.dirty = false;
    /** A frame drawn, or what is drawn over it, has not been shown yet. */
    this.stale = false;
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

  /** Asks for the last frame to be shown again (what is drawn over it changed). */
  requestPresent() {
    this.stale = true;
    this.schedule();
  }

  /** Whether a change is still to be drawn or shown. */
  get busy() {
    return this.dirty || this.stale;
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
    if (!this.dirty && !this.stale) return;
    if (!this.previousDone()) {
      this.schedule();
      return;
    }
    if (this.stale) {
      this.stale = false;
      this.present();
      if (this.dirty) this.schedule();
      return;
    }
    this.dirty = false;
    // `draw` returns false when it drew nothing (what it needs is still being built).
    if (this.draw(time) === false) return;
    const gl = this.gl;
    this.fence = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
    gl.flush();
    this.stale = true;
    this.schedule();
  }
}
