// End-to-end tests of the teaching bench in headless Debian Chromium (playwright-core):
// the #specs table of step-response figures against the test's own computation of the
// same figures from the drawn responses, the #preview-gains chart on every preset, the
// ZMP walking preset (the classic preview-gain curve, and Play walking the cart-table
// model with the ZMP and centre-of-mass traces), undo and redo, two pinned designs
// overlaid and compared, and the requirement bands' smallest N. Screenshots go to
// tests/browser/artifacts/.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node --test     (scripts/test.sh serves www/)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SYNTHESIS_TIMEOUT, artifacts, choosePreset as choosePresetOn, drawnCount as drawnCountOf, openPage, waitDrawn as waitDrawnOf } from './chromium.mjs';

const url = process.env.PREVIEW_URL;

let chromium;
let page;
const consoleErrors = [];

before(async () => {
  chromium = await openPage('bench', consoleErrors);
  page = chromium.page;
});

after(async () => {
  await chromium?.close();
});

const drawnCount = () => drawnCountOf(page);
const waitDrawn = (count) => waitDrawnOf(page, count);

async function choosePreset(value) {
  await choosePresetOn(page, value);
  assert.equal(await page.locator('#error').isVisible(), false, `preset ${value}: ${await page.locator('#error').textContent()}`);
}

/** Non-white pixels of a canvas. */
const inked = (id) => page.evaluate((i) => {
  const canvas = document.getElementById(i);
  const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
  let n = 0;
  for (let k = 0; k < data.length; k += 4) if (data[k] < 245 || data[k + 1] < 245 || data[k + 2] < 245) n += 1;
  return { n, size: canvas.width * canvas.height };
}, id);

async function shot(name, selector = null) {
  if (selector) {
    await page.locator(selector).screenshot({ path: join(artifacts, name) });
    return;
  }
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(artifacts, name), fullPage: true });
}

/** The step responses the worker computed for the drawn view, and the #specs rows. */
async function stepsAndTable() {
  await page.waitForTimeout(500); // the page writes the design into the link 300 ms after an edit
  return page.evaluate(async () => {
    const { WorkerClient } = await import('./worker-client.js');
    const { forCompute } = await import('./design.js');
    const { designFromHash } = await import('./state.js');
    const saved = designFromHash(location.hash);
    const worker = new WorkerClient(new URL('./worker.js', location.href));
    const { value } = await worker.call('compute', { design: forCompute(saved.design) });
    const rows = [...document.querySelectorAll('#specs tbody tr')].map((tr) => [...tr.cells].map((c) => c.textContent));
    return { ts: value.sampleTime, steps: value.steps.map((s) => ({ preview: s.preview, t: [...s.t], r: [...s.reference], y: [...s.output], u: [...s.control] })), rows };
  });
}

/** The test's own figures of a sampled unit step response (the definitions of #specs). */
function figures({ t, r, y, u }) {
  const yf = y[y.length - 1];
  const cross = (level) => {
    const i = y.findIndex((v) => (level >= 0 ? v >= level : v <= level));
    if (i <= 0) return i === 0 ? t[0] : NaN;
    return t[i - 1] + ((t[i] - t[i - 1]) * (level - y[i - 1])) / (y[i] - y[i - 1]);
  };
  const peak = Math.max(...u.map(Math.abs));
  const first = u.findIndex((v) => Math.abs(v) > 0.01 * peak);
  const before = t.filter((s) => s < 0).length;
  // The last time outside ±2 % of the final value, interpolated onto the band's edge.
  const band = 0.02 * Math.abs(yf);
  const last = y.findLastIndex((v) => Math.abs(v - yf) > band);
  const edge = last >= 0 && y[last] > yf ? yf + band : yf - band;
  const settling = last < 0 ? 0
    : Math.max(0, t[last] + ((t[last + 1] - t[last]) * (edge - y[last])) / (y[last + 1] - y[last]));
  return {
    rise: cross(0.9 * yf) - cross(0.1 * yf),
    settling,
    overshoot: Math.max(0, ...y.map((v) => (100 * (v - yf)) / yf)),
    error: r[r.length - 1] - yf,
    peak,
    anticipation: Math.max(0, before - first),
    spacing: Math.max(...t.slice(1).map((s, i) => s - t[i])),
  };
}

