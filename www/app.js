// The page's behaviour. Every edit builds the design from the controls and sends it to the
// synthesis worker (www/worker.js, the same WebAssembly build); only the newest design is
// computed (www/latest.js; one that runs long while a newer edit waits is given up and
// its worker restarted), and its view is drawn here on the main thread. A failed design
// shows its message in #error and beside the field that caused it, and the last good plots
// stay. The design lives in the URL's hash and in local storage (www/state.js).
import init, {
  drawPoleZero, drawStepResponse, drawBode, drawGauge, drawSimulation, drawBicycle, parseView,
  bicycleEigenvalues, drawBicycleEigenvalues,
} from './pkg/preview_wasm.js';
import { LatestOnly } from './latest.js';
import { WorkerClient } from './worker-client.js';
import { browserStorage, checkSaved, clone, loadSaved, parseDesign, save } from './state.js';
import {
  EXAMPLES, WEIGHTS, GammaScale, domainFromEditor, domainToEditor, fieldTarget, forCompute, plantFromEditor,
  plantToEditor, roundGamma, stepsFromEditor, stepsToEditor, weightFromEditor, weightToEditor,
} from './design.js';
import { Simulation } from './simulation.js';
import { BicycleEigenvalues, bicyclePlayback } from './bicycle.js';
import { setUpExport } from './export.js';
import { drawPreviewGains } from './pkg/preview_wasm.js';
import { Requirements, showSpecs } from './bench.js';
import { Compare } from './compare.js';
import { setUpHistory } from './history.js';
import { PlantMap } from './plant-map.js';
import { showBenefit, showNoisy } from './noisy.js';

const $ = (id) => document.getElementById(id);

const ui = {
  preset: $('preset'),
  presetDescription: $('preset-description'),
  form: $('controls'),
  sampleTime: $('sample-time'),
  weights: $('weights-editor'),
  norm: $('norm'),
  information: $('information'),
  preview: $('preview-length'),
  previewNumber: $('preview-number'),
  previewValue: $('preview-value'),
  previewSeconds: $('preview-seconds'),
  stepPreviews: $('step-previews'),
  previewNoiseBlock: $('preview-noise-block'),
  previewNoise: $('preview-noise'),
  gammaBlock: $('gamma-block'),
  gamma: $('gamma'),
  gammaValue: $('gamma-value'),
  gammaOptimal: $('gamma-optimal'),
  gammaNote: $('gamma-note'),
  markLow: $('mark-gamma-low'),
  markOpt: $('mark-gamma-opt'),
  error: $('error'),
  latency: $('latency'),
  actionStatus: $('action-status'),
  results: document.querySelector('.results'),
};

// Each chart with the parts of a view it draws: an edit redraws only the charts whose
// data changed (e.g. the step list changes the step chart alone). The bench's pinned
// designs and step requirements (the tuning bench below) are drawn over four of them.
const overlaid = (chart, plain) => (canvas, view) => compare.draw(chart, plain, canvas, view, requirements.value);
const bench = () => [compare.revision, requirements.value];
const charts = [
  { canvas: $('pole-zero'), draw: drawPoleZero, data: (v) => [v.poles, v.zeros, v.sampleTime, v.zerosComputed] },
  {
    canvas: $('step-response'),
    draw: overlaid('step', drawStepResponse),
    data: (v) => [v.steps, v.outputLabel, v.sampleTime, bench()],
  },
  { canvas: $('bode'), draw: overlaid('bode', drawBode), data: (v) => [v.bode, bench()] },
  {
    canvas: $('gauge'),
    draw: overlaid('gauge', drawGauge),
    data: (v) => [v.gammaImpCurve, v.preview, v.previewFor99, v.gammaImpPercent, bench()],
  },
  {
    canvas: $('preview-gains'),
    draw: overlaid('previewGains', drawPreviewGains),
    data: (v) => [v.previewGains, v.preview, bench()],
  },
];

