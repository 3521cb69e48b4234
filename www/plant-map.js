// The plant pole-zero map (#plant-pole-zero): the poles and zeros of one channel of G,
// in the z-plane (discrete G) or the s-plane (continuous G, with its discretised roots
// faint in a small z-plane), which the user moves with a pointer (mouse, pen, touch) or
// the keyboard. Every move writes G back into the plant editor and dispatches the
// editor's own events: 'input' while a drag goes on (the page re-synthesises, newest
// position only), then one 'input' and 'change' when the drag ends or a key moves a
// root, so that an edit history records one step per drag. Drawn as SVG: only the
// root markers change while dragging.
import { plantRoots, plantWithRoots } from './pkg/preview_wasm.js';
import { plantToEditor } from './design.js';
import { handlesOf, inside, keyStep, label, reshape, rootsOf, snap, viewOf } from './plant-roots.js';

const SVG = 'http://www.w3.org/2000/svg';
/** The plane's size in SVG units; the small z-plane of a continuous plant beside it. */
const SIZE = 300;
const INSET = 110;
/** How near (SVG units) a dropped root must be to an opposite root to offer cancelling. */
const CANCEL_RADIUS = 8;
/** How near (SVG units) a dragged root must be to the stability boundary to snap onto it. */
const MAGNET = 4;

function svg(tag, attributes = {}, parent = null) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attributes)) node.setAttribute(k, String(v));
  parent?.append(node);
  return node;
}

/**
 * What decides the roots the map shows, as text: G, its time domain and discretisation,
 * Ts. The G the map writes reaches the design through the editor's text, which keeps
 * its keys in order, so equal plants give equal text.
 */
function plantKey(setup, ts) {
  const continuous = setup.domain === 'continuous';
  return JSON.stringify({ G: setup.G, continuous, discretise: continuous ? setup.discretise ?? 'tustin' : null, ts });
}

export class PlantMap {
  /** `figure`: the map's figure element; `editor`: the plant editor (a textarea). */
  constructor(figure, { editor }) {
    this.figure = figure;
    this.editor = editor;
    this.info = null;
    this.handles = [];
    this.selected = 0;
    this.bad = -1;
    this.channel = null;
    this.written = null;
    this.drag = null;
    this.frame = 0;
    this.build();
  }

  build() {
    const bar = document.createElement('div');
    bar.className = 'plant-map-options';
    this.channelPick = document.createElement('select');
    this.channelPick.setAttribute('aria-label', 'Channel of G shown');
    this.channelPick.addEventListener('change', () => {
      const [output, input] = this.channelPick.value.split(',').map(Number);
      this.channel = { output, input };
      this.read();
    });
    this.lockPick = document.createElement('select');
    this.lockPick.setAttribute('aria-label', 'Gain held while roots move');
    this.lockPick.append(new Option('hold the DC gain', 'dc'), new Option('hold the high-frequency gain', 'high'));
    this.lockPick.addEventListener('change', () => this.read());
    this.gainField = document.createElement('input');
    Object.assign(this.gainField, { type: 'text', spellcheck: false, className: 'plant-map-gain' });
    this.gainField.setAttribute('aria-label', 'Value of the held gain');
    this.gainField.addEventListener('change', () => this.setGain());
    bar.append(this.channelPick, this.lockPick, this.gainField);

    this.svg = svg('svg', {
      id: 'plant-pole-zero', viewBox: `0 0 ${SIZE + INSET + 10} ${SIZE}`, tabindex: 0, role: 'listbox',
      'aria-label': 'Plant poles and zeros: Tab selects a root, arrow keys move it (Shift fine, Alt coarse), '
        + 'Delete removes it, Enter adds a pole (Shift+Enter a zero)',
    });
    this.plane = svg('g', { class: 'plane' }, this.svg);
    this.inset = svg('g', { class: 'inset', transform: `translate(${SIZE + 10}, 0)` }, this.svg);
    this.markers = svg('g', { class: 'roots' }, this.svg);

    this.note = document.createElement('p');
    this.note.className = 'plant-map-note hint';
    this.message = document.createElement('p');
    this.message.className = 'plant-map-error';
    this.message.hidden = true;
    this.announce = document.createElement('p');
    this.announce.className = 'visually-hidden';
    this.announce.setAttribute('aria-live', 'polite');
    this.figure.append(bar, this.svg, this.message, this.note, this.announce);

    this.svg.addEventListener('pointerdown', (e) => this.pointerDown(e));
    this.svg.addEventListener('pointermove', (e) => this.pointerMove(e));
    this.svg.addEventListener('pointerup', (e) => this.pointerUp(e));
    this.svg.addEventListener('pointercancel', (e) => this.pointerUp(e));
    this.svg.addEventListener('dblclick', (e) => this.doubleClick(e));
    this.svg.addEventListener('keydown', (e) => this.key(e));
  }