const value = (cell) => Number(cell.replace(/[^0-9eE.+−-]/g, '').replace('−', '-'));

test('#specs shows the figures of every step response, as the test computes them from the responses', async () => {
  await choosePreset('tracking-integral');
  await page.waitForFunction(() => document.querySelectorAll('#specs tbody tr').length > 0);
  const { ts, steps, rows } = await stepsAndTable();
  assert.equal(rows.length, steps.length, 'one row per step response');
  for (const [i, step] of steps.entries()) {
    const row = rows[i];
    const own = figures(step);
    assert.equal(row[0], String(step.preview), 'the N column');
    // The view's series are thinned for drawing; the table's figures come from the full
    // responses, so times agree to the thinned spacing, magnitudes to 4 significant digits.
    assert.ok(Math.abs(value(row[1]) - own.rise) <= own.spacing + 1e-3 * own.rise, `N = ${step.preview}: rise ${row[1]} vs ${own.rise}`);
    assert.ok(Math.abs(value(row[2]) - own.overshoot) <= 0.05 + 2e-3 * own.overshoot, `overshoot ${row[2]} vs ${own.overshoot}`);
    assert.ok(Math.abs(value(row[3]) - own.settling) <= own.spacing + 1e-3 * own.settling, `settling ${row[3]} vs ${own.settling}`);
    assert.ok(Math.abs(value(row[4]) - own.error) <= 1e-3 * Math.max(1e-3, Math.abs(own.error)) + 1e-9, `error ${row[4]} vs ${own.error}`);
    assert.ok(Math.abs(value(row[5]) - own.peak) <= 1e-3 * own.peak, `peak |u| ${row[5]} vs ${own.peak}`);
    const anticipation = Number(row[6].split(' ')[0]);
    assert.ok(Math.abs(anticipation - own.anticipation) <= own.spacing / ts + 1, `anticipation ${row[6]} vs ${own.anticipation}`);
  }
  const longest = rows.at(-1);
  assert.ok(Number(longest[6].split(' ')[0]) > 0, `the longest preview anticipates the step: ${longest}`);
  await shot('bench-specs.png', '.bench');
});

test('#preview-gains is drawn for every preset', async () => {
  const values = await page.$$eval('#preset option', (options) => options.map((o) => o.value).filter(Boolean));
  for (const v of values) {
    await choosePreset(v);
    const { n, size } = await inked('preview-gains');
    assert.ok(n > 0.01 * size, `${v}: #preview-gains is drawn (${n} inked pixels)`);
  }
});

test('the ZMP walking preset shows the classic preview gains and walks with the ZMP and CoM traces', async () => {
  await choosePreset('zmp_walking');
  const rows = await page.$$eval('#specs tbody tr', (trs) => trs.map((tr) => tr.dataset.preview));
  assert.deepEqual(rows, ['0', '40', '320']);
  await page.selectOption('#sim-speed', '10');
  await page.click('#sim-play');
  await page.waitForFunction(() => document.getElementById('sim-play').getAttribute('aria-pressed') === 'false'
    && Number(document.getElementById('sim-time').textContent) > 7.9, null, { timeout: 60_000 });
  const { n, size } = await inked('simulation');
  assert.ok(n > 0.01 * size, 'the walk is drawn');
  await shot('bench-zmp-walk.png');
  assert.deepEqual(consoleErrors, [], 'no console errors');
});

/** A committed edit of an input as a user makes it: input events while moving, one change at the end. */
async function commit(selector, value) {
  const count = await drawnCount();
  await page.evaluate(([s, v]) => {
    const node = document.querySelector(s);
    node.value = String(v);
    node.dispatchEvent(new Event('input', { bubbles: true }));
    node.dispatchEvent(new Event('change', { bubbles: true }));
  }, [selector, value]);
  await waitDrawn(count);
}

