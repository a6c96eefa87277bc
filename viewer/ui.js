// ui.js: labelled controls that show their values and work from the keyboard (native range,
// select, checkbox, colour and number inputs). Each control reads its value through `get` and
// writes through `set`; `refresh()` re-reads every control after the state changed elsewhere.

const refreshers = [];

/** Re-reads every control from the state. */
export function refreshAll() {
  for (const r of refreshers) r();
}

/** Drops the refreshers of controls inside `root` (before it is rebuilt). */
export function forget(root) {
  for (let i = refreshers.length - 1; i >= 0; i--) {
    if (refreshers[i].root && root.contains(refreshers[i].root)) refreshers.splice(i, 1);
  }
}

function row(parent, id, label) {
  const div = document.createElement('div');
  div.className = 'row';
  const l = document.createElement('label');
  l.htmlFor = id;
  l.textContent = label;
  div.append(l);
  parent.append(div);
  return div;
}

function register(input, refresh) {
  refresh.root = input;
  refreshers.push(refresh);
  refresh();
}

const fmt = (v) => (Math.abs(v) >= 100 ? v.toFixed(0) : Number(v.toFixed(3)).toString());

/** A slider with its value shown beside it. */
export function slider(parent, { id, label, min, max, step, get, set, changed }) {
  const div = row(parent, id, label);
  const input = Object.assign(document.createElement('input'), { type: 'range', id, min, max, step });
  const out = document.createElement('output');
  out.htmlFor = id;
  div.append(input, out);
  input.addEventListener('input', () => {
    set(parseFloat(input.value));
    out.value = fmt(get());
    changed();
  });
  register(input, () => {
    input.value = get();
    out.value = fmt(get());
  });
  return input;
}

/** A number field (for values without a natural range). */
export function number(parent, { id, label, min, max, step, get, set, changed }) {
  const div = row(parent, id, label);
  const input = Object.assign(document.createElement('input'), { type: 'number', id, step });
  if (min !== undefined) input.min = min;
  if (max !== undefined) input.max = max;
  div.append(input);
  input.addEventListener('change', () => {
    const v = parseFloat(input.value);
    if (Number.isFinite(v) && (min === undefined || v >= min) && (max === undefined || v <= max)) {
      set(v);
      changed();
    } else {
      input.value = get();
    }
  });
  register(input, () => (input.value = get()));
  return input;
}

const toHex = (rgb) => `#${rgb.map((c) => Math.round(Math.min(Math.max(c, 0), 1) * 255).toString(16).padStart(2, '0')).join('')}`;
const fromHex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);

/** A colour picker for a linear RGB triple (the hex code is the value × 255). */
export function color(parent, { id, label, get, set, changed }) {
  const div = row(parent, id, label);
  const input = Object.assign(document.createElement('input'), { type: 'color', id });
  const out = document.createElement('output');
  out.htmlFor = id;
  div.append(input, out);
  input.addEventListener('input', () => {
    set(fromHex(input.value));
    out.value = input.value;
    changed();
  });
  register(input, () => {
    input.value = toHex(get());
    out.value = input.value;
  });
  return input;
}

/** A drop-down menu; `options` is a list of [value, text] or a function returning one. */
export function select(parent, { id, label, options, get, set, changed }) {
  const div = row(parent, id, label);
  const input = Object.assign(document.createElement('select'), { id });
  div.append(input);
  input.addEventListener('change', () => {
    set(input.value);
    changed();
  });
  register(input, () => {
    const opts = typeof options === 'function' ? options() : options;
    input.replaceChildren(...opts.map(([v, t]) => new Option(t, v)));
    input.value = get();
  });
  return input;
}

/** A checkbox. */
export function checkbox(parent, { id, label, get, set, changed }) {
  const div = row(parent, id, label);
  div.classList.add('check');
  const input = Object.assign(document.createElement('input'), { type: 'checkbox', id });
  div.append(input);
  input.addEventListener('change', () => {
    set(input.checked);
    changed();
  });
  register(input, () => (input.checked = get()));
  return input;
}

/** A foldable group of controls, open unless `isOpen()` says otherwise; `toggled(open)` is
 * told when it folds or unfolds. */
export function group(parent, { className, title, isOpen = () => true, toggled = () => {} }) {
  const box = Object.assign(document.createElement('details'), { className, open: isOpen() });
  box.append(Object.assign(document.createElement('summary'), { textContent: title }));
  box.addEventListener('toggle', () => toggled(box.open));
  parent.append(box);
  return box;
}

/** A button. */
export function button(parent, { id, label, click }) {
  const b = Object.assign(document.createElement('button'), { id, type: 'button', textContent: label });
  b.addEventListener('click', click);
  parent.append(b);
  return b;
}
