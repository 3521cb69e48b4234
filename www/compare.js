// Compare: the current design against pinned ones. #compare-pin stores the current design
// under a name in #compare-list (at most MAX_PINS; kept in local storage and in the link's
// `pins` parameter); the pins' views are computed by the bench's own synthesis worker (its
// own session, so that the page's edits keep theirs) and drawn over the step, Bode,
// γ%,imp and preview-gain charts (drawCompared), and #compare-table shows the designs'
// numbers and step figures side by side.
import { drawCompared } from './pkg/preview_wasm.js';
import { forCompute } from './design.js';
import { specCells } from './bench.js';
import { MAX_NAME, MAX_PINS, checkPins, hashWithPins, pinsFromHash } from './pins.js';

/** The pins' colours, as palette::PINS in wasm/src/charts/mod.rs draws them. */
export const PIN_COLOURS = ['rgb(170, 20, 60)', 'rgb(117, 112, 179)', 'rgb(140, 81, 10)', 'rgb(102, 102, 0)'];
const STORAGE_KEY = 'preview-lab.pins';

/** The pins kept in `storage`, or null; throws an Error when they cannot be read. */
function pinsFromStorage(storage) {
  let text = null;
  try {
    text = storage?.getItem(STORAGE_KEY) ?? null;
  } catch {
    return null; // storage switched off: the link still carries the pins
  }
  if (text === null) return null;
  const source = 'the pinned designs kept in this browser';
  try {
    return checkPins(JSON.parse(text), source);
  } catch (e) {
    throw new Error(e.message.startsWith(source) ? e.message : `${source} cannot be read (${e.message})`);
  }
}

const number = new Intl.NumberFormat('en', { maximumSignificantDigits: 5 });
const fmt = (x) => (typeof x === 'number' && Number.isFinite(x) ? number.format(x) : '–');
const percent = (x) => (typeof x === 'number' && Number.isFinite(x) ? `${x.toFixed(1)} %` : '–');

/** The step response of a view at its own N (as the charts overlay it). */
const ownStep = (view) => view?.steps?.find((s) => s.preview === view.preview) ?? view?.steps?.[0];

/** The rows of #compare-table: a name and the cell of one design's view. */
const ROWS = [
  ['norm', (v) => (v ? `${v.norm === 'hinf' ? 'H∞' : 'H₂'}, ${v.information === 'full' ? 'full' : 'output'}` : '–')],
  ['N', (v) => fmt(v?.preview)],
  ['closed-loop norm', (v) => fmt(v?.closedLoopNorm)],
  ['γ (H∞)', (v) => fmt(v?.gamma)],
  ['robustness margin 1/γ', (v) => fmt(v?.robustnessMargin)],
  ['γ%,imp', (v) => percent(v?.gammaImpPercent)],
  ['controller order', (v) => fmt(v?.controllerOrder)],
  ...['rise 10–90 %', 'overshoot', 'settling 2 %', 'steady-state error', 'peak |u|', 'anticipation']
    .map((name, i) => [name, (v) => (ownStep(v) ? specCells(ownStep(v))[i + 1] : '–')]),
];

export class Compare {
  /**
   * `current()` is `{design, view, name}` of the shown design; `onChange()` redraws the
   * charts; `worker` computes the pins' views; `status(text)` says what happened.
   */
  constructor({ pinButton, list, table, worker, current, onChange, status, storage, location, history }) {
    Object.assign(this, { pinButton, list, table, worker, current, onChange, status, storage, location, history });
    this.pins = []; // {name, design, view, error}
    this.revision = 0; // bumped on every change of the pins or their views
    this.kept = null; // the last overlay handed out, with its revision and requirements
    pinButton.addEventListener('click', () => this.pin());
  }

  /** Opens the link's pins, else the stored ones; `problems` collects what could not be read. */
  load(problems) {
    let pins = null;
    try {
      pins = pinsFromHash(this.location.hash);
    } catch (e) {
      problems.push(e.message);
    }
    try {
      pins ??= pinsFromStorage(this.storage);
    } catch (e) {
      problems.push(e.message);
    }
    this.pins = (pins ?? []).map((p) => ({ ...p, view: null, error: null }));
    this.changed();
    return this.computeViews();
  }

  /** Pins the current design (with the view already computed for it). */
  pin() {
    const { design, view, name } = this.current();
    if (!design || !view) return this.status('nothing to pin yet: the design has not synthesised');
    if (this.pins.length >= MAX_PINS) return this.status(`at most ${MAX_PINS} pins: unpin one first`);
    const taken = new Set(this.pins.map((p) => p.name));
    let label = name;
    for (let k = 2; taken.has(label); k += 1) label = `${name} (${k})`;
    this.pins.push({ name: label, design: structuredClone(design), view, error: null });
    this.changed();
    return this.status(`pinned “${label}”`);
  }

