// End-to-end tests of the plant pole-zero map (www/plant-map.js) in headless Chromium:
// dragging a pole with pointer events rewrites the plant text and re-synthesises (the
// norm and the plots change) and ends in one 'change' of the editor; a complex pair
// keeps its conjugate symmetry; the keyboard moves a root; typing moves the roots;
// double-click adds roots; a pole dropped onto a zero cancels after a confirmation; with
// Alt a real root leaves the axis as a pair and a pair lands as two real roots; the gain
// field and the high-frequency lock hold their gain; a zero dragged onto the boundary
// where the design is ill-posed turns red with the assumption's message while the last
// good plots stay; touch drags work; undo (where the page has #undo) takes a whole drag
// back in one step. Screenshots of a drag in progress and of the ill-posed state go to
// tests/browser/artifacts/.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node --test manip.test.mjs   (scripts/test.sh serves www/)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { SYNTHESIS_TIMEOUT, artifacts, choosePreset as choosePresetOn, drawnCount as drawnCountOf, openPage, waitDrawn as waitDrawnOf } from './chromium.mjs';

let chromium;
let page;
const consoleErrors = [];

before(async () => {
  chromium = await openPage('manip', consoleErrors, { context: { viewport: { width: 1280, height: 900 }, hasTouch: true }, idle: true });
  page = chromium.page;
});

after(async () => {
  await chromium?.close();
});

const drawnCount = () => drawnCountOf(page);

/** Waits until more than `count` views were drawn and nothing is being synthesised. */
const waitDrawn = (count) => waitDrawnOf(page, count, { idle: true });

/** Waits until the page has settled after an edit: synthesised, or an error shown. */
async function waitSettled() {
  await page.waitForFunction(() => document.getElementById('busy').textContent === '', null, { timeout: SYNTHESIS_TIMEOUT });
}

const choosePreset = (value) => choosePresetOn(page, value, { idle: true });

const plantText = () => page.inputValue('#plant-editor');
const text = (selector) => page.locator(selector).textContent();

/** A hash of the step-response canvas' pixels. */
const stepHash = () => page.evaluate(() => {
  const canvas = document.getElementById('step-response');
  const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
  let hash = 0;
  for (let i = 0; i < data.length; i += 4) hash = (hash * 31 + data[i] + 7 * data[i + 1] + 13 * data[i + 2]) >>> 0;
  return hash;
});

/** The share of a canvas' pixels that are not white. */
const inked = (id) => page.evaluate((i) => {
  const canvas = document.getElementById(i);
  const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
  let n = 0;
  for (let k = 0; k < data.length; k += 4) if (data[k] < 245 || data[k + 1] < 245 || data[k + 2] < 245) n += 1;
  return n / (canvas.width * canvas.height);
}, id);

/** The page position of root marker `index` (its upper member for a pair). */
async function rootAt(index) {
  const box = await page.locator(`#plant-root-${index}`).boundingBox();
  return { x: box.x + box.width / 2, y: box.y + box.height / 2 };
}

/** The page position of the plane point (re, im), from the map's own view box. */
function pointOf(re, im) {
  return page.evaluate(([r, i]) => {
    const svg = document.getElementById('plant-pole-zero');
    const { cx, cy, half } = JSON.parse(svg.dataset.view);
    const size = 300;
    const p = new DOMPoint(((r - cx + half) / (2 * half)) * size, ((cy - i + half) / (2 * half)) * size)
      .matrixTransform(svg.getScreenCTM());
    return { x: p.x, y: p.y };
  }, [re, im]);
}

/** Counts the editor's 'input' and 'change' events from now on. */
const countEditorEvents = () => page.evaluate(() => {
  const editor = document.getElementById('plant-editor');
  if (!window.editorEvents) {
    for (const type of ['input', 'change']) editor.addEventListener(type, () => { window.editorEvents[type] += 1; });
  }
  window.editorEvents = { input: 0, change: 0 };
});

/** The index of the first root whose accessible label matches `pattern`. */
const rootIndex = (pattern) => page.$$eval('#plant-pole-zero [role=option]',
  (nodes, source) => nodes.findIndex((n) => new RegExp(source).test(n.getAttribute('aria-label'))), pattern.source);

