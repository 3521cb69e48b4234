// The bicycle preset's eigenvalue chart (#bicycle-eigenvalues) in headless Chromium: shown
// for the bicycle preset only, and drawn where its values say — the weave's real part
// (blue) crosses zero at the weave-speed mark and the capsize mode's (vermilion) at the
// capsize-speed mark, the self-stable range is shaded between the marks only, and the
// strip of the run's speeds with its design-speed discs lies at the bottom right. The
// chart's screenshots go to tests/browser/artifacts/bicycle-eigenvalues.png and, on a
// phone-sized screen, bicycle-eigenvalues-narrow.png.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node --test bicycle.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { artifacts, choosePreset as choosePresetOn, openPage } from './chromium.mjs';

/**
 * The chart's colours (wasm/src/charts/bicycle_eigenvalues.rs, charts/mod.rs) and how far
 * a pixel may be from one in each channel (anti-aliased lines; the light fills are told
 * from white and from each other only closely).
 */
const COLOURS = {
  weave: [[0, 114, 178], 40],
  capsize: [[213, 94, 0], 40],
  castering: [[0, 158, 115], 40],
  stable: [[222, 241, 228], 4],
  run: [[204, 229, 245], 4],
  design: [[30, 30, 30], 40],
  mark: [[90, 90, 90], 12],
};

let chromium;
let page;
const errors = [];

before(async () => {
  chromium = await openPage('bicycle', errors);
  ({ page } = chromium);
});

after(async () => {
  await chromium?.close();
});

const choosePreset = (value) => choosePresetOn(page, value);

/** For each colour of COLOURS and each column of the chart, the rows of its pixels. */
function census() {
  return page.evaluate((colours) => {
    const canvas = document.getElementById('bicycle-eigenvalues');
    const { width, height } = canvas;
    const data = canvas.getContext('2d').getImageData(0, 0, width, height).data;
    const rows = Object.fromEntries(Object.keys(colours).map((k) => [k, Array.from({ length: width }, () => [])]));
    for (let y = 0; y < height; y += 1) {
      for (let x = 0; x < width; x += 1) {
        const i = 4 * (y * width + x);
        for (const [name, [[r, g, b], tol]] of Object.entries(colours)) {
          if (Math.abs(data[i] - r) <= tol && Math.abs(data[i + 1] - g) <= tol && Math.abs(data[i + 2] - b) <= tol) {
            rows[name][x].push(y);
          }
        }
      }
    }
    return { width, height, rows };
  }, COLOURS);
}

/** The columns of the two vertical marks: runs of mark-grey taller than half the canvas. */
function markColumns({ height, rows }) {
  const tall = rows.mark.map((ys, x) => (ys.length > 0.5 * height ? x : -1)).filter((x) => x >= 0);
  const groups = [];
  for (const x of tall) {
    if (groups.length && x - groups.at(-1).at(-1) <= 2) groups.at(-1).push(x);
    else groups.push([x]);
  }
  return groups.map((g) => g.reduce((a, b) => a + b, 0) / g.length);
}

const mean = (ys) => ys.reduce((a, b) => a + b, 0) / ys.length;

