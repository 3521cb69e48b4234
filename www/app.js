// The page's behaviour: loads the WebAssembly build (www/pkg/, made by wasm-pack) and
// redraws the pole-zero map on every edit. Bad text shows its message in #error and
// leaves the last good plot in place.
import init, { drawPoleZero } from './pkg/preview_wasm.js';

const editor = document.getElementById('plant-editor');
const sampleTime = document.getElementById('sample-time');
const canvas = document.getElementById('pole-zero');
const error = document.getElementById('error');
const chart = canvas.closest('section');

/** The last input that drew successfully, redrawn when the canvas changes size. */
let lastGood = null;

/** The sample-time field as the bindings take it: undefined when empty. */
function readSampleTime() {
  const text = sampleTime.value.trim();
  return text === '' ? undefined : Number(text);
}

function showError(field, message) {
  error.textContent = message;
  error.hidden = false;
  field?.setAttribute('aria-invalid', 'true');
  chart.classList.add('stale');
}

function clearError() {
  error.textContent = '';
  error.hidden = true;
  editor.removeAttribute('aria-invalid');
  sampleTime.removeAttribute('aria-invalid');
  chart.classList.remove('stale');
}

const number = new Intl.NumberFormat('en', { maximumSignificantDigits: 5 });

/** Whether `x` is rounding noise next to a root of modulus `size`. */
const negligible = (x, size) => Math.abs(x) <= 1e-12 * Math.max(1, size);

/** A list of roots in ascending real part, conjugate pairs written once as `a ± bj`. */
function formatRoots(roots) {
  const shown = [];
  for (const { re, im } of roots) {
    const size = Math.hypot(re, im);
    const r = negligible(re, size) ? 0 : re;
    const i = negligible(im, size) ? 0 : im;
    if (i >= 0) shown.push({ r, i }); // i < 0: written with its conjugate
  }
  shown.sort((a, b) => a.r - b.r || a.i - b.i);
  const text = ({ r, i }) => (i === 0 ? number.format(r) : `${number.format(r)} ± ${number.format(i)}j`);
  return shown.length === 0 ? 'none' : shown.map(text).join(', ');
}

function draw(input) {
  const map = drawPoleZero(canvas, input.text, input.ts);
  document.getElementById('poles').textContent = formatRoots(map.poles);
  document.getElementById('zeros').textContent = formatRoots(map.zeros);
  canvas.setAttribute('aria-label',
    `Pole-zero map (${map.domain}): poles ${formatRoots(map.poles)}; zeros ${formatRoots(map.zeros)}`);
  return map;
}

function redraw() {
  const input = { text: editor.value, ts: readSampleTime() };
  try {
    draw(input);
    lastGood = input;
    clearError();
  } catch (e) {
    const field = /sample time/i.test(e.message) ? sampleTime : editor;
    showError(field, e.message);
  }
}

try {
  await init();
} catch (e) {
  showError(null, `Could not load the WebAssembly build (www/pkg/): ${e.message}. Build it with scripts/serve.sh.`);
  throw e;
}
editor.addEventListener('input', redraw);
sampleTime.addEventListener('input', redraw);
new ResizeObserver(() => { if (lastGood) draw(lastGood); }).observe(canvas);
redraw();