/** Drags with the mouse from `from` to `to` in `steps` moves, one animation frame apart. */
async function drag(from, to, steps = 12, { release = true } = {}) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= steps; k += 1) {
    await page.mouse.move(from.x + ((to.x - from.x) * k) / steps, from.y + ((to.y - from.y) * k) / steps);
    await page.evaluate(() => new Promise(requestAnimationFrame));
  }
  if (release) await page.mouse.up();
}

test('dragging a pole rewrites the plant text, re-synthesises, and is one edit', async () => {
  // The chapter 8 plant 101/(s(s² + 2s + 101)): drag its integrator to about s = −2.
  await choosePreset('ch8_we1000');
  assert.equal(await plantText(), '101/(s*(s^2 + 2*s + 101))');
  const before = { norm: await text('#closed-loop-norm'), steps: await stepHash() };
  const integrator = await rootIndex(/^pole at 0, \|s\| = 0$/);
  assert.ok(integrator >= 0, 'the integrator is labelled');
  await countEditorEvents();
  const count = await drawnCount();
  await drag(await rootAt(integrator), await pointOf(-2, 3));
  await waitDrawn(count);
  const after = await plantText();
  // The pole stays real (a real root stays on the real axis), and the DC gain of the
  // rest, 1, is held: k = 101·a for the pole at −a.
  const match = /^([\d.]+)\/\((?:\(s \+ ([\d.]+)\) \(s\^2 \+ 2 s \+ 101\)|\(s\^2 \+ 2 s \+ 101\) \(s \+ ([\d.]+)\))\)$/.exec(after);
  assert.ok(match, `the plant text follows the pole: ${after}`);
  const [k, a] = [Number(match[1]), Number(match[2] ?? match[3])];
  assert.ok(a > 1.5 && a < 2.5, `moved to about −2: ${after}`);
  assert.ok(Math.abs(k / (101 * a) - 1) < 1e-12, `DC gain held: ${after}`);
  const events = await page.evaluate(() => window.editorEvents);
  assert.equal(events.change, 1, `one committed edit per drag: ${JSON.stringify(events)}`);
  assert.ok(events.input >= 2, `live updates while dragging: ${JSON.stringify(events)}`);
  assert.notEqual(await text('#closed-loop-norm'), before.norm, 'the norm changed');
  assert.notEqual(await stepHash(), before.steps, 'the step responses were redrawn');
  assert.equal(await page.locator('#error').isVisible(), false);
});

test('a complex pair moves as a pair, and a drag in progress is screenshot', async () => {
  await choosePreset('toolbox_demo');
  const start = await plantText();
  assert.match(start, /"poles": \[\[1, 10\], \[1, -10\]\]/);
  const pole = await rootAt(0);
  await drag(pole, await pointOf(-2, 6), 10, { release: false });
  await page.locator('#plant-map').screenshot({ path: join(artifacts, 'plant-map-drag.png') });
  await page.screenshot({ path: join(artifacts, 'plant-map-drag-page.png') });
  await page.mouse.up();
  await waitSettled();
  const g = JSON.parse(await plantText());
  assert.equal(g.poles.length, 2);
  const [[re1, im1], [re2, im2]] = g.poles;
  assert.equal(re1, re2, 'the pair shares its real part');
  assert.equal(im1, -im2, 'and mirrors its imaginary part');
  assert.ok(re1 < -1 && im1 > 4 && im1 < 8, `moved to about −2 ± 6j: ${JSON.stringify(g)}`);
  assert.equal(await page.getAttribute('#plant-root-0', 'aria-label'),
    `pole at ${String(Number(re1.toPrecision(3))).replace('-', '−')} ± ${Number(im1.toPrecision(3))}j, |s| = ${Number(Math.hypot(re1, im1).toPrecision(3))}`);
});

