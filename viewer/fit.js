// fit.js: the image as large as its box allows. The canvas keeps the image's own size in
// pixels (the scene's render.width × height, which the CPU reference renders too) and is shown
// scaled to fit the view box, its aspect kept, centred; the box is what the stage leaves once
// the tools under it take their height, so the whole image is always in the window. With "size
// follows the window" the image size itself becomes the box's size in device pixels.

/** The largest side the viewer draws (the width and height controls' maximum). */
export const MAX_SIDE = 4096;
/** The smallest side (the controls' minimum). */
export const MIN_SIDE = 16;

/** Shows `canvas` as large as fits in `box`, its aspect kept, centred horizontally. */
export function fitCanvas(canvas, box) {
  const { clientWidth: boxW, clientHeight: boxH } = box;
  if (!canvas.width || !canvas.height || !boxW || !boxH) return;
  const s = Math.min(boxW / canvas.width, boxH / canvas.height);
  const w = Math.max(1, Math.floor(canvas.width * s));
  const h = Math.max(1, Math.floor(canvas.height * s));
  Object.assign(canvas.style, { width: `${w}px`, height: `${h}px`, left: `${Math.floor((boxW - w) / 2)}px`, top: '0px' });
}

/** Places `overlay` exactly over `canvas` (both in the view box). */
export function coverCanvas(overlay, canvas) {
  for (const k of ['left', 'top', 'width', 'height']) overlay.style[k] = canvas.style[k];
}

/** The image size that fills `box` pixel for pixel: its size in device pixels, each side
 * within [MIN_SIDE, MAX_SIDE]. */
export function boxImageSize(box) {
  const dpr = window.devicePixelRatio || 1;
  const side = (css) => Math.min(Math.max(Math.round(css * dpr), MIN_SIDE), MAX_SIDE);
  return [side(box.clientWidth), side(box.clientHeight)];
}

/** Calls `resized()` whenever `box` changes size (the window, or the tools opening). */
export function watchBox(box, resized) {
  new ResizeObserver(() => resized()).observe(box);
}