  unpin(index) {
    const [gone] = this.pins.splice(index, 1);
    this.changed();
    if (gone) this.status(`unpinned “${gone.name}”`);
  }

  rename(index, name) {
    const pin = this.pins[index];
    const trimmed = name.trim().slice(0, MAX_NAME);
    if (!pin || !trimmed || trimmed === pin.name) return;
    pin.name = trimmed;
    this.changed();
  }

  /** Computes the views of pins that have none, one at a time, redrawing after each. */
  async computeViews() {
    for (const pin of this.pins) {
      if (pin.view || pin.error) continue;
      try {
        const { value } = await this.worker.call('compute', { design: forCompute({ ...pin.design, steps: [] }) });
        pin.view = value;
      } catch (e) {
        pin.error = e.message;
      }
      this.changed();
    }
  }

  /** After any change: keep, show and redraw. */
  changed() {
    this.revision += 1;
    this.persist();
    this.showList();
    this.showTable();
    this.onChange();
  }

  persist() {
    const kept = this.pins.map(({ name, design }) => ({ name, design }));
    try {
      this.storage?.setItem(STORAGE_KEY, JSON.stringify(kept));
    } catch {
      // Full or switched-off storage: the link still carries the pins.
    }
    const hash = hashWithPins(this.location.hash, kept);
    this.history.replaceState(null, '', `${this.location.pathname}${this.location.search}${hash ? `#${hash}` : ''}`);
  }

  /** What drawCompared draws over the charts; one object per state, so the bindings read it once. */
  overlay(requirements) {
    const key = JSON.stringify(requirements);
    if (this.kept?.revision !== this.revision || this.kept.key !== key) {
      const pins = this.pins.filter((p) => p.view).map((p) => ({ label: p.name, view: p.view }));
      this.kept = { revision: this.revision, key, overlay: { pins, requirements } };
    }
    return this.kept.overlay;
  }

  /**
   * Draws `chart` of `view` into `canvas` with the pins and `requirements` over it, or as
   * `plain` draws it when there is nothing to add (requirements show on the step chart only).
   */
  draw(chart, plain, canvas, view, requirements) {
    const overlay = this.overlay(requirements);
    const bands = chart === 'step' && Object.keys(requirements).length > 0;
    if (overlay.pins.length === 0 && !bands) plain(canvas, view);
    else drawCompared(canvas, chart, view, overlay);
  }

  showList() {
    const items = this.pins.map((pin, i) => {
      const item = document.createElement('li');
      const swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.background = PIN_COLOURS[i % PIN_COLOURS.length];
      const name = document.createElement('input');
      Object.assign(name, { type: 'text', value: pin.name, maxLength: MAX_NAME, className: 'pin-name' });
      name.setAttribute('aria-label', `Name of pinned design ${i + 1}`);
      name.addEventListener('change', () => this.rename(i, name.value));
      const remove = document.createElement('button');
      Object.assign(remove, { type: 'button', textContent: 'Unpin', className: 'pin-remove' });
      remove.addEventListener('click', () => this.unpin(i));
      item.append(swatch, name, remove);
      const note = pin.error ?? (pin.view ? '' : 'synthesising…');
      if (note) {
        const hint = document.createElement('span');
        hint.className = 'hint';
        hint.textContent = note;
        item.append(hint);
      }
      return item;
    });
    this.list.replaceChildren(...items);
    this.pinButton.disabled = this.pins.length >= MAX_PINS;
  }

  /** #compare-table: one column per design (`view` the current one's, first), one row per figure. */
  showTable(view = this.current().view) {
    const current = view ?? null;
    const columns = [{ name: 'current', view: current }, ...this.pins.map((p) => ({ name: p.name, view: p.view }))];
    const cell = (tag, text) => {
      const node = document.createElement(tag);
      node.textContent = text;
      return node;
    };
    const head = document.createElement('tr');
    head.append(cell('th', ''), ...columns.map((c) => cell('th', c.name)));
    const rows = ROWS.map(([name, of]) => {
      const row = document.createElement('tr');
      row.append(cell('th', name), ...columns.map((c) => cell('td', of(c.view))));
      return row;
    });
    this.table.tHead.replaceChildren(head);
    this.table.tBodies[0].replaceChildren(...rows);
    this.table.hidden = this.pins.length === 0;
  }
}