/** Whether two pieces of view data are equal (numbers, strings, arrays, plain objects). */
function same(a, b) {
  if (a === b) return true;
  if (typeof a !== 'object' || typeof b !== 'object' || a === null || b === null) return false;
  const keys = Object.keys(a);
  if (keys.length !== Object.keys(b).length) return false;
  return keys.every((k) => same(a[k], b[k]));
}

// ---------------------------------------------------------------------------------------
// The editors: G (text in one of three forms, and its time domain) and the weights.

const plant = { text: $('plant-editor'), format: $('plant-format'), domain: $('plant-domain'), hint: $('plant-hint') };
const weightInputs = {};
for (const { key, id, label } of WEIGHTS) {
  const row = document.createElement('div');
  row.className = 'weight';
  const name = document.createElement('label');
  name.htmlFor = id;
  name.textContent = label;
  const input = document.createElement('input');
  Object.assign(input, { id, type: 'text', spellcheck: false, placeholder: '1' });
  input.setAttribute('aria-describedby', 'weights-hint');
  row.append(name, input);
  ui.weights.append(row);
  weightInputs[key] = input;
}

/** What the user typed in each form of G, so that switching forms and back keeps it. */
const drafts = {};
function showPlantForm(format) {
  plant.text.placeholder = EXAMPLES[format];
  plant.hint.innerHTML = {
    tf: 'In s (continuous) or z (discrete), e.g. <code>101/(s*(s^2+2*s+101))</code>;'
      + ' a transfer matrix as JSON rows, <code>[["1/(s+1)", "2/(s+3)"]]</code>.',
    zpk: 'JSON: <code>{"zeros": [..], "poles": [..], "gain": k}</code>; a complex root is <code>[re, im]</code>.',
    ss: 'JSON matrices as arrays of rows: <code>{"A": [[..]], "B": [[..]], "C": [[..]], "D": [[..]]}</code>.',
  }[format];
}
plant.format.addEventListener('input', () => {
  const format = plant.format.value;
  plant.text.value = drafts[format] ?? '';
  showPlantForm(format);
});
plant.text.addEventListener('input', () => { drafts[plant.format.value] = plant.text.value; });

// The plant's pole-zero map: it reads G from each submitted design and writes moved roots back into plant.text.
const plantMap = new PlantMap($('plant-map'), { editor: plant.text });

// ---------------------------------------------------------------------------------------
// State.

/** The catalogue of presets (www/presets/index.json) with the loaded preset files. */
let presets = [];
/** The design the controls show; the page's one source of truth. */
let design = null;
/** The preset the design started from (its reference signal drives the simulation). */
let presetId = null;
/** Whether the design was edited since its preset was chosen (kept in the link too). */
let edited = false;
/** The simulation spec of the last preset chosen (for designs that left their preset). */
let lastSimulation = null;
/** The last design that synthesised, and its view: what the plots show. */
let good = null;
/** γ slider scale, rebuilt from each H∞ view unless the edit came from the γ slider. */
let gammaScale = new GammaScale(1, 1);
let editSeq = 0;

const number = new Intl.NumberFormat('en', { maximumSignificantDigits: 5 });
const fmt = (x) => (typeof x === 'number' && Number.isFinite(x) ? number.format(x) : '–');
const percent = (x) => (typeof x === 'number' && Number.isFinite(x) ? `${x.toFixed(1)} %` : '–');

// ---------------------------------------------------------------------------------------
// Design → controls, controls → design.

/** Whether `d` gives the generalised plant as matrices (the CLI's "plant"), not a setup. */
const givesMatrices = (d) => !d.setup && d.plant !== undefined;

/** The setup editors are off for a design in the matrix form: the page edits setups only. */
function showSetupEditors(editable) {
  for (const node of [plant.text, plant.format, plant.domain, ...Object.values(weightInputs)]) node.disabled = !editable;
  $('matrix-form').hidden = editable;
}

