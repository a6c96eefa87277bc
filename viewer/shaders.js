// shaders.js: the GLSL as the editor shows it and as the compiler reads it. phong.vert's line
// `#include "phong.frag" model` is replaced by phong.frag's model region (so the model exists
// once in GLSL); the compiler's messages name lines of that expanded text, so each is turned
// back into the file and line shown in the editor.

const INCLUDE = /^#include "phong\.frag" model\s*$/;
const REGION_START = '// #region model';
const REGION_END = '// #endregion model';

/** The lines of phong.frag's model region, and the shown line number of its first. */
function region(frag) {
  const lines = frag.split('\n');
  const start = lines.findIndex((l) => l.trim() === REGION_START);
  const end = lines.findIndex((l, i) => i > start && l.trim() === REGION_END);
  if (start < 0 || end < 0) return { lines: [], first: 0 };
  return { lines: lines.slice(start + 1, end), first: start + 2 };
}

/** The fragment shader's model region (the GLSL port of shading/phong.rs). */
export function modelRegion(frag) {
  const r = region(frag);
  return r.lines.length ? `${r.lines.join('\n')}\n` : '';
}

/** The vertex shader with the model pasted in: {source, origin}, where origin(n) is the
 * {file, line} shown in the editor that line n of `source` (from 1) comes from. */
export function expandVertex(vert, frag) {
  const lines = vert.split('\n');
  const at = lines.findIndex((l) => INCLUDE.test(l));
  if (at < 0) return { source: vert, origin: (n) => ({ file: 'phong.vert', line: n }) };
  const model = region(frag);
  const source = [...lines.slice(0, at), ...model.lines, ...lines.slice(at + 1)].join('\n');
  const origin = (n) => {
    if (n <= at) return { file: 'phong.vert', line: n };
    if (n <= at + model.lines.length) return { file: 'phong.frag', line: model.first + (n - at - 1), included: true };
    return { file: 'phong.vert', line: n - model.lines.length + 1 };
  };
  return { source, origin };
}

/** A compiler log with each `ERROR: 0:N:` turned into `ERROR: FILE:LINE:` of the shown text
 * (`origin` as expandVertex gives it); returns {text, lines: [{file, line}]}. */
export function locateLog(log, origin) {
  const lines = [];
  const text = log.replace(/\b(ERROR|WARNING): \d+:(\d+):/g, (_, kind, n) => {
    const o = origin(Number(n));
    lines.push(o);
    const where = o.included ? ` (the model region phong.vert includes)` : '';
    return `${kind}: ${o.file}:${o.line}${where}:`;
  });
  return { text: text.trim(), lines };
}