test('the keyboard moves the selected root: ArrowRight three times', async () => {
  await choosePreset('siso_h2');
  await countEditorEvents();
  await page.focus('#plant-pole-zero');
  for (let k = 0; k < 3; k += 1) await page.keyboard.press('ArrowRight');
  // Steps of 0.01 in this view: the pole 0.5 → 0.53, and the DC gain −0.1 is held.
  assert.equal(await plantText(), '0.94 (z - 1.05)/(z - 0.53)');
  assert.equal((await page.evaluate(() => window.editorEvents)).change, 3, 'one edit per key press');
  assert.match(await page.locator('#plant-map p[aria-live]').textContent(), /^pole at 0\.53, \|z\| = 0\.53$/);
  // Tab selects the next root (the zero), Shift+ArrowLeft moves it by a fine step.
  await page.keyboard.press('Tab');
  await page.keyboard.press('Shift+ArrowLeft');
  assert.match(await plantText(), /\(z - 1\.049\)\/\(z - 0\.53\)$/);
  await waitSettled();
  // Enter adds a pole at the origin (of the z-plane), Delete removes the selected root.
  const roots = () => page.$$eval('#plant-pole-zero [role=option]', (nodes) => nodes.map((n) => n.getAttribute('aria-label')));
  const before = await roots();
  await page.keyboard.press('Enter');
  await waitSettled();
  const added = await roots();
  assert.equal(added.length, before.length + 1, `Enter adds a root: ${added}`);
  assert.ok(added.some((label) => /^pole at 0(\.0+)?,/.test(label)), `a pole at 0: ${added}`);
  assert.match(await plantText(), /\(z - 1\.049\)\/\(\(z - 0\.53\) z\)$/, 'G gains the pole at z = 0');
  await page.keyboard.press('Delete');
  await waitSettled();
  assert.deepEqual(await roots(), before, 'Delete removes the root Enter added (it is the selected one)');
  assert.match(await plantText(), /\(z - 1\.049\)\/\(z - 0\.53\)$/);
});

test('typing in the editor moves the roots', async () => {
  await choosePreset('siso_h2');
  const count = await drawnCount();
  await page.fill('#plant-editor', '(z - 0.2)/((z - 0.5)(z - 0.7))');
  await waitDrawn(count);
  const labels = await page.$$eval('#plant-pole-zero [role=option]', (nodes) => nodes.map((n) => n.getAttribute('aria-label')));
  assert.deepEqual(labels.sort(), ['pole at 0.5, |z| = 0.5', 'pole at 0.7, |z| = 0.7', 'zero at 0.2, |z| = 0.2'].sort());
});

/** The accessible labels of the map's roots, sorted. */
const labels = () => page.$$eval('#plant-pole-zero [role=option]', (nodes) => nodes.map((n) => n.getAttribute('aria-label')).sort());

/** Types `text` into the plant editor and waits for its design to be drawn. */
async function typePlant(text) {
  const count = await drawnCount();
  await page.fill('#plant-editor', text);
  await waitDrawn(count);
}

/** Runs `act` with `key` held down. */
async function holding(key, act) {
  await page.keyboard.down(key);
  try {
    await act();
  } finally {
    await page.keyboard.up(key);
  }
}

/**
 * The roots of the map from their labels, `{ kind, re, im }` (im ≥ 0: a pair's upper
 * member), in the order of the labels.
 */
async function roots() {
  return (await labels()).map((text) => {
    const [, kind, re, im] = /^(pole|zero) at ([−\d.e+-]+)(?: ± ([\d.e+-]+)j)?,/.exec(text);
    return { kind, re: Number(re.replace('−', '-')), im: Number(im ?? 0) };
  });
}

/** Whether `found` has a root of `kind` within `tol` of re + j·im. */
const hasRoot = (found, kind, re, im, tol = 0.01) => found.some((r) => r.kind === kind
  && Math.abs(r.re - re) <= tol && Math.abs(r.im - im) <= tol);