function writeControls(d) {
  showSetupEditors(!givesMatrices(d));
  const shown = plantToEditor(d.setup?.G);
  for (const key of Object.keys(drafts)) delete drafts[key];
  drafts[shown.format] = shown.text;
  plant.text.value = shown.text;
  plant.format.value = shown.format;
  showPlantForm(shown.format);
  plant.domain.value = domainToEditor(d.setup);
  for (const { key } of WEIGHTS) weightInputs[key].value = weightToEditor(d.setup?.[key]);
  // σ of noisy preview: a key of the uncertain-preview setup alone.
  const uncertain = d.setup?.kind === 'uncertain-preview';
  ui.previewNoiseBlock.hidden = !uncertain;
  ui.previewNoise.value = uncertain ? String(d.setup.preview_noise ?? '') : '';
  ui.sampleTime.value = d.Ts ?? '';
  ui.norm.value = d.norm ?? 'h2';
  ui.information.value = d.information ?? 'full';
  const n = Number(d.preview ?? 0);
  ui.preview.value = String(Math.min(n, Number(ui.preview.max)));
  ui.previewNumber.value = String(n);
  ui.stepPreviews.value = stepsToEditor(d.steps);
  ui.gammaOptimal.checked = d.gamma === null || d.gamma === undefined;
  if (!ui.gammaOptimal.checked) ui.gamma.value = String(gammaScale.position(d.gamma));
  showDerived(d);
}

/** Puts the setup the editors describe into `next` (G, its time domain, the weights). */
function readSetup(next) {
  const setup = next.setup ?? { kind: 'tracking' };
  delete setup.domain;
  delete setup.discretise;
  Object.assign(setup, domainFromEditor(plant.domain.value));
  setup.G = plantFromEditor(plant.format.value, plant.text.value);
  for (const { key } of WEIGHTS) {
    const weight = weightFromEditor(weightInputs[key].value);
    if (weight === undefined) delete setup[key];
    else setup[key] = weight;
  }
  if (setup.kind === 'uncertain-preview') {
    // Text that is not a number goes as typed: the bindings name setup.preview_noise.
    const sigma = ui.previewNoise.value.trim();
    if (sigma === '') delete setup.preview_noise;
    else setup.preview_noise = Number.isFinite(Number(sigma)) ? Number(sigma) : sigma;
  }
  next.setup = setup;
}

/** The design the controls describe; `source` is the control that changed. */
function readControls(source) {
  const next = clone(design ?? {});
  if (!givesMatrices(next)) readSetup(next);
  // Text that is not a number goes as typed: the bindings name the field and the fix.
  const ts = ui.sampleTime.value.trim();
  next.Ts = ts === '' ? null : Number.isFinite(Number(ts)) ? Number(ts) : ts;
  next.norm = ui.norm.value;
  next.information = ui.information.value;
  // The number box is the exact N; the slider follows it (and drives it when moved).
  if (source === ui.preview) ui.previewNumber.value = ui.preview.value;
  if (source === ui.previewNumber) ui.preview.value = ui.previewNumber.value;
  const n = ui.previewNumber.value.trim();
  next.preview = n === '' ? null : Number(n);
  const steps = stepsFromEditor(ui.stepPreviews.value);
  if (steps === undefined) delete next.steps;
  else next.steps = steps;
  if (source === ui.gamma) ui.gammaOptimal.checked = false;
  next.gamma = ui.gammaOptimal.checked ? null : roundGamma(gammaScale.gamma(Number(ui.gamma.value)));
  return next;
}

/** What follows from the design alone: the N and γ read-outs, the γ block's state. */
function showDerived(d) {
  ui.previewValue.textContent = String(d.preview ?? '–');
  const seconds = Number(d.preview) * Number(d.Ts);
  ui.previewSeconds.textContent = Number.isFinite(seconds) ? `${fmt(seconds)} s` : '– s';
  const hinf = d.norm === 'hinf';
  ui.gamma.disabled = !hinf;
  ui.gammaOptimal.disabled = !hinf;
  ui.gammaBlock.classList.toggle('off', !hinf);
  ui.gammaNote.textContent = hinf
    ? 'Below γopt no controller exists; the marks move with N.'
    : 'H∞ only: switch the norm to H∞ to choose a level.';
  ui.gammaValue.textContent = d.gamma === null || d.gamma === undefined ? 'optimal' : fmt(d.gamma);
}