/** The link's hash once the page has written the shown design into it. */
async function settledHash() {
  await page.waitForTimeout(500);
  return page.evaluate(() => location.hash);
}

async function clickAndDraw(selector) {
  const count = await drawnCount();
  await page.click(selector);
  await waitDrawn(count);
  return settledHash();
}

test('undo and redo restore the exact design (the link is equal), one step per committed edit, after a reload too', async () => {
  await choosePreset('siso_h2');
  const start = await settledHash();
  await commit('#preview-length', 30);
  const thirty = await settledHash();
  await commit('#preview-length', 45);
  const fortyFive = await settledHash();
  assert.notEqual(thirty, start);
  assert.notEqual(fortyFive, thirty);
  assert.equal(await clickAndDraw('#undo'), thirty, 'undo: back to N = 30');
  assert.equal(await page.inputValue('#preview-number'), '30');
  assert.equal(await clickAndDraw('#undo'), start, 'undo again: the preset as chosen');
  assert.equal(await clickAndDraw('#redo'), thirty, 'redo: N = 30 again');
  // The history survives a reload: the page opens the link's design, and redo still works.
  await page.reload();
  await waitDrawn(0);
  assert.equal(await settledHash(), thirty);
  assert.equal(await clickAndDraw('#redo'), fortyFive, 'redo after the reload: N = 45');
  // Ctrl+Z outside a text field undoes as the button does.
  const count = await drawnCount();
  await page.locator('body').press('Control+z');
  await waitDrawn(count);
  assert.equal(await settledHash(), thirty, 'Ctrl+Z');
  const again = await drawnCount();
  await page.locator('body').press('Control+Shift+z');
  await waitDrawn(again);
  assert.equal(await settledHash(), fortyFive, 'Ctrl+Shift+Z');
  assert.deepEqual(consoleErrors, [], 'no console errors');
});

/** Pixels of a canvas within 12 of `rgb` in every channel (a line drawn in that colour). */
const colourPixels = (id, rgb) => page.evaluate(([i, [r, g, b]]) => {
  const canvas = document.getElementById(i);
  const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
  let n = 0;
  for (let k = 0; k < data.length; k += 4) {
    if (Math.abs(data[k] - r) <= 12 && Math.abs(data[k + 1] - g) <= 12 && Math.abs(data[k + 2] - b) <= 12) n += 1;
  }
  return n;
}, [id, rgb]);

/** palette::PINS (wasm/src/charts/mod.rs), the pins' colours. */
const PINS = [[170, 20, 60], [117, 112, 179]];
const OVERLAID = ['step-response', 'bode', 'gauge', 'preview-gains'];

