// exposure.js: how bright a term image is shown. The ambient, diffuse and specular images hold
// the CPU's values (round(255·term)), which can be nearly black (ka·Ia ≈ 0.09 is 23 of 255).
// An exposure of E stops shows them 2^E times brighter; auto-normalise finds the factor that
// makes the brightest drawn pixel (the background aside) just white, from the image itself: a
// clipped image is drawn darker until nothing clips, then scaled by 255 over its brightest
// code. Every other image is shown as the CPU writes it.

/** The exposure slider's range, in stops. */
export const EXPOSURE_STOPS = [-4, 8];
/** The factors auto-normalise keeps to. */
const AUTO_RANGE = [2 ** -8, 2 ** 12];
/** The brightest codes auto-normalise settles for (255 may be clipped). */
const SETTLED = [245, 254];

/** The factor of `ui.exposure` stops. */
export const stopsFactor = (stops) => 2 ** stops;

/** The brightest channel code of RGBA `image` over the pixels that are not the background
 * (`bg`: its RGB codes). */
export function brightest(image, bg) {
  const d = image.data;
  let max = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - bg[0]) <= 1 && Math.abs(d[i + 1] - bg[1]) <= 1 && Math.abs(d[i + 2] - bg[2]) <= 1) continue;
    max = Math.max(max, d[i], d[i + 1], d[i + 2]);
  }
  return max;
}

/** The factor to draw at next, given the image drawn at `factor` has brightest code `max`:
 * `factor` itself once the brightest is in SETTLED (or nothing is lit). */
export function nextAutoFactor(factor, max) {
  if (max === 0 || (max >= SETTLED[0] && max <= SETTLED[1])) return factor;
  // A clipped image says only that the factor is too high; otherwise the value under the
  // brightest code is below (max + 0.5) / 255 of the way to white.
  const next = max >= 255 ? factor / 4 : (factor * SETTLED[1]) / (max + 0.5);
  return Math.min(Math.max(next, AUTO_RANGE[0]), AUTO_RANGE[1]);
}