// ---------------------------------------------------------------------------------------
// Errors: the message in #error, and beside the field the bindings name.

function clearErrors() {
  ui.error.hidden = true;
  ui.error.textContent = '';
  ui.results.classList.remove('stale');
  for (const node of document.querySelectorAll('.field-error')) node.remove();
  for (const node of document.querySelectorAll('[aria-invalid="true"]')) {
    node.removeAttribute('aria-invalid');
    const ids = (node.getAttribute('aria-describedby') ?? '').split(' ').filter((id) => !id.endsWith('-error'));
    if (ids.length) node.setAttribute('aria-describedby', ids.join(' '));
    else node.removeAttribute('aria-describedby');
  }
}

function showError(error) {
  clearErrors();
  const message = error?.message ?? String(error);
  ui.error.textContent = message;
  ui.error.hidden = false;
  if (good) ui.results.classList.add('stale');
  const target = $(fieldTarget(error?.field) ?? '');
  if (!target) return;
  target.setAttribute('aria-invalid', 'true');
  const note = document.createElement('p');
  note.className = 'field-error';
  note.id = `${target.id}-error`;
  note.textContent = message;
  const holder = target.closest('.system, .slider-row, .gamma-track, .pair') ?? target;
  holder.after(note);
  const ids = (target.getAttribute('aria-describedby') ?? '').split(' ').filter(Boolean);
  target.setAttribute('aria-describedby', [...ids, note.id].join(' '));
}

// ---------------------------------------------------------------------------------------
// Drawing a view.

/**
 * Draws the charts of `view`: those whose data differ from what they last drew when
 * `onlyChanged`, else all; returns the milliseconds each drawn one took, by canvas id.
 */
function drawCharts(view, onlyChanged = false) {
  const times = {};
  for (const chart of charts) {
    const data = chart.data(view);
    if (onlyChanged && same(data, chart.drawn)) continue;
    const started = performance.now();
    chart.draw(chart.canvas, view);
    chart.drawn = data;
    times[chart.canvas.id] = performance.now() - started;
  }
  return times;
}

function showView(view, d) {
  const times = drawCharts(view, Boolean(good));
  $('closed-loop-norm').textContent = fmt(view.closedLoopNorm);
  $('gamma-imp').textContent = percent(view.gammaImpPercent);
  $('preview-99').textContent = view.previewFor99 === null || view.previewFor99 === undefined
    ? '–' : `N = ${view.previewFor99}`;
  $('gamma-opt').textContent = fmt(view.gammaOpt);
  $('gamma-low').textContent = fmt(view.gammaLow);
  showMargin(view);
  $('controller-order').textContent = fmt(view.controllerOrder);
  $('synthesis-ms').textContent = typeof view.synthesisMs !== 'number' ? '–'
    : view.synthesisMs < 1 ? '< 1 ms' : `${view.synthesisMs.toFixed(0)} ms`;
  $('notes').replaceChildren(...(view.notes ?? []).map((note) => {
    const item = document.createElement('li');
    item.textContent = note;
    return item;
  }));
  $('pole-zero-caption').textContent = `Controller poles and zeros (${d.norm === 'hinf' ? 'H∞' : 'H₂'}, N = ${d.preview})`;
  showGammaMarks(view, d);
  showNoisy($('noisy-preview'), view, fmt);
  showSpecs($('specs'), view, requirements.value);
  compare.showTable(view);
  requirements.search(d);
  return times;
}

/** Robust preview tracking: the margin 1/γ at N, and at the step chart's other N. */
function showMargin(view) {
  const margin = view.robustnessMargin;
  $('margin-row').hidden = typeof margin !== 'number';
  if (typeof margin !== 'number') return;
  const others = (view.steps ?? []).filter((s) => s.preview !== view.preview)
    .map((s) => `N = ${s.preview}: ${fmt(1 / s.closedLoopNorm)}`);
  const small = document.createElement('small');
  small.textContent = others.join(' · ');
  $('robustness-margin').replaceChildren(fmt(margin), ...(others.length ? [small] : []));
}