  // -------------------------------------------------------------------------------------
  // The design → the roots.

  /** Called with every design the page submits: re-reads the roots unless it is ours. */
  show(design) {
    const setup = design?.setup;
    this.figure.hidden = !setup?.G;
    if (!setup?.G) return;
    this.setup = setup;
    this.ts = Number(design.Ts);
    if (this.drag || this.written === plantKey(setup, this.ts)) return;
    this.written = null;
    this.read();
  }

  /** Called when a design's synthesis ends: an ill-posed moved root turns red. */
  result(design, error) {
    if (!this.written || !design?.setup || this.written !== plantKey(design.setup, Number(design.Ts))) return;
    this.showProblem(error ? error.message ?? String(error) : null);
  }

  read() {
    let info;
    try {
      info = plantRoots(this.setup, this.ts, this.channel);
    } catch (e) {
      if (this.channel !== null) {
        this.channel = null;
        this.read();
        return;
      }
      this.info = null;
      this.handles = [];
      this.showProblem(null);
      this.note.textContent = `The roots cannot be shown: ${e.message ?? e}`;
      this.draw();
      return;
    }
    // A G of another shape (another preset, a matrix typed in) starts at its first
    // control's channel; the channel picked stays while the same G is edited.
    const shape = (i) => `${i.outputs}×${i.inputs}, first control ${i.firstControl}`;
    if (this.channel !== null && this.info && shape(this.info) !== shape(info)) {
      this.channel = null;
      this.info = null;
      this.read();
      return;
    }
    this.info = info;
    this.channel = { output: info.output, input: info.input };
    this.handles = handlesOf(info.poles, info.zeros);
    this.selected = Math.min(this.selected, Math.max(0, this.handles.length - 1));
    this.view = viewOf(this.handles, info.continuous);
    this.svg.dataset.view = JSON.stringify(this.view);
    this.lockValue = this.lockPick.value === 'high' ? info.highFrequencyGain : info.dcGain;
    this.showGain();
    this.bad = -1;
    this.showProblem(null);
    this.describe();
    this.draw();
  }

  /** The channel picker and the note under the map. */
  describe() {
    const { info } = this;
    this.channelPick.hidden = info.inputs * info.outputs <= 1;
    this.channelPick.replaceChildren();
    for (let i = 0; i < info.outputs; i += 1) {
      for (let j = 0; j < info.inputs; j += 1) {
        const input = j < info.firstControl ? `d${j + 1}` : `u${j - info.firstControl + 1}`;
        this.channelPick.append(new Option(`${input} → output ${i + 1}`, `${i},${j}`));
      }
    }
    this.channelPick.value = `${info.output},${info.input}`;
    this.note.textContent = info.editable
      ? 'Drag a root; double-click adds a pole (Shift: a zero, Alt: a pair).'
      : 'A state-space G is shown, not edited: switch its form to transfer function or zero-pole-gain to drag.';
  }

  // -------------------------------------------------------------------------------------
  // Drawing.

  /** SVG coordinates of a point of the plane, and back. */
  toScreen(re, im) {
    const { cx, cy, half } = this.view;
    return [((re - cx + half) / (2 * half)) * SIZE, ((cy - im + half) / (2 * half)) * SIZE];
  }

  fromScreen(x, y) {
    const { cx, cy, half } = this.view;
    return [cx - half + (x / SIZE) * 2 * half, cy + half - (y / SIZE) * 2 * half];
  }

  /** The plane (regions, axes) and the inset, then the roots. */
  draw() {
    this.plane.replaceChildren();
    this.inset.replaceChildren();
    if (this.info) {
      this.drawPlane(this.plane, this.info.continuous, (re, im) => this.toScreen(re, im), this.view.half);
      if (this.info.continuous) this.drawInset();
    }
    this.drawRoots();
  }