/** #compare-table as rows of cell texts (the header first). */
const compareTable = () => page.$$eval('#compare-table tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
const pinNames = () => page.$$eval('#compare-list .pin-name', (inputs) => inputs.map((i) => i.value));

test('two pinned designs are overlaid on the step, Bode, γ%,imp and preview-gain charts and compared in #compare-table', async () => {
  await page.evaluate(() => localStorage.removeItem('preview-lab.pins'));
  await choosePreset('siso_h2');
  await commit('#preview-length', 5);
  const normAt5 = await page.textContent('#closed-loop-norm');
  await page.click('#compare-pin');
  await commit('#preview-length', 40);
  await page.click('#compare-pin');
  await commit('#preview-length', 20);
  assert.deepEqual(await pinNames(), ['H₂ N = 5', 'H₂ N = 40']);
  for (const id of OVERLAID) {
    for (const [i, rgb] of PINS.entries()) {
      const n = await colourPixels(id, rgb);
      assert.ok(n > 20, `#${id}: pin ${i + 1} is drawn in rgb(${rgb}) (${n} pixels)`);
    }
  }
  const table = await compareTable();
  assert.deepEqual(table[0], ['', 'current', 'H₂ N = 5', 'H₂ N = 40']);
  const row = (name) => table.find((r) => r[0] === name);
  assert.deepEqual(row('N'), ['N', '20', '5', '40']);
  assert.equal(row('closed-loop norm')[2], normAt5, 'the pin keeps the norm it had');
  for (const name of ['γ%,imp', 'controller order', 'rise 10–90 %', 'overshoot', 'settling 2 %', 'peak |u|', 'anticipation']) {
    assert.ok(row(name).slice(1).every((cell) => cell !== '–'), `${name}: ${row(name)}`);
  }
  await shot('bench-compare.png');
  await shot('bench-compare-charts.png', '.charts:not(.bench)');

  // Rename, then reload: the pins come back from the link (and local storage).
  await page.fill('#compare-list li:nth-child(1) .pin-name', 'short preview');
  await page.press('#compare-list li:nth-child(1) .pin-name', 'Enter');
  await page.locator('#compare-list li:nth-child(1) .pin-name').blur();
  assert.equal((await compareTable())[0][2], 'short preview');
  const hash = await settledHash();
  assert.match(hash, /[#&]pins=[A-Za-z0-9_-]+/, 'the pins are in the link');
  await page.reload();
  await waitDrawn(0);
  await page.waitForFunction(() => document.querySelectorAll('#compare-list .hint').length === 0, null, { timeout: SYNTHESIS_TIMEOUT });
  assert.deepEqual(await pinNames(), ['short preview', 'H₂ N = 40']);
  await page.waitForTimeout(200);
  assert.ok(await colourPixels('step-response', PINS[1]) > 20, 'the reloaded pins are drawn');

  // Undo steps the design back without losing the pins; unpin removes one.
  const count = await drawnCount();
  await page.click('#undo');
  await waitDrawn(count);
  assert.deepEqual(await pinNames(), ['short preview', 'H₂ N = 40'], 'undo keeps the pins');
  await page.click('#compare-list li:nth-child(1) .pin-remove');
  assert.deepEqual(await pinNames(), ['H₂ N = 40']);
  assert.deepEqual((await compareTable())[0], ['', 'current', 'H₂ N = 40']);
  assert.equal(await colourPixels('bode', PINS[1]), 0, 'the unpinned design is gone from the charts');
  await page.click('#compare-list li:nth-child(1) .pin-remove');
  assert.equal(await page.locator('#compare-table').isVisible(), false);
  assert.deepEqual(consoleErrors, [], 'no console errors');
});

/** #specs rows by N: the cells of each. */
const specRows = () => page.$$eval('#specs tbody tr', (trs) => Object.fromEntries(trs.map((tr) => [tr.dataset.preview, {
  cells: [...tr.cells].map((c) => c.textContent), meets: tr.dataset.meets,
}])));

async function setRequirement(id, text) {
  await page.fill(`#${id}`, text);
  await page.dispatchEvent(`#${id}`, 'change');
}

test('requirement bands are shaded and give the smallest N that meets them; N − 1 does not', async () => {
  await choosePreset('siso_h2');
  const before = await specRows();
  const settling = (n) => value(before[n].cells[3]);
  // A settling bound the longest preview meets and no preview does not.
  const bound = Number((1.001 * settling('20')).toPrecision(4));
  assert.ok(settling('0') > bound, `N = 0 settles in ${settling('0')} s, N = 20 in ${settling('20')} s`);
  await setRequirement('requirement-settling', String(bound));
  await page.waitForFunction(() => document.getElementById('requirements-result').dataset.preview !== undefined,
    null, { timeout: SYNTHESIS_TIMEOUT });
  const found = Number(await page.getAttribute('#requirements-result', 'data-preview'));
  assert.ok(found > 0 && found <= 20, `the smallest N is ${found}`);
  const shaded = await colourPixels('step-response', [250, 218, 200]);
  assert.ok(shaded > 1000, `the band is shaded on the step chart (${shaded} pixels)`);
  const rows = await specRows();
  assert.equal(rows['20'].meets, 'true');
  assert.equal(rows['0'].meets, 'false');
  await shot('bench-requirements.png', '.bench');
  // The found N meets the bound, N − 1 does not (the page's own step responses).
  await commit('#preview-number', found);
  assert.equal((await specRows())[String(found)].meets, 'true', `N = ${found} meets settling ≤ ${bound}`);
  await commit('#preview-number', found - 1);
  const below = (await specRows())[String(found - 1)];
  assert.equal(below.meets, 'false', `N = ${found - 1} settles in ${below.cells[3]}`);
  await setRequirement('requirement-settling', '');
  // Without requirements only the anti-aliased edges of lines come near the band's colour.
  const left = await colourPixels('step-response', [250, 218, 200]);
  assert.ok(left < shaded / 100, `no band without requirements (${left} pixels)`);
  assert.deepEqual(consoleErrors, [], 'no console errors');
});

test('a |u| bound is shaded on the control panel; a bound no N meets says so; an overshoot bound gives the smallest N', async () => {
  await choosePreset('siso_h2');
  const before = await specRows();
  const band = [250, 218, 200];
  const none = await colourPixels('step-response', band);
  // |u| ≤ a millionth of the smallest peak: no preview length meets it.
  const peaks = Object.values(before).map((row) => value(row.cells[5]));
  await setRequirement('requirement-control', String(Number((1e-6 * Math.min(...peaks)).toPrecision(3))));
  await page.waitForFunction(() => /^no N up to \d+ meets them all$/.test(document.getElementById('requirements-result').textContent),
    null, { timeout: SYNTHESIS_TIMEOUT });
  assert.equal(await page.getAttribute('#requirements-result', 'data-preview'), null);
  const shaded = await colourPixels('step-response', band);
  assert.ok(shaded > none + 1000, `the |u| band is shaded (${shaded} pixels, ${none} without)`);
  assert.ok(Object.values(await specRows()).every((row) => row.meets === 'false'), 'no row meets the |u| bound');
  await setRequirement('requirement-control', '');
  // An overshoot bound between the largest and the smallest overshoot of the rows.
  const overshoots = Object.entries(before).map(([n, row]) => [Number(n), value(row.cells[2])]);
  const [lo, hi] = [Math.min(...overshoots.map(([, o]) => o)), Math.max(...overshoots.map(([, o]) => o))];
  assert.ok(hi > lo, `the step responses differ in overshoot (${lo} … ${hi} %)`);
  const bound = Number(((lo + hi) / 2).toPrecision(4));
  await setRequirement('requirement-overshoot', String(bound));
  await page.waitForFunction(() => document.getElementById('requirements-result').dataset.preview !== undefined,
    null, { timeout: SYNTHESIS_TIMEOUT });
  const found = Number(await page.getAttribute('#requirements-result', 'data-preview'));
  await commit('#preview-number', found);
  assert.equal((await specRows())[String(found)].meets, 'true', `N = ${found} meets overshoot ≤ ${bound} %`);
  if (found > 0) {
    await commit('#preview-number', found - 1);
    const below = (await specRows())[String(found - 1)];
    assert.equal(below.meets, 'false', `N = ${found - 1} overshoots ${below.cells[2]}`);
  }
  await setRequirement('requirement-overshoot', '');
  assert.deepEqual(consoleErrors, [], 'no console errors');
});

test('a link with damaged pins opens without them and says so', async () => {
  await page.evaluate(() => localStorage.removeItem('preview-lab.pins'));
  await page.goto('about:blank'); // a new document: a hash change alone would not reload
  await page.goto(`${url}#pins=not-base64-json`);
  await waitDrawn(0);
  assert.match(await page.textContent('#action-status'), /pinned designs cannot be read.*no designs pinned/);
  assert.deepEqual(await pinNames(), []);
  assert.equal(await page.locator('#error').isVisible(), false);
  assert.deepEqual(consoleErrors, [], 'no console errors');
});