/** Places γ_low and γ_opt on the γ track; moves the thumb to the design's γ. */
function showGammaMarks(view, d) {
  const hinf = d.norm === 'hinf' && typeof view.gammaOpt === 'number';
  ui.markLow.hidden = !hinf || typeof view.gammaLow !== 'number';
  ui.markOpt.hidden = !hinf;
  if (!hinf) return;
  const place = (mark, gamma, name) => {
    mark.style.setProperty('--at', String(gammaScale.fraction(gamma)));
    mark.title = `${name} = ${fmt(gamma)}`;
  };
  place(ui.markOpt, view.gammaOpt, 'γopt');
  if (!ui.markLow.hidden) place(ui.markLow, view.gammaLow, 'γlow');
  const apart = Math.abs(gammaScale.fraction(view.gammaOpt) - gammaScale.fraction(view.gammaLow ?? view.gammaOpt));
  ui.gamma.closest('.gamma-track').classList.toggle('close', !ui.markLow.hidden && apart < 0.12);
  ui.gamma.value = String(gammaScale.position(d.gamma ?? view.gammaOpt));
  ui.gamma.setAttribute('aria-valuetext', d.gamma === null ? `optimal, ${fmt(view.gammaOpt)}` : fmt(d.gamma));
  if (d.gamma === null) ui.gammaValue.textContent = `optimal, ${fmt(view.gammaOpt)}`;
}

// ---------------------------------------------------------------------------------------
// Synthesis in the worker, newest design only; the edit-to-redrawn time on the page.

const worker = new WorkerClient(new URL('./worker.js', import.meta.url));
/** The designs' own worker, restarted to give up a slow design when a newer edit waits. */
const synthesisWorker = new WorkerClient(new URL('./worker.js', import.meta.url));
const simulation = new Simulation(worker, {
  canvas: $('simulation'),
  draw: drawSimulation,
  play: $('sim-play'),
  reset: $('sim-reset'),
  speed: $('sim-speed'),
  rate: $('sim-rate'),
  time: $('sim-time'),
  length: $('sim-length'),
  empty: $('sim-empty'),
  onError: showError,
  recordings: { bicycle: (recording) => bicyclePlayback(recording, drawBicycle) },
});
const bicycleModes = new BicycleEigenvalues(
  { section: $('bicycle-modes'), canvas: $('bicycle-eigenvalues') },
  { sweep: bicycleEigenvalues, draw: drawBicycleEigenvalues },
);

const latencies = [];
/** How long a design may run with a newer edit waiting before it is given up. */
const SYNTHESIS_PATIENCE_MS = 400;
/** From when the busy note shows how long the design has taken. */
const SLOW_SYNTHESIS_MS = 500;
/** Refreshes the busy note while a design runs. */
let busyTimer = 0;

const synthesis = new LatestOnly(
  (job) => synthesisWorker.call('computeJson', { design: forCompute(job.design) }),
  (job, { value, error }) => {
    queueMicrotask(showBusy); // after the next job (if any) has started
    if (error?.cancelled) return;
    plantMap.result(job.design, error);
    if (error) {
      showError(error);
      return;
    }
    let view;
    try {
      view = parseView(value.value);
    } catch (e) {
      showError(e);
      return;
    }
    if (job.source !== ui.gamma && typeof view.gammaOpt === 'number') {
      gammaScale = new GammaScale(view.gammaLow, view.gammaOpt);
    }
    clearErrors();
    let drawMs;
    try {
      drawMs = showView(view, job.design);
    } catch (e) {
      showError(new Error(`The design synthesised but its charts could not be drawn: ${e.message}`));
      return;
    }
    good = { design: job.design, view };
    if (view.noisyPreview?.benefitShown) noisyBenefit.submit({ design: job.design });
    simulation.designChanged(job.design, currentPlayback());
    job.synthesisMs = view.synthesisMs;
    recordLatency(job, performance.now() - job.started, value.workerMs, drawMs);
  },
  { cancel: () => synthesisWorker.restart(), patienceMs: SYNTHESIS_PATIENCE_MS },
);