  /** The backdrop, the shaded stable region, the boundary and the axes; `texts` labels them. */
  drawPlane(group, continuous, at, half, texts = true) {
    const [x0, y0] = at(0, 0);
    const scale = at(1, 0)[0] - x0;
    const size = 2 * half * scale;
    svg('rect', { x: 0, y: 0, width: size, height: size, class: 'backdrop' }, group);
    if (continuous) {
      svg('rect', { x: 0, y: 0, width: Math.max(0, x0), height: size, class: 'stable' }, group);
      svg('line', { x1: x0, y1: 0, x2: x0, y2: size, class: 'boundary' }, group);
    } else {
      svg('circle', { cx: x0, cy: y0, r: scale, class: 'stable' }, group);
      svg('circle', { cx: x0, cy: y0, r: scale, class: 'boundary' }, group);
    }
    svg('line', { x1: 0, y1: y0, x2: size, y2: y0, class: 'axis' }, group);
    if (!continuous) svg('line', { x1: x0, y1: 0, x2: x0, y2: size, class: 'axis' }, group);
    if (!texts) return;
    const note = svg('text', { x: 4, y: size - 6, class: 'region' }, group);
    note.textContent = continuous ? 'stable / minimum phase: Re s < 0' : 'stable / minimum phase: |z| < 1';
    const tick = svg('text', { x: size - 4, y: y0 - 4, class: 'tick', 'text-anchor': 'end' }, group);
    tick.textContent = `${continuous ? 'Re s' : 'Re z'} ±${Number(half.toPrecision(3))}`;
  }

  /** A continuous G's discretised roots, faint, in a small z-plane. */
  drawInset() {
    const { info } = this;
    const roots = [...info.discretePoles, ...info.discreteZeros];
    const half = Math.max(1.2, ...roots.map((r) => 1.1 * Math.hypot(r.re, r.im)));
    const at = (re, im) => [((re + half) / (2 * half)) * INSET, ((half - im) / (2 * half)) * INSET];
    this.drawPlane(this.inset, false, at, half, false);
    for (const [kind, list] of [['pole', info.discretePoles], ['zero', info.discreteZeros]]) {
      for (const r of list) this.marker(this.inset, kind, ...at(r.re, r.im), 'faint', 3);
    }
    const caption = svg('text', { x: INSET / 2, y: INSET + 14, class: 'tick', 'text-anchor': 'middle' }, this.inset);
    caption.textContent = info.realisable ? `discretised, in z (±${Number(half.toPrecision(2))})` : 'no realisation';
  }

  /** The inset redrawn with the discretised roots of the G just written (continuous G). */
  refreshInset() {
    if (!this.info.continuous) return;
    let roots;
    try {
      roots = plantRoots(this.setup, this.ts, this.channel);
    } catch {
      roots = { discretePoles: [], discreteZeros: [], realisable: false };
    }
    const { discretePoles, discreteZeros, realisable } = roots;
    Object.assign(this.info, { discretePoles, discreteZeros, realisable });
    this.inset.replaceChildren();
    this.drawInset();
  }

  /** A pole (×) or zero (○) of half-size `r` at (x, y). */
  marker(group, kind, x, y, className, r = 6) {
    const g = svg('g', { class: `${kind} ${className}`, transform: `translate(${x.toFixed(2)}, ${y.toFixed(2)})` }, group);
    if (kind === 'pole') {
      svg('path', { d: `M${-r},${-r}L${r},${r}M${-r},${r}L${r},${-r}` }, g);
    } else {
      svg('circle', { r }, g);
    }
    return g;
  }

