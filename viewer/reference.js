// reference.js: the CPU reference. Takes the current view rendered by the library's renderer
// (through the API, at the canvas size) and shows it beside the WebGL image with a difference
// image (|a − b| × 4) and the PSNR between the two (8-bit RGB).

/** PSNR in dB of two RGBA images over their RGB channels (Infinity when identical). */
export function psnr(a, b) {
  let sum = 0;
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    for (let c = 0; c < 3; c++) {
      const d = a.data[i + c] - b.data[i + c];
      sum += d * d;
      n++;
    }
  }
  return sum === 0 ? Infinity : 10 * Math.log10((255 * 255) / (sum / n));
}

/** |a − b| × 4 per channel. */
export function difference(a, b) {
  const out = new ImageData(a.width, a.height);
  for (let i = 0; i < a.data.length; i += 4) {
    for (let c = 0; c < 3; c++) out.data[i + c] = Math.abs(a.data[i + c] - b.data[i + c]) * 4;
    out.data[i + 3] = 255;
  }
  return out;
}

/** The pixels of PNG bytes, as drawn unconverted into a canvas. */
export async function decodePng(bytes) {
  const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }), {
    colorSpaceConversion: 'none', premultiplyAlpha: 'none',
  });
  const c = new OffscreenCanvas(bitmap.width, bitmap.height);
  const g = c.getContext('2d', { colorSpace: 'srgb' });
  g.drawImage(bitmap, 0, 0);
  return g.getImageData(0, 0, bitmap.width, bitmap.height);
}

function show(canvas, image) {
  canvas.width = image.width;
  canvas.height = image.height;
  canvas.getContext('2d').putImageData(image, 0, 0);
}

/** Compares the CPU's image (`pngBytes`: a promise of the PNG the server renders, api.js
 * renderCpu) with `glImage`; fills the reference panel and returns {png, cpu, psnr}. */
export async function compare(pngBytes, glImage, panel) {
  const png = await pngBytes;
  const cpu = await decodePng(png);
  const value = psnr(glImage, cpu);
  show(panel.querySelector('#ref-gl'), glImage);
  show(panel.querySelector('#ref-cpu'), cpu);
  show(panel.querySelector('#ref-diff'), difference(glImage, cpu));
  panel.querySelector('#psnr').value = Number.isFinite(value) ? `${value.toFixed(2)} dB` : '∞ (identical)';
  panel.open = true;
  return { png, cpu, psnr: value };
}
