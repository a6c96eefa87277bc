// lights.js: the lights panel (add, remove; point / directional / spot; colour, intensity,
// position, direction, cone, attenuation, casts shadows) and a live plot of each light's f_att(d).

import { button, checkbox, color, forget, group, select, slider } from './ui.js';

const TYPES = [['point', 'point'], ['directional', 'directional'], ['spot', 'spot']];
const MODELS = [['window', 'window'], ['inverse_square', 'inverse square'], ['quadratic', 'quadratic (kc, kl, kq)'], ['none', 'none']];

/** f_att(d), as shading/phong.rs's Attenuation::factor. */
export function attenuation(att, d) {
  const a = att || { model: 'window', radius: 20 };
  if (a.model === 'window') {
    const x = d / (a.radius ?? 20);
    return Math.max(1 - x * x, 0);
  }
  if (a.model === 'inverse_square') return 1 / (d * d);
  if (a.model === 'quadratic') return 1 / ((a.constant ?? 1) + (a.linear ?? 0) * d + (a.quadratic ?? 0) * d * d);
  return 1;
}

/** Keeps only the keys the scene format allows for the light's type and model. */
function tidy(l) {
  if (l.type === 'directional') {
    delete l.position;
    delete l.attenuation;
  } else {
    l.position ??= [2, 4, 3];
    l.attenuation ??= { model: 'window', radius: 20 };
  }
  if (l.type === 'point') delete l.direction;
  else l.direction ??= [0, -1, 0];
  if (l.type !== 'spot') {
    delete l.inner_angle;
    delete l.outer_angle;
  } else {
    l.inner_angle ??= 20;
    l.outer_angle ??= 30;
  }
  const a = l.attenuation;
  if (!a) return;
  if (a.model === 'window') a.radius ??= 20;
  else delete a.radius;
  for (const [k, v] of [['constant', 1], ['linear', 0], ['quadratic', 0]]) {
    if (a.model === 'quadratic') a[k] ??= v;
    else delete a[k];
  }
}

/** Draws f_att over d ∈ [0, d_max] on a small canvas. */
function plot(canvas, l) {
  const g = canvas.getContext('2d');
  const { width: w, height: h } = canvas;
  g.fillStyle = '#111';
  g.fillRect(0, 0, w, h);
  const a = l.attenuation || { model: 'none' };
  const dMax = a.model === 'window' ? (a.radius ?? 20) * 1.25 : 20;
  g.strokeStyle = '#555';
  g.strokeRect(0.5, 0.5, w - 1, h - 1);
  g.strokeStyle = '#fc6';
  g.beginPath();
  for (let x = 0; x <= w; x++) {
    const f = Math.min(attenuation(l.type === 'directional' ? null : a, (x / w) * dMax), 1.2);
    const y = h - 4 - (f / 1.2) * (h - 8);
    x ? g.lineTo(x, y) : g.moveTo(x, y);
  }
  g.stroke();
  g.fillStyle = '#ccc';
  g.font = '10px sans-serif';
  g.fillText(`f_att(d), d = 0 … ${dMax.toFixed(1)}`, 4, 12);
}

function vecSliders(box, id, label, v, range, step, changed) {
  ['x', 'y', 'z'].forEach((axis, k) => slider(box, {
    id: `${id}-${axis}`, label: `${label} ${axis.toUpperCase()}`, min: -range, max: range, step,
    get: () => v()[k], set: (x) => (v()[k] = x), changed,
  }));
}

/** The indices of the lights whose group is folded. */
const folded = new Set();