  drawRoots() {
    this.markers.replaceChildren();
    const continuous = this.info?.continuous ?? false;
    this.handles.forEach((h, i) => {
      const state = [
        i === this.selected ? 'selected' : '', i === this.bad ? 'ill-posed' : '',
        inside(h.re, h.im, continuous) ? '' : 'outside',
      ].join(' ');
      for (const im of h.pair ? [h.im, -h.im] : [0]) {
        const g = this.marker(this.markers, h.kind, ...this.toScreen(h.re, im), state);
        svg('circle', { r: 12, class: 'hit' }, g);
        g.dataset.index = String(i);
        if (im >= 0) {
          Object.assign(g, { id: `plant-root-${i}` });
          g.setAttribute('role', 'option');
          g.setAttribute('aria-selected', String(i === this.selected));
          g.setAttribute('aria-label', label(h, continuous));
        }
      }
    });
    if (this.handles.length) this.svg.setAttribute('aria-activedescendant', `plant-root-${this.selected}`);
    else this.svg.removeAttribute('aria-activedescendant');
  }

  /** The ill-posed message under the map (null: none); the moved root turns red. */
  showProblem(message) {
    this.message.hidden = !message;
    this.message.textContent = message ? `This position is ill-posed: ${message}` : '';
    const bad = message ? this.selected : -1;
    if (bad !== this.bad) {
      this.bad = bad;
      this.drawRoots();
    }
  }

  // -------------------------------------------------------------------------------------
  // Moving roots and writing G back.

  /** Writes G with the current handles into the editor; `done` ends the edit. */
  write(done) {
    const { poles, zeros } = rootsOf(this.handles);
    let g;
    try {
      g = plantWithRoots(this.setup, this.ts, this.channel,
        { poles, zeros, lock: this.lockPick.value, value: this.lockValue });
    } catch (e) {
      this.showProblem(e.message ?? String(e));
      return;
    }
    const setup = { ...this.setup, G: g };
    this.setup = setup;
    this.written = plantKey(setup, this.ts);
    this.refreshInset();
    this.editor.value = plantToEditor(g).text;
    this.editor.dispatchEvent(new Event('input', { bubbles: true }));
    if (done) this.editor.dispatchEvent(new Event('change', { bubbles: true }));
  }

  /** The held gain in its field, to 12 significant digits (the exact value is kept). */
  showGain() {
    this.gainField.value = String(Number(this.lockValue.toPrecision(12)));
  }

  /** The held gain typed into its field: G rewritten with that gain. */
  setGain() {
    const value = Number(this.gainField.value);
    if (!this.editable() || this.gainField.value.trim() === '' || !Number.isFinite(value)) {
      this.showGain();
      return;
    }
    this.lockValue = value;
    this.write(true);
  }

  /** Announces the selected root to screen readers. */
  speak() {
    const h = this.handles[this.selected];
    if (h) this.announce.textContent = label(h, this.info.continuous);
  }

  /** The plane point under a pointer event, snapped to the fine keyboard step. */
  pointAt(event) {
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(this.svg.getScreenCTM().inverse());
    const [re, im] = this.fromScreen(Math.min(SIZE, Math.max(0, p.x)), Math.min(SIZE, Math.max(0, p.y)));
    const step = keyStep(this.view, { shiftKey: true });
    return { re: snap(re, step), im: snap(im, step), alt: event.altKey };
  }

  editable() {
    return Boolean(this.info?.editable);
  }

  pointerDown(event) {
    const target = event.target.closest('[data-index]');
    if (!target || !this.editable()) return;
    event.preventDefault();
    this.svg.focus();
    this.selected = Number(target.dataset.index);
    this.drag = { pointer: event.pointerId, moved: false, latest: null };
    this.svg.setPointerCapture(event.pointerId);
    this.drawRoots();
  }

  pointerMove(event) {
    if (!this.drag || event.pointerId !== this.drag.pointer) return;
    this.drag.latest = this.pointAt(event);
    if (!this.frame) this.frame = requestAnimationFrame(() => this.applyDrag());
  }

  /**
   * Moves the dragged root to the newest pointer position (once per frame); with Alt a
   * real root dragged off the axis becomes a pair and a pair dragged onto it splits
   * ([`reshape`]).
   */
  applyDrag() {
    cancelAnimationFrame(this.frame);
    this.frame = 0;
    const drag = this.drag;
    if (!drag?.latest) return;
    const started = performance.now();
    const minIm = keyStep(this.view, { shiftKey: true });
    const { re, im, alt } = drag.latest;
    drag.latest = null;
    const shaped = alt ? reshape(this.handles, this.selected, im, (MAGNET / SIZE) * 2 * this.view.half) : null;
    const reshaped = Boolean(shaped) && shaped.handles !== this.handles;
    if (reshaped) ({ handles: this.handles, index: this.selected } = shaped);
    const h = this.handles[this.selected];
    const next = { re: this.onBoundary(re, h.pair), im: h.pair ? Math.max(minIm, Math.abs(im)) : 0 };
    if (next.re === h.re && next.im === h.im && !reshaped) return;
    Object.assign(h, next);
    drag.moved = true;
    this.drawRoots();
    this.write(false);
    this.speak();
    // The map's own work per move (markers, G rebuilt, the editor's events), for scripts/bench-page.sh.
    this.svg.dataset.updateMs = (performance.now() - started).toFixed(3);
  }