test('double-click adds a real pole, with Shift a real zero, with Alt a pair', async () => {
  await choosePreset('siso_h2');
  const dblclick = async (re, im, key = null) => {
    const count = await drawnCount();
    const at = await pointOf(re, im);
    if (key) await holding(key, () => page.mouse.dblclick(at.x, at.y));
    else await page.mouse.dblclick(at.x, at.y);
    await waitDrawn(count);
    return roots();
  };
  let found = await dblclick(-0.5, 0.5);
  assert.equal(found.length, 3, JSON.stringify(found));
  assert.ok(hasRoot(found, 'pole', -0.5, 0), `a real pole where the real part was clicked: ${JSON.stringify(found)}`);
  assert.match(await plantText(), /\/\(\(z - 0\.5\) \(z \+ 0\.[45]\d*\)\)$/);
  found = await dblclick(-0.2, 0.3, 'Shift');
  assert.ok(found.length === 4 && hasRoot(found, 'zero', -0.2, 0), JSON.stringify(found));
  found = await dblclick(0.3, 0.4, 'Alt');
  assert.ok(found.length === 5 && hasRoot(found, 'pole', 0.3, 0.4), JSON.stringify(found));
  assert.match(await plantText(), /\(z\^2 - 0\.[56]\d* z \+ 0\.2\d*\)/);
});

/** Presses the mouse on `from`, moves to each point of `path` (one frame apart), releases. */
async function dragAlong(from, path) {
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (const p of path) {
    await page.mouse.move(p.x, p.y, { steps: 4 });
    await page.evaluate(() => new Promise(requestAnimationFrame));
  }
  await page.mouse.up();
}

test('a pole dropped onto a zero cancels after a confirmation', async () => {
  await choosePreset('siso_h2');
  await typePlant('(z - 0.3)/((z - 0.5)(z - 0.8))');
  // Declined: the pole stays where it was dropped.
  const asked = [];
  page.once('dialog', (d) => { asked.push(d.message()); d.dismiss(); });
  let count = await drawnCount();
  await drag(await rootAt(await rootIndex(/^pole at 0\.5,/)), await pointOf(0.3, 0));
  await waitDrawn(count);
  assert.match(asked[0] ?? '', /^Cancel the pole at 0\.\d+, \|z\| = 0\.\d+ with the zero at 0\.3, \|z\| = 0\.3\?$/);
  assert.match(await plantText(), /^[\d.]+ \(z - 0\.3\)\/\(\(z - 0\.[38]\d*\) \(z - 0\.[38]\d*\)\)$/, 'declined: both roots kept');
  // Accepted: both go, and the DC gain 7 is held: 1.4/(1 − 0.8).
  page.once('dialog', (d) => d.accept());
  const pole = await rootAt(await rootIndex(/^pole at 0\.[23]\d*,/));
  count = await drawnCount();
  await dragAlong(pole, [await pointOf(0.45, 0), await pointOf(0.3, 0)]);
  await waitDrawn(count);
  assert.equal(await plantText(), '1.4/(z - 0.8)');
  assert.deepEqual(await labels(), ['pole at 0.8, |z| = 0.8']);
});

test('with Alt a real pole leaves the axis as a pair with its neighbour, and lands as two real poles', async () => {
  await choosePreset('siso_h2');
  await typePlant('(z - 0.3)/((z - 0.5)(z - 0.8))');
  let count = await drawnCount();
  const real = await rootAt(await rootIndex(/^pole at 0\.8,/));
  await holding('Alt', async () => drag(real, await pointOf(0.7, 0.3)));
  await waitDrawn(count);
  let found = await roots();
  assert.ok(found.length === 2 && hasRoot(found, 'pole', 0.7, 0.3) && hasRoot(found, 'zero', 0.3, 0), JSON.stringify(found));
  assert.match(await plantText(), /\/\(z\^2 - 1\.[34]\d* z \+ 0\.5\d*\)$/);
  // With Alt the pair splits into a double pole where it lands on the axis.
  count = await drawnCount();
  const pair = await rootAt(await rootIndex(/±/));
  await holding('Alt', async () => drag(pair, await pointOf(0.6, 0)));
  await waitDrawn(count);
  found = await roots();
  assert.equal(found.length, 3, JSON.stringify(found));
  // The pair splits where it reaches the axis; the dragged root goes on to 0.6.
  const poles = found.filter((r) => r.kind === 'pole' && r.im === 0).map((r) => r.re).sort();
  assert.ok(poles.length === 2 && Math.abs(poles[0] - 0.6) < 0.01 && poles[1] < 0.7, JSON.stringify(found));
  assert.match(await plantText(), /\/\(\(z - 0\.6\d*\) \(z - 0\.6\d*\)\)$|\/\(z - 0\.6\d*\)\^2$/);
});

