// Benchmark (not a test): the page's edit → redraw time in headless Chromium, from its own
// #latency counter, for every preset at several preview lengths N.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node tests/browser/bench-page.mjs [--edits 15] [--sizes 10,100,300,1000] [--only id,id]
//
// scripts/bench-page.sh builds the release page, serves it and runs this. For each preset
// and N the page is first moved to N (not counted), then N is edited `--edits` times,
// alternating N and N − 1 through #preview-number as a user typing would (one input event
// each); each edit waits for its redraw and one animation frame before the next, so no
// edit queues behind another. Prints markdown: the median and 95th percentile of the
// edit → redraw time per cell, then the median breakdown at each N (worker, of which
// synthesis, the rest of the view, and drawing). The numbers are the page's own:
// #latency's data-last-ms, data-worker-ms, data-draw-ms and the view's synthesis time.
import { launch } from './chromium.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const url = process.env.PREVIEW_URL;
if (!url) {
  console.error('set PREVIEW_URL to the served www/ (scripts/bench-page.sh does)');
  process.exit(2);
}
const edits = Number(option('edits', '15'));
const sizes = option('sizes', '10,100,300,1000').split(',').map(Number);
const only = option('only', '').split(',').filter(Boolean);
const TIMEOUT = 600_000;

const { page, close } = await launch('bench-page');
page.on('pageerror', (err) => console.error(`page error: ${err.message}`));
await page.goto(url);

const count = () => page.evaluate(() => Number(document.getElementById('latency').dataset.count));
async function waitDrawn(n) {
  await page.waitForFunction((c) => Number(document.getElementById('latency').dataset.count) > c
    && document.getElementById('busy').textContent === '', n, { timeout: TIMEOUT });
}
await waitDrawn(0);

/** One edit of N: sets #preview-number, fires one input event, waits for the redraw. */
async function editPreview(n) {
  const before = await count();
  await page.evaluate((v) => {
    const node = document.getElementById('preview-number');
    node.value = String(v);
    node.dispatchEvent(new Event('input', { bubbles: true }));
  }, n);
  await waitDrawn(before);
  // The error box is shown when the design failed: that edit has no redraw to time.
  const sample = await page.evaluate(() => {
    const d = document.getElementById('latency').dataset;
    const error = document.getElementById('error');
    const synthesisText = document.getElementById('synthesis-ms').textContent;
    const parsed = synthesisText.startsWith('<') ? 0.5 : Number.parseFloat(synthesisText);
    const draw = (d.drawMs ?? '').split(',').map((s) => Number(s.trim().split(' ').pop()))
      .filter(Number.isFinite).reduce((a, b) => a + b, 0);
    return {
      error: error.hidden ? null : error.textContent,
      total: Number(d.lastMs),
      worker: Number(d.workerMs),
      synthesis: d.synthesisMs !== undefined ? Number(d.synthesisMs) : parsed,
      draw,
      preview: Number(d.preview),
    };
  });
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => resolve())));
  return sample;
}

const presets = await page.evaluate(() => [...document.getElementById('preset').options]
  .filter((o) => !o.disabled && o.value !== '').map((o) => ({ id: o.value, label: o.textContent })));

const quantile = (values, q) => {
  const s = [...values].sort((a, b) => a - b);
  if (s.length === 0) return NaN;
  return s[Math.min(s.length - 1, Math.ceil(q * s.length) - 1)];
};
const ms = (x) => (Number.isFinite(x) ? (x < 10 ? x.toFixed(1) : x.toFixed(0)) : '–');

const rows = [];
for (const preset of presets) {
  if (only.length && !only.includes(preset.id)) continue;
  const before = await count();
  await page.selectOption('#preset', preset.id);
  await waitDrawn(before);
  const design = await page.evaluate(() => ({
    norm: document.getElementById('norm').value,
    information: document.getElementById('information').value,
  }));
  const cells = [];
  for (const n of sizes) {
    await editPreview(n);
    const samples = [];
    let failure = null;
    for (let i = 0; i < edits; i++) {
      const s = await editPreview(i % 2 === 0 ? n - 1 : n);
      if (s.error) failure = s.error;
      else samples.push(s);
    }
    const pick = (key) => samples.map((s) => s[key]);
    cells.push({
      n,
      failure,
      median: quantile(pick('total'), 0.5),
      p95: quantile(pick('total'), 0.95),
      worker: quantile(pick('worker'), 0.5),
      synthesis: quantile(pick('synthesis'), 0.5),
      view: quantile(samples.map((s) => s.worker - s.synthesis), 0.5),
      draw: quantile(pick('draw'), 0.5),
      count: samples.length,
    });
    console.error(`${preset.id} N=${n}: median ${ms(cells.at(-1).median)} ms, p95 ${ms(cells.at(-1).p95)} ms`
      + (failure ? ` (failed: ${failure})` : ''));
  }
  rows.push({ preset, design, cells });
}
await close();

const norm = (d) => `${d.norm === 'hinf' ? 'H∞' : 'H2'}, ${d.information}`;
console.log(`Edit → redraw (ms), median / 95th percentile of ${edits} edits of N per cell`
  + ' (the page\'s #latency, release build, headless Chromium):\n');
console.log(`| preset | norm, information | ${sizes.map((n) => `N = ${n}`).join(' | ')} |`);
console.log(`|---|---|${sizes.map(() => '---:').join('|')}|`);
for (const { preset, design, cells } of rows) {
  const cell = (c) => (c.count === 0 ? `failed: ${c.failure}` : `${ms(c.median)} / ${ms(c.p95)}`);
  console.log(`| ${preset.label} | ${norm(design)} | ${cells.map(cell).join(' | ')} |`);
}
console.log('\nMedian breakdown (ms): worker (synthesis + rest of the view) + drawing on the page:\n');
console.log(`| preset | ${sizes.map((n) => `N = ${n}`).join(' | ')} |`);
console.log(`|---|${sizes.map(() => '---').join('|')}|`);
for (const { preset, cells } of rows) {
  const cell = (c) => `${ms(c.worker)} (${ms(c.synthesis)} + ${ms(c.view)}) + ${ms(c.draw)}`;
  console.log(`| ${preset.label} | ${cells.map(cell).join(' | ')} |`);
}