function recordLatency(job, ms, workerMs, drawMs) {
  latencies.push(ms);
  if (latencies.length > 50) latencies.shift();
  const sorted = [...latencies].sort((a, b) => a - b);
  const median = sorted[Math.floor(sorted.length / 2)];
  ui.latency.replaceChildren(`${ms.toFixed(0)} ms`);
  const small = document.createElement('small');
  small.textContent = `median ${median.toFixed(0)} ms of ${latencies.length}`;
  ui.latency.append(small);
  const drawing = Object.entries(drawMs).map(([id, t]) => `${id} ${t.toFixed(0)}`).join(', ');
  ui.latency.title = `from the edit to the redrawn plots; the worker took ${workerMs.toFixed(1)} ms of it,`
    + ` drawing (ms): ${drawing}`;
  ui.latency.dataset.drawMs = drawing;
  ui.latency.dataset.lastMs = ms.toFixed(1);
  ui.latency.dataset.workerMs = workerMs.toFixed(1);
  ui.latency.dataset.synthesisMs = String(job.synthesisMs ?? '');
  ui.latency.dataset.seq = String(job.seq);
  ui.latency.dataset.preview = String(job.design.preview);
  ui.latency.dataset.norm = String(job.design.norm);
  ui.latency.dataset.count = String(Number(ui.latency.dataset.count) + 1);
}

/** Re-synthesises `d`; `started` is when the edit happened (performance.now() time base). */
function submit(d, source = null, started = performance.now()) {
  design = d;
  plantMap.show(d);
  showDerived(d);
  scheduleSave();
  editSeq += 1;
  synthesis.submit({ design: d, source, started, seq: editSeq });
  showBusy();
}

/**
 * "synthesising …" while the worker has a design (the newest one named), with the time
 * the running one has taken once it is slow, refreshed until it ends.
 */
function showBusy() {
  const d = synthesis.pending?.design ?? synthesis.running?.design;
  const elapsed = synthesis.elapsedMs;
  const slow = elapsed >= SLOW_SYNTHESIS_MS
    ? ` ${(elapsed / 1000).toFixed(1)} s; the next edit cancels it` : '';
  $('busy').textContent = synthesis.busy && d
    ? `synthesising ${d.norm === 'hinf' ? 'H∞' : 'H₂'} at N = ${d.preview}…${slow}` : '';
  clearTimeout(busyTimer);
  if (synthesis.busy) busyTimer = setTimeout(showBusy, 250);
}

ui.form.addEventListener('input', (event) => {
  let next;
  try {
    next = readControls(event.target);
  } catch (e) {
    // The text cannot even form a design (e.g. zpk that is not JSON): say so, keep the plots.
    showError(e);
    return;
  }
  markEdited(true);
  submit(next, event.target, event.timeStamp);
});
ui.form.addEventListener('submit', (event) => event.preventDefault());

// Redraw the last good view when a canvas changes size (layout, zoom, rotation).
let resizeFrame = 0;
new ResizeObserver(() => {
  cancelAnimationFrame(resizeFrame);
  resizeFrame = requestAnimationFrame(() => {
    try {
      if (good) drawCharts(good.view);
      simulation.redraw();
      bicycleModes.redraw();
    } catch (e) {
      showError(new Error(`The charts could not be redrawn at the new size: ${e.message}`));
    }
  });
}).observe(ui.results);

// ---------------------------------------------------------------------------------------
// Keeping the work: URL hash and local storage (written at most every 300 ms), files.

let saveTimer = 0;
/** Set while the tab reloads to open a pasted link, so the way out saves nothing. */
let openingNewLink = false;
function scheduleSave() {
  clearTimeout(saveTimer);
  saveTimer = setTimeout(saveNow, 300);
}
function saveNow() {
  clearTimeout(saveTimer);
  if (design && !openingNewLink) save({ preset: presetId, edited, design }, { history, location, storage: browserStorage() });
}
addEventListener('pagehide', saveNow);

// A link pasted into this tab's address bar changes only the hash, which loads nothing:
// open it as a fresh load would, without first writing the current design over it.
// (The page's own replaceState writes fire no hashchange.)
addEventListener('hashchange', () => {
  openingNewLink = true;
  clearTimeout(saveTimer);
  location.reload();
});

