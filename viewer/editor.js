// editor.js: the GLSL editor. phong.frag and phong.vert are shown with line numbers, recompiled
// a moment after each edit; the compiler's messages name the files and lines of the texts shown
// (shaders.js) and go to the status line too, with the lines they name marked in the gutter;
// "reset shaders" puts the shipped texts back.

const SOURCES = [['frag-src', 'phong.frag'], ['vert-src', 'phong.vert']];

/** Wraps textarea `area` in an editor with a gutter of line numbers; returns a function that
 * redraws the gutter, marking the lines in `bad` (a Set of line numbers). */
function withGutter(area) {
  const editor = Object.assign(document.createElement('div'), { className: 'editor' });
  const gutter = Object.assign(document.createElement('pre'), { className: 'gutter', ariaHidden: 'true' });
  area.replaceWith(editor);
  editor.append(gutter, area);
  area.wrap = 'off';
  let shown = '';
  // The editor's group folded, the gutter is not drawn (measuring the text area would lay out
  // what is hidden); it is drawn when the group unfolds.
  const folded = () => !area.closest('details').open;
  const redraw = (bad = new Set()) => {
    if (folded()) return;
    const count = area.value.split('\n').length;
    const key = `${count}|${[...bad].join(',')}`;
    if (key !== shown) {
      shown = key;
      gutter.replaceChildren(...Array.from({ length: count }, (_, i) => {
        const n = Object.assign(document.createElement('span'), { textContent: `${i + 1}\n` });
        if (bad.has(i + 1)) n.className = 'bad';
        return n;
      }));
    }
    gutter.style.height = `${area.offsetHeight}px`;
    gutter.scrollTop = area.scrollTop;
  };
  area.addEventListener('scroll', () => (gutter.scrollTop = area.scrollTop));
  new ResizeObserver(() => redraw(lastBad.get(area) ?? new Set())).observe(area);
  area.closest('details').addEventListener('toggle', () => redraw(lastBad.get(area) ?? new Set()));
  return redraw;
}

/** The lines last marked bad, per textarea. */
const lastBad = new Map();

/** Sets up the editor with the shipped texts `shipped` ({vert, frag}); `compile(vert, frag)`
 * builds the program or throws (an Error with `lines` [{file, line}]); `status(text, error)`
 * writes the status line; `compiled()` is called after every try. Returns the function that
 * compiles what the editor shows. */
export function setUpEditor({ shipped, compile, status, compiled }) {
  const area = (id) => document.getElementById(id);
  area('frag-src').value = shipped.frag;
  area('vert-src').value = shipped.vert;
  const gutters = new Map(SOURCES.map(([id, file]) => [file, { area: area(id), redraw: withGutter(area(id)) }]));
  const errors = area('shader-errors');
  const run = () => {
    let failure = null;
    try {
      compile(area('vert-src').value, area('frag-src').value);
    } catch (e) {
      failure = e;
    }
    errors.textContent = failure ? failure.message : '';
    for (const [file, g] of gutters) {
      const bad = new Set((failure?.lines ?? []).filter((l) => l.file === file).map((l) => l.line));
      lastBad.set(g.area, bad);
      g.redraw(bad);
    }
    if (failure) {
      status(`shader error: ${failure.message.split('\n')[0]}`, true);
      document.getElementById('shaders').open = true;
    } else if (document.getElementById('status').textContent.startsWith('shader error')) {
      status('shaders compiled');
    }
    compiled(failure);
  };
  let timer = null;
  for (const [id] of SOURCES) {
    area(id).addEventListener('input', () => {
      for (const g of gutters.values()) g.redraw(lastBad.get(g.area));
      clearTimeout(timer);
      timer = setTimeout(run, 200);
    });
  }
  const reset = Object.assign(document.createElement('button'), { id: 'shader-reset', type: 'button', textContent: 'reset shaders' });
  reset.title = 'put the shipped phong.frag and phong.vert back';
  reset.addEventListener('click', () => {
    clearTimeout(timer);
    area('frag-src').value = shipped.frag;
    area('vert-src').value = shipped.vert;
    run();
  });
  errors.before(reset);
  run();
  return run;
}