  /**
   * `re` moved exactly onto the stability boundary when it is within MAGNET of it: the
   * imaginary axis (s-plane), or z = ±1 for a real root (z-plane), so that a drag can
   * place a root on the boundary and show what the design makes of it.
   */
  onBoundary(re, pair) {
    const edges = this.info.continuous ? [0] : pair ? [] : [1, -1];
    const x = this.toScreen(re, 0)[0];
    return edges.find((edge) => Math.abs(this.toScreen(edge, 0)[0] - x) <= MAGNET) ?? re;
  }

  pointerUp(event) {
    if (!this.drag || event.pointerId !== this.drag.pointer) return;
    if (this.drag.latest) this.applyDrag();
    const { moved } = this.drag;
    this.drag = null;
    if (!moved) return;
    if (!this.offerCancel()) this.write(true);
  }

  /** A root dropped onto an opposite one (pole onto zero) cancels both, if confirmed. */
  offerCancel() {
    const h = this.handles[this.selected];
    const [x, y] = this.toScreen(h.re, h.im);
    const other = this.handles.findIndex((o) => o.kind !== h.kind && o.pair === h.pair
      && Math.hypot(...this.toScreen(o.re, o.im).map((v, k) => v - [x, y][k])) <= CANCEL_RADIUS);
    if (other < 0) return false;
    const ok = window.confirm(`Cancel the ${label(h, this.info.continuous)} with the ${label(this.handles[other], this.info.continuous)}?`);
    if (!ok) return false;
    this.handles = this.handles.filter((_, i) => i !== other && i !== this.selected);
    this.selected = 0;
    this.drawRoots();
    this.write(true);
    return true;
  }

  doubleClick(event) {
    if (!this.editable() || event.target.closest('[data-index]')) return;
    const { re, im } = this.pointAt(event);
    const kind = event.shiftKey ? 'zero' : 'pole';
    const pair = event.altKey && Math.abs(im) > 0;
    this.add({ kind, re, im: pair ? Math.abs(im) : 0, pair });
  }

  add(handle) {
    this.handles.push(handle);
    this.selected = this.handles.length - 1;
    this.drawRoots();
    this.write(true);
    this.speak();
  }

  key(event) {
    if (!this.editable()) return;
    const n = this.handles.length;
    const h = this.handles[this.selected];
    const step = keyStep(this.view, event);
    const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
    if (event.key === 'Tab' && n > 0) {
      const next = this.selected + (event.shiftKey ? -1 : 1);
      if (next < 0 || next >= n) return; // leave the map
      event.preventDefault();
      this.selected = next;
      this.drawRoots();
      this.speak();
    } else if (moves[event.key] && h) {
      event.preventDefault();
      const [dx, dy] = moves[event.key];
      if (!h.pair && dy !== 0) return;
      const minIm = keyStep(this.view, { shiftKey: true });
      h.re = snap(h.re + dx, step);
      if (h.pair) h.im = Math.max(minIm, snap(h.im + dy, step));
      this.drawRoots();
      this.write(true);
      this.speak();
    } else if ((event.key === 'Delete' || event.key === 'Backspace') && h) {
      event.preventDefault();
      this.handles.splice(this.selected, 1);
      this.selected = Math.max(0, Math.min(this.selected, this.handles.length - 1));
      this.drawRoots();
      this.write(true);
      this.speak();
    } else if (event.key === 'Enter') {
      event.preventDefault();
      const re = this.info.continuous ? -snap(this.view.half / 4, step) : 0;
      this.add({ kind: event.shiftKey ? 'zero' : 'pole', re, im: 0, pair: false });
    }
  }
}