function status(text) {
  ui.actionStatus.textContent = text;
}

/** Saves `content` (text, or a Blob such as a zip) as the file `name`. */
function download(name, content) {
  const type = content instanceof Blob ? content.type : 'application/json';
  const url = URL.createObjectURL(new Blob([content], { type }));
  const link = document.createElement('a');
  link.href = url;
  link.download = name;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

$('export-design').addEventListener('click', async () => {
  try {
    const { value } = await worker.call('designJson', { design });
    download('preview-design.json', value);
    status('design downloaded');
  } catch (e) {
    showError(e);
  }
});

setUpExport({ worker, current: () => ({ design, presetId }), download, status, showError });

$('import-design').addEventListener('change', async (event) => {
  const [file] = event.target.files;
  event.target.value = '';
  if (!file) return;
  try {
    const imported = parseDesign(await file.text(), `the file ${file.name}`);
    lastSimulation = currentSimulation();
    presetId = null;
    describePreset();
    writeControls(imported);
    submit(imported);
    undoSteps.commit();
    status(`opened ${file.name}`);
  } catch (e) {
    showError(e);
  }
});

$('copy-link').addEventListener('click', async () => {
  saveNow();
  try {
    await navigator.clipboard.writeText(location.href);
    status('link copied');
  } catch {
    status('the address bar holds the link');
  }
});

// ---------------------------------------------------------------------------------------
// Presets.

const currentPreset = () => presets.find((p) => p.id === presetId)?.preset;

/** The closed loop's reference: the preset's, else the last preset's, else the first one's. */
const currentSimulation = () => currentPreset()?.simulation ?? lastSimulation
  ?? presets.find((p) => p.preset.simulation)?.preset.simulation;

/** What Play shows: the preset's recorded run (the bicycle), else the closed loop's simulation. */
const currentPlayback = () => {
  const recording = currentPreset()?.recording;
  return recording ? { recording } : { simulation: currentSimulation() };
};

async function fetchJson(path) {
  const response = await fetch(path);
  if (!response.ok) throw new Error(`${path}: HTTP ${response.status}`);
  return response.json();
}

/** Reads www/presets/index.json (file names in menu order) and every preset it lists. */
async function loadPresets() {
  const catalogue = await fetchJson('presets/index.json');
  presets = await Promise.all(catalogue.presets.map(async (file) => {
    const preset = await fetchJson(`presets/${file}`);
    return { id: file.replace(/\.json$/, ''), label: preset.name, preset };
  }));
  ui.preset.replaceChildren();
  const custom = new Option('(your design)', '');
  custom.disabled = true;
  ui.preset.append(custom);
  for (const entry of presets) {
    ui.preset.append(new Option(entry.label, entry.id));
  }
}

function describePreset() {
  const entry = presets.find((p) => p.id === presetId);
  ui.preset.value = entry?.id ?? '';
  ui.presetDescription.textContent = entry?.preset.description ?? '';
  try {
    bicycleModes.show(entry?.preset.recording);
  } catch (e) {
    showError(new Error(`The bicycle's eigenvalue chart could not be drawn: ${e.message}`));
  }
  // A preset's `walkthrough` (the rig presets'): the design in steps, as text.
  const steps = Array.isArray(entry?.preset.walkthrough) ? entry.preset.walkthrough : [];
  const walkthrough = $('preset-walkthrough');
  walkthrough.hidden = steps.length === 0;
  walkthrough.querySelector('ol').replaceChildren(...steps.map((step) => {
    const item = document.createElement('li');
    item.textContent = step;
    return item;
  }));
}

/** Shows whether the design was edited since its preset was chosen. */
function markEdited(on) {
  edited = on;
  ui.presetDescription.classList.toggle('edited', on);
}

function choosePreset(id) {
  const entry = presets.find((p) => p.id === id);
  if (!entry) return;
  presetId = id;
  lastSimulation = entry.preset.simulation ?? lastSimulation;
  describePreset();
  markEdited(false);
  const d = clone(entry.preset.design);
  if (Array.isArray(entry.preset.steps)) d.steps = entry.preset.steps.filter((n) => n !== d.preview);
  gammaScale = new GammaScale(1, 1);
  simulation.clear();
  writeControls(d);
  submit(d);
}

ui.preset.addEventListener('change', () => choosePreset(ui.preset.value));

// ---------------------------------------------------------------------------------------
// The tuning bench: pinned designs (www/compare.js) and step requirements (www/bench.js),
// both computed by a second worker, whose session the page's edits do not disturb.

const benchWorker = new WorkerClient(new URL('./worker.js', import.meta.url));
/**
 * A noisy-preview design's benefit table, asked for once its view is drawn (its
 * brute-force solves would hold up the edit), in the bench's worker; shown only while
 * that design is still the one drawn.
 */
const noisyBenefit = new LatestOnly(
  (job) => benchWorker.call('noisyBenefit', { design: job.design }),
  (job, { value, error }) => {
    if (good?.design !== job.design) return;
    showBenefit($('noisy-preview'), error ?? value.value, good.view, fmt);
  },
);
const redrawBench = () => {
  if (!good) return;
  drawCharts(good.view, true);
  showSpecs($('specs'), good.view, requirements.value);
};
const compare = new Compare({
  pinButton: $('compare-pin'),
  list: $('compare-list'),
  table: $('compare-table'),
  worker: benchWorker,
  current: () => ({
    design: good?.design,
    view: good?.view,
    name: good ? `${good.design.norm === 'hinf' ? 'H∞' : 'H₂'} N = ${good.design.preview}` : '',
  }),
  onChange: redrawBench,
  status,
  storage: browserStorage(),
  location,
  history,
});
const requirements = new Requirements({
  inputs: { overshootPercent: $('requirement-overshoot'), settlingTime: $('requirement-settling'), peakControl: $('requirement-control') },
  result: $('requirements-result'),
  worker: benchWorker,
  onChange: redrawBench,
  usePreview: (n) => {
    ui.previewNumber.value = String(n);
    for (const type of ['input', 'change']) ui.previewNumber.dispatchEvent(new Event(type, { bubbles: true }));
  },
  storage: browserStorage(),
});

// ---------------------------------------------------------------------------------------
// Start: the wasm for drawing, the presets, then the link's or the stored design.

try {
  await init();
  await loadPresets();
} catch (e) {
  showError(new Error(`Could not load the page's WebAssembly build or presets: ${e.message}. `
    + 'Build it with scripts/serve.sh.'));
  throw e;
}

// The link and the stored design are untrusted input: whatever they hold, the page
// opens (a message says what could not be read) with the first preset at worst.
const problems = [];
let saved = loadSaved(location, browserStorage(), problems, checkSaved);
if (saved) {
  try {
    presetId = presets.some((p) => p.id === saved.design.preset) ? saved.design.preset : null;
    describePreset();
    markEdited(saved.design.edited);
    writeControls(saved.design.design);
    submit(saved.design.design);
  } catch (e) {
    problems.push(`the ${saved.source === 'link' ? 'link' : 'design kept in this browser'} could not be opened (${e.message})`);
    saved = null;
  }
}
if (!saved) choosePreset(presets[0]?.id);
if (problems.length) status(`${problems.join('; ')}: opened ${saved ? 'the stored design' : 'a preset'} instead`);
const pinProblems = [];
compare.load(pinProblems);
if (pinProblems.length) status([ui.actionStatus.textContent, `${pinProblems.join('; ')}: no designs pinned`].filter(Boolean).join('; '));

// Undo and redo of committed edits (www/history.js); an opened file is one too.
const undoSteps = setUpHistory({
  undoButton: $('undo'),
  redoButton: $('redo'),
  sources: [ui.form, ui.preset],
  storage: browserStorage(),
  current: () => ({ preset: presetId, edited, design }),
  apply: (state) => {
    presetId = presets.some((p) => p.id === state.preset) ? state.preset : null;
    describePreset();
    markEdited(Boolean(state.edited));
    writeControls(state.design);
    submit(state.design);
  },
});