test('the gain field sets the held gain, and the high-frequency lock holds G(−1)', async () => {
  await choosePreset('siso_h2');
  const field = page.locator('#plant-map .plant-map-gain');
  assert.equal(Number(await field.inputValue()), -0.1, 'G(1) of (z − 1.05)/(z − 0.5)');
  let count = await drawnCount();
  await field.fill('-0.2');
  await field.press('Enter');
  await field.blur();
  await waitDrawn(count);
  assert.equal(await plantText(), '2 (z - 1.05)/(z - 0.5)');
  await page.selectOption('#plant-map select[aria-label^="Gain held"]', 'high');
  const held = Number(await field.inputValue());
  assert.ok(Math.abs(held - (2 * -2.05) / -1.5) < 1e-11, `G(−1) = ${held}`);
  count = await drawnCount();
  await page.focus('#plant-pole-zero');
  await page.keyboard.press('ArrowRight');
  await waitDrawn(count);
  const match = /^([\d.]+) \(z - 1\.05\)\/\(z - 0\.51\)$/.exec(await plantText());
  assert.ok(match, await plantText());
  assert.ok(Math.abs((Number(match[1]) * -2.05) / -1.51 - held) < 1e-11, `G(−1) held: ${match[1]}`);
});

test('a zero dragged onto the stability boundary turns red with the assumption, and the plots stay', async () => {
  // The chapter 8 design with the integral weight 100/(1 − z) and a plant without its
  // own integrator: a zero of G at s = 0 (z = 1 after Tustin) cancels the weight's mode.
  await choosePreset('ch8_we_integral');
  let count = await drawnCount();
  await page.fill('#plant-editor', '101/((s + 1)(s^2 + 2*s + 101))');
  await waitDrawn(count);
  await page.focus('#plant-pole-zero');
  count = await drawnCount();
  await page.keyboard.press('Shift+Enter'); // adds a zero
  await waitDrawn(count);
  const zero = await page.$$eval('#plant-pole-zero [role=option]', (nodes) => nodes.findIndex((n) => /^zero/.test(n.getAttribute('aria-label'))));
  assert.ok(zero >= 0, 'a zero was added');
  await drag(await rootAt(zero), await pointOf(0.02, 0));
  await page.waitForFunction(() => !document.querySelector('.plant-map-error').hidden, null, { timeout: SYNTHESIS_TIMEOUT });
  await waitSettled();
  const kept = await stepHash();
  const message = await text('.plant-map-error');
  assert.match(message, /assumption \(A1\)/, message);
  assert.match(await plantText(), /s/);
  assert.match(await page.locator(`#plant-root-${zero}`).getAttribute('class'), /^zero selected ill-posed/);
  assert.equal(await page.locator('#error').isVisible(), true, 'the page shows the message too');
  assert.equal(await page.evaluate(() => document.querySelector('.results').classList.contains('stale')), true);
  assert.ok(await inked('step-response') > 0.01, 'the last good step responses stay drawn');
  await page.waitForTimeout(300);
  assert.equal(await stepHash(), kept, 'and are not redrawn for the ill-posed position');
  await page.locator('#plant-map').screenshot({ path: join(artifacts, 'plant-map-ill-posed.png') });
  await page.screenshot({ path: join(artifacts, 'plant-map-ill-posed-page.png') });
  // Dragging it back off the boundary heals the design.
  count = await drawnCount();
  await drag(await rootAt(zero), await pointOf(-3, 0));
  await waitDrawn(count);
  assert.equal(await page.locator('.plant-map-error').isHidden(), true);
});

