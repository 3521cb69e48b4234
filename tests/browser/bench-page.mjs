// Benchmark (not a test): the page's edit → redraw time in headless Chromium, from its own
// #latency counter, for every preset at several preview lengths N.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node tests/browser/bench-page.mjs [--edits 15] [--sizes 10,100,300,1000] [--only id,id]
//       [--walk] [--drag siso_h2,ch8_we1000,toolbox_demo | none] [--drag-moves 120]
//
// scripts/bench-page.sh builds the release page, serves it and runs this. For each preset
// and N the page is first moved to N (not counted), then N is edited `--edits` times,
// alternating N and N − 1 through #preview-number as a user typing would (one input event
// each); each edit waits for its redraw and one animation frame before the next, so no
// edit queues behind another. The page keeps the syntheses of recent N, so after the
// first two edits the alternation redoes only the view; with --walk each edit is a new
// N instead (N + 1, N + 2, …), as a slow drag gives, and nothing is reused. Prints markdown: the median and 95th percentile of the
// edit → redraw time per cell, then the median breakdown at each N (worker, of which
// synthesis, the rest of the view, and drawing). The numbers are the page's own:
// #latency's data-last-ms, data-worker-ms, data-draw-ms and the view's synthesis time.
// Then a root of the plant pole-zero map is dragged (see below) and its frame rate printed.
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
const walk = args.includes('--walk');
/** The N of edit i at a cell of length n. */
const editedPreview = (n, i) => (walk ? n + i + 1 : (i % 2 === 0 ? n - 1 : n));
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
      const s = await editPreview(editedPreview(n, i));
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

// ---------------------------------------------------------------------------------------
// Dragging a root of the plant map (www/plant-map.js): one pointer move per animation
// frame across the map, as a user's drag delivers them. Measured in the page: the frame
// intervals while dragging (requestAnimationFrame timestamps), the map's own work per
// move (G rebuilt in wasm, the editor text, the markers; its data-update-ms), and how
// many syntheses the coalescing let finish during the drag.
const dragIds = option('drag', 'siso_h2,ch8_we1000,toolbox_demo').split(',').filter((id) => id && id !== 'none');
const dragMoves = Number(option('drag-moves', '120'));
const dragRows = [];
for (const id of dragIds) {
  if (!presets.some((p) => p.id === id)) continue;
  const before = await count();
  await page.selectOption('#preset', id);
  await waitDrawn(before);
  // A design given as matrices has no plant editor, and so no plant map.
  const box = await page.locator('#plant-root-0').boundingBox();
  if (!box) continue;
  const from = { x: box.x + box.width / 2, y: box.y + box.height / 2 };
  const syntheses = await count();
  await page.evaluate(() => {
    window.dragFrames = [];
    window.dragUpdates = [];
    const svg = document.getElementById('plant-pole-zero');
    window.dragObserver?.disconnect();
    window.dragObserver = new MutationObserver(() => window.dragUpdates.push(Number(svg.dataset.updateMs)));
    window.dragObserver.observe(svg, { attributes: true, attributeFilter: ['data-update-ms'] });
    const tick = (t) => { window.dragFrames.push(t); if (!window.dragStop) requestAnimationFrame(tick); };
    window.dragStop = false;
    requestAnimationFrame(tick);
  });
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= dragMoves; k += 1) {
    // Back and forth along a 60-pixel diagonal.
    const f = Math.sin((Math.PI * k) / 40);
    await page.mouse.move(from.x - 60 * Math.abs(f), from.y - 30 * f);
    await page.evaluate(() => new Promise(requestAnimationFrame));
  }
  await page.mouse.up();
  const sample = await page.evaluate(() => {
    window.dragStop = true;
    const t = window.dragFrames;
    return { intervals: t.slice(1).map((x, i) => x - t[i]), span: t.at(-1) - t[0], frames: t.length, updates: window.dragUpdates };
  });
  await waitDrawn(syntheses);
  const done = await count();
  dragRows.push({
    id,
    fps: (1000 * (sample.frames - 1)) / sample.span,
    median: quantile(sample.intervals, 0.5),
    p95: quantile(sample.intervals, 0.95),
    update: quantile(sample.updates, 0.5),
    updateP95: quantile(sample.updates, 0.95),
    moves: sample.updates.length,
    syntheses: done - syntheses,
  });
  console.error(`drag ${id}: ${dragRows.at(-1).fps.toFixed(1)} frames/s`);
}
await close();

const norm = (d) => `${d.norm === 'hinf' ? 'H∞' : 'H2'}, ${d.information}`;
if (rows.length) {
  console.log(`Edit → redraw (ms), median / 95th percentile of ${edits} edits of N per cell`
    + ` (${walk ? 'each a new N: N + 1, N + 2, …' : 'N − 1 and N in turn'};`
    + ' the page\'s #latency, release build, headless Chromium):\n');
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
}

if (dragRows.length) {
  console.log(`\nDragging a plant root: ${dragMoves} pointer moves, one per animation frame (frame intervals from`
    + ' requestAnimationFrame; the map\'s work per move; syntheses finished while dragging):\n');
  console.log('| preset | frames/s | frame interval median / p95 (ms) | map update per move median / p95 (ms) | moves written | syntheses |');
  console.log('|---|---:|---:|---:|---:|---:|');
  for (const r of dragRows) {
    console.log(`| ${r.id} | ${r.fps.toFixed(1)} | ${ms(r.median)} / ${ms(r.p95)} | ${ms(r.update)} / ${ms(r.updateP95)} | ${r.moves} | ${r.syntheses} |`);
  }
}