test('the bicycle preset shows its eigenvalues against speed where the values put them', async (t) => {
  const options = await page.$$eval('#preset option', (list) => list.map((o) => o.value).filter(Boolean));
  assert.ok(options.includes('bicycle-chicane'), JSON.stringify(options));
  assert.equal(await page.isVisible('#bicycle-modes'), false, 'hidden before the bicycle preset is chosen');
  await choosePreset('bicycle-chicane');
  assert.equal(await page.isVisible('#bicycle-modes'), true);
  await page.locator('#bicycle-modes').screenshot({ path: join(artifacts, 'bicycle-eigenvalues.png') });
  // The same module instance as the page's: the sweep the chart was drawn from.
  const sweep = await page.evaluate(async () => {
    const wasm = await import('./pkg/preview_wasm.js');
    const started = performance.now();
    const s = wasm.bicycleEigenvalues('thesis');
    const ms = performance.now() - started;
    const file = performance.getEntriesByType('resource').find((e) => e.name.endsWith('presets/bicycle-chicane.json'));
    return {
      weave: s.weaveSpeed, capsize: s.capsizeSpeed, parameters: s.parameters, ms,
      file: file && { bytes: file.decodedBodySize, ms: file.duration },
    };
  });
  // Printed only (timed assertions are not allowed): what loading the preset costs.
  t.diagnostic(`preset file ${JSON.stringify(sweep.file)}; eigenvalue sweep ${sweep.ms.toFixed(1)} ms`);
  assert.equal(sweep.parameters, 'thesis');
  assert.ok(Math.abs(sweep.weave - 4.29) < 0.05 && Math.abs(sweep.capsize - 6.02) < 0.05, JSON.stringify(sweep));

  const c = await census();
  const marks = markColumns(c);
  assert.equal(marks.length, 2, `two speed marks: ${JSON.stringify(marks)}`);
  const [xw, xc] = marks;
  const px = (v) => Math.round(xw + ((v - sweep.weave) * (xc - xw)) / (sweep.capsize - sweep.weave));
  const rowsAt = (name, v) => c.rows[name][px(v)];
  // The zero of the eigenvalue axis: where the weave's real part crosses the weave mark.
  const zero = mean([...c.rows.weave[Math.round(xw) - 3], ...c.rows.weave[Math.round(xw) + 3]]);
  assert.ok(Number.isFinite(zero), 'the weave crosses the weave mark');
  const capsizeZero = mean([...c.rows.capsize[Math.round(xc) - 3], ...c.rows.capsize[Math.round(xc) + 3]]);
  assert.ok(Math.abs(capsizeZero - zero) < 0.02 * c.height, `capsize crosses 0 at its mark (${capsizeZero} vs ${zero})`);
  // Below the weave speed the weave grows (above zero), between the marks it is damped
  // (below zero); the capsize mode is damped at 5 m/s and grows at 8 m/s.
  assert.ok(rowsAt('weave', 2).some((y) => y < zero - 0.05 * c.height), 'weave unstable at 2 m/s');
  assert.ok(rowsAt('weave', 5).every((y) => y > zero), `weave damped at 5 m/s: ${rowsAt('weave', 5)} vs ${zero}`);
  assert.ok(mean(rowsAt('capsize', 5)) > zero && mean(rowsAt('capsize', 8)) < zero, 'capsize sign');
  assert.ok(rowsAt('castering', 1).some((y) => y > zero + 0.1 * c.height), 'castering well below zero at 1 m/s');
  // The self-stable shade between the marks only.
  assert.ok(rowsAt('stable', 5).length > 0.3 * c.height, 'shaded at 5 m/s');
  for (const v of [3, 8]) assert.equal(rowsAt('stable', v).length, 0, `not shaded at ${v} m/s`);
  // The run's speeds (5.9–10 m/s) as a strip at the bottom, with filled design-speed discs.
  const strip = rowsAt('run', 8);
  assert.ok(strip.length > 0 && Math.min(...strip) > zero + 0.3 * c.height, `run strip at the bottom: ${strip.length}`);
  assert.equal(rowsAt('run', 3).length, 0, 'no strip at 3 m/s');
  const disc = rowsAt('design', 7).filter((y) => y >= Math.min(...strip) - 4 && y <= Math.max(...strip) + 4);
  assert.ok(disc.length >= 4, `a filled disc at V_f = 7 m/s: ${disc}`);

  // On a phone-sized screen the chart is redrawn at its new size.
  await page.setViewportSize({ width: 400, height: 800 });
  await page.waitForFunction((w) => document.getElementById('bicycle-eigenvalues').width !== w, c.width);
  await page.locator('#bicycle-modes').screenshot({ path: join(artifacts, 'bicycle-eigenvalues-narrow.png') });
  await page.setViewportSize({ width: 1280, height: 800 });

  const other = options.find((o) => o !== 'bicycle-chicane');
  await choosePreset(other);
  assert.equal(await page.isVisible('#bicycle-modes'), false, `hidden for ${other}`);
  assert.deepEqual(errors, []);
});

test('the sweep names its parameter set and refuses another', async () => {
  const result = await page.evaluate(async () => {
    const wasm = await import('./pkg/preview_wasm.js');
    try {
      wasm.bicycleEigenvalues('penny-farthing');
      return null;
    } catch (e) {
      return { message: e.message, field: e.field };
    }
  });
  assert.equal(result?.field, 'parameters');
  assert.match(result.message, /penny-farthing.*benchmark.*thesis/);
});