test('a G with several inputs offers its channels, and the map shows the one picked', async () => {
  // Uncertain preview: G = [1 0.5]/(z − 0.9) from [d₁, u₁] to y, shown (state space) but not dragged.
  await choosePreset('uncertain-preview');
  const picker = page.getByLabel('Channel of G shown');
  assert.equal(await picker.isVisible(), true, 'the channel picker shows for a G with two inputs');
  const options = await picker.locator('option').allTextContents();
  assert.deepEqual(options, ['d1 → output 1', 'u1 → output 1']);
  assert.equal(await picker.inputValue(), '0,1', 'the first control is shown first');
  await page.getByLabel('Gain held while roots move').selectOption('dc');
  const gain = () => page.inputValue('.plant-map-gain');
  assert.equal(Number(await gain()), 5, 'u₁ → y: 0.5/(1 − 0.9)');
  await picker.selectOption('0,0');
  await page.waitForFunction(() => document.querySelector('.plant-map-gain').value === '10');
  assert.equal(Number(await gain()), 10, 'd₁ → y: 1/(1 − 0.9)');
  await choosePreset('siso_h2');
  assert.equal(await picker.isVisible(), false, 'a SISO G has no channels to pick');
});

test('without a control weight, the zero of a biproper G moved onto the unit circle breaks (A3)', async () => {
  // G = (z − 1.05)/(z − 0.5) has D = 1, so with Wu = 0 the path u → z is We·G alone and a
  // zero of G on the unit circle is an invariant zero of (A, B2, C1, D12) there.
  await choosePreset('siso_h2');
  let count = await drawnCount();
  await page.fill('#wu-editor', '0');
  await page.dispatchEvent('#wu-editor', 'input');
  await waitDrawn(count);
  await page.focus('#plant-pole-zero');
  await page.keyboard.press('Tab'); // the zero at 1.05
  for (let k = 0; k < 5; k += 1) await page.keyboard.press('ArrowLeft');
  assert.match(await plantText(), /\(z - 1\)\/\(z - 0\.5\)$/);
  await page.waitForFunction(() => !document.querySelector('.plant-map-error').hidden, null, { timeout: SYNTHESIS_TIMEOUT });
  const message = await text('.plant-map-error');
  assert.match(message, /assumption \(A3\)/, message);
  assert.match(message, /zero on the unit circle/, message);
  count = await drawnCount();
  await page.keyboard.press('ArrowLeft');
  await waitDrawn(count);
  assert.equal(await page.locator('.plant-map-error').isHidden(), true, 'off the circle it is well posed again');
});

test('touch drags move a root too', async () => {
  await choosePreset('siso_h2');
  const from = await rootAt(0);
  const to = await pointOf(0.3, 0);
  const cdp = await page.context().newCDPSession(page);
  const touch = (type, p) => cdp.send('Input.dispatchTouchEvent', {
    type, touchPoints: type === 'touchEnd' ? [] : [{ x: p.x, y: p.y, id: 1 }],
  });
  const count = await drawnCount();
  await touch('touchStart', from);
  for (let k = 1; k <= 8; k += 1) {
    await touch('touchMove', { x: from.x + ((to.x - from.x) * k) / 8, y: from.y });
    await page.evaluate(() => new Promise(requestAnimationFrame));
  }
  await touch('touchEnd', to);
  await waitDrawn(count);
  assert.match(await plantText(), /\(z - 1\.05\)\/\(z - 0\.[234]\d*\)$/);
  assert.deepEqual(consoleErrors, [], 'no console errors');
});

test('undo takes a whole drag back in one step', async (t) => {
  if (!(await page.$('#undo'))) {
    t.skip('this page has no #undo button (the edit history, www/history.js, is not part of it)');
    return;
  }
  await choosePreset('ch8_we1000');
  const start = await plantText();
  const count = await drawnCount();
  await drag(await rootAt(await rootIndex(/^pole at 0, /)), await pointOf(-2, 0), 16);
  await waitDrawn(count);
  assert.notEqual(await plantText(), start);
  await page.click('#undo');
  await page.waitForFunction((s) => document.getElementById('plant-editor').value === s, start, { timeout: SYNTHESIS_TIMEOUT });
  assert.deepEqual(await labels(), ['pole at −1 ± 10j, |s| = 10', 'pole at 0, |s| = 0'].sort());
});