/** One light's controls. */
function lightBox(root, app, i, rebuild) {
  const l = () => app.scene.lights[i];
  // Folded lights stay folded when the panel is rebuilt (a light added, removed or retyped).
  const box = group(root, { className: 'light', title: `Light ${i + 1}`, isOpen: () => !folded.has(i),
    toggled: (open) => (open ? folded.delete(i) : folded.add(i)) });
  box.id = `light${i}`;
  const canvas = Object.assign(document.createElement('canvas'), { width: 220, height: 70, id: `light${i}-plot` });
  canvas.setAttribute('aria-label', `attenuation plot of light ${i + 1}`);
  const changed = () => {
    plot(canvas, l());
    app.changed();
  };
  select(box, { id: `light${i}-type`, label: 'type', options: TYPES, get: () => l().type || 'point',
    set: (t) => { l().type = t; tidy(l()); }, changed: () => { rebuild(); app.changed(); } });
  color(box, { id: `light${i}-color`, label: 'colour', get: () => l().color, set: (c) => (l().color = c), changed });
  slider(box, { id: `light${i}-intensity`, label: 'intensity', min: 0, max: 4, step: 0.01,
    get: () => l().intensity, set: (v) => (l().intensity = v), changed });
  if (l().type !== 'directional') vecSliders(box, `light${i}-pos`, 'position', () => l().position, 10, 0.01, changed);
  if ((l().type || 'point') !== 'point') vecSliders(box, `light${i}-dir`, 'direction', () => l().direction, 1, 0.01, changed);
  if (l().type === 'spot') {
    slider(box, { id: `light${i}-inner`, label: 'inner angle', min: 0, max: 89, step: 0.5,
      get: () => l().inner_angle, set: (v) => (l().inner_angle = Math.min(v, l().outer_angle - 0.5)), changed });
    slider(box, { id: `light${i}-outer`, label: 'outer angle', min: 1, max: 90, step: 0.5,
      get: () => l().outer_angle, set: (v) => (l().outer_angle = Math.max(v, l().inner_angle + 0.5)), changed });
  }
  if (l().attenuation) attenuationControls(box, l, i, changed, rebuild, app);
  // SPEC §7: a light's `shadows` (default true) applies where render.shadows is not none.
  checkbox(box, { id: `light${i}-shadows`, label: 'casts shadows', get: () => l().shadows !== false,
    set: (v) => (l().shadows = v), changed });
  box.append(canvas);
  plot(canvas, l());
  button(box, { id: `light${i}-remove`, label: `remove light ${i + 1}`, click: () => {
    app.scene.lights.splice(i, 1);
    folded.clear();
    rebuild();
    app.changed();
  } });
}

function attenuationControls(box, l, i, changed, rebuild, app) {
  const a = () => l().attenuation;
  select(box, { id: `light${i}-att`, label: 'attenuation', options: MODELS, get: () => a().model,
    set: (m) => { a().model = m; tidy(l()); }, changed: () => { rebuild(); app.changed(); } });
  if (a().model === 'window') {
    slider(box, { id: `light${i}-radius`, label: 'radius r', min: 0.1, max: 50, step: 0.1,
      get: () => a().radius, set: (v) => (a().radius = v), changed });
  }
  if (a().model === 'quadratic') {
    for (const [k, name, max] of [['constant', 'kc', 2], ['linear', 'kl', 2], ['quadratic', 'kq', 1]]) {
      slider(box, { id: `light${i}-${name}`, label: name, min: 0, max, step: 0.001,
        get: () => a()[k], set: (v) => {
          a()[k] = v;
          if (!a().constant && !a().linear && !a().quadratic) a().constant = 0.001;
        }, changed });
    }
  }
}

/** (Re)builds the lights panel in `root`. */
export function buildLights(root, app) {
  const rebuild = () => buildLights(root, app);
  forget(root);
  root.replaceChildren();
  app.scene.lights.forEach((_, i) => lightBox(root, app, i, rebuild));
  const add = button(root, { id: 'light-add', label: 'add light', click: () => {
    const l = { type: 'point', color: [1, 1, 1], intensity: 1 };
    tidy(l);
    app.scene.lights.push(l);
    rebuild();
    app.changed();
  } });
  add.disabled = app.scene.lights.length >= 8;
}
