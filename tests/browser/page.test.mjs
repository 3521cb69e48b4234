// End-to-end test of the page in headless Debian Chromium, driven by playwright-core.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node --test     (scripts/test.sh serves www/)
//
// Loads the served page and works it as a user would: every preset draws all its
// canvases; moving #preview-length changes #gamma-imp and the plots; bad plant text shows
// #error (and a message beside the plant) while the last good plots stay; the design
// survives a reload through the URL and through local storage; export and import of the
// design JSON and export of the controller JSON and as C code (a zip); the closed-loop simulation plays; the
// bicycle preset animates its recorded run; H2 designs up to N = 1000 and H∞ optimal
// ones up to N = 300 are drawn, and a drag ends drawn at its last N; no console errors.
// Timing is measured by scripts/bench-page.sh, not here. Screenshots go to
// tests/browser/artifacts/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { crc32 } from 'node:zlib';
import { SYNTHESIS_TIMEOUT, artifacts, choosePreset as choosePresetOn, drawnCount as drawnCountOf, openPage, waitDrawn as waitDrawnOf, watchErrors } from './chromium.mjs';

const url = process.env.PREVIEW_URL;
const CANVASES = ['pole-zero', 'step-response', 'bode', 'gauge'];

let chromium;
let browser;
let page;
const consoleErrors = [];
const watch = (p) => watchErrors(p, consoleErrors);

before(async () => {
  chromium = await openPage('page', consoleErrors, { context: { acceptDownloads: true } });
  ({ browser, page } = chromium);
});

after(async () => {
  await chromium?.close();
});

const drawnCount = () => drawnCountOf(page);

/** Waits until more than `count` views were drawn, the last one satisfying `predicate`. */
const waitDrawn = (count, predicate = '') => waitDrawnOf(page, count, { predicate });

/** Sets an input's value as a user moving or typing would: the value, then one input event. */
async function setValue(selector, value) {
  await page.evaluate(([s, v]) => {
    const node = document.querySelector(s);
    node.value = String(v);
    node.dispatchEvent(new Event('input', { bubbles: true }));
  }, [selector, value]);
}

/** Sets #preview-length to `n` and waits until the view for it is drawn. */
async function setPreview(n) {
  const count = await drawnCount();
  await setValue('#preview-length', n);
  await waitDrawn(count, `d.preview === '${n}'`);
}

/** A census of each canvas: backing-store and CSS size, non-white pixels, a hash. */
function canvasStats(ids = CANVASES) {
  return page.evaluate((list) => Object.fromEntries(list.map((id) => {
    const canvas = document.getElementById(id);
    const { width, height } = canvas;
    const data = canvas.getContext('2d').getImageData(0, 0, width, height).data;
    let inked = 0;
    let hash = 0;
    for (let i = 0; i < data.length; i += 4) {
      const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
      if (r < 245 || g < 245 || b < 245) inked += 1;
      hash = (hash * 31 + r + 7 * g + 13 * b) >>> 0;
    }
    return [id, { width, height, cssWidth: canvas.clientWidth, cssHeight: canvas.clientHeight, inked, hash }];
  })), ids);
}

function assertDrawn(stats, what) {
  for (const [id, s] of Object.entries(stats)) {
    assert.ok(s.width > 0 && s.height > 0, `${what}: #${id} has a size`);
    assert.equal(s.width, Math.round(s.cssWidth * 2), `${what}: #${id} backing store is CSS width × devicePixelRatio`);
    assert.ok(s.inked > 0.01 * s.width * s.height, `${what}: #${id} is drawn (${s.inked} inked pixels)`);
  }
}

const errorShown = () => page.locator('#error').isVisible();

/** A full-page screenshot from the top (the sticky controls column sits where it was scrolled to). */
async function shot(name) {
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(artifacts, name), fullPage: true });
}
const text = (selector) => page.locator(selector).textContent();

/** The presets of #preset (the value, the label, whether it is disabled). */
const presetOptions = () => page.$$eval('#preset option', (options) => options
  .filter((o) => o.value !== '')
  .map((o) => ({ value: o.value, label: o.textContent, disabled: o.disabled })));

async function choosePreset(value) {
  await choosePresetOn(page, value);
  assert.equal(await errorShown(), false, `preset ${value}: ${await text('#error')}`);
}

test('every preset draws all its canvases (screenshot each)', async () => {
  const options = await presetOptions();
  const enabled = options.filter((o) => !o.disabled);
  assert.ok(enabled.length >= 3, `at least the SISO, chapter 8 and toolbox presets: ${JSON.stringify(options)}`);
  // Every preset of www/presets/index.json is listed and can be chosen.
  assert.deepEqual(options.filter((o) => o.disabled), [], 'no disabled presets');
  for (const value of ['rig-force', 'rig-preprocessor', 'bicycle-chicane']) {
    assert.ok(enabled.some((o) => o.value === value), `the ${value} preset is listed: ${JSON.stringify(options)}`);
  }
  for (const { value } of enabled) {
    await choosePreset(value);
    assertDrawn(await canvasStats(), value);
    assert.match(await text('#gamma-imp'), /^(\d+\.\d %|–)$/);
    // Robust tracking shows its margin 1/γ at N and at the step chart's other N.
    const margin = value === 'robust-tracking';
    assert.equal(await page.isVisible('#margin-row'), margin, `${value}: the margin row`);
    if (margin) {
      const shown = await text('#robustness-margin');
      assert.match(shown, /^0\.\d+N = 0: 0\.\d+ · N = \d+: 0\.\d+$/, shown);
      const gamma = Number(await text('#closed-loop-norm'));
      assert.ok(Math.abs(Number(shown.split('N')[0]) * gamma - 1) < 1e-3, `1/γ with γ = ${gamma}: ${shown}`);
    }
    await shot(`preset-${value}.png`);
  }
  // What a 1280×800 screen shows without scrolling.
  await page.screenshot({ path: join(artifacts, 'viewport-1280x800.png') });
});

test('moving #preview-length changes #gamma-imp and the plots', async () => {
  const options = await presetOptions();
  const ch8 = options.find((o) => !o.disabled && /ch\. ?8|chapter 8/i.test(o.label)) ?? options[0];
  await choosePreset(ch8.value);
  await setValue('#norm', 'h2');
  await setPreview(0);
  const none = { imp: await text('#gamma-imp'), stats: await canvasStats() };
  await setPreview(50);
  const some = { imp: await text('#gamma-imp'), stats: await canvasStats() };
  assert.match(some.imp, /^\d+\.\d %$/);
  assert.notEqual(some.imp, none.imp, 'γ%,imp moved with N');
  assert.equal(await page.inputValue('#preview-number'), '50', 'the number box follows the slider');
  for (const id of ['step-response', 'gauge', 'pole-zero']) {
    assert.notEqual(some.stats[id].hash, none.stats[id].hash, `#${id} redrawn for N = 50`);
  }
  assertDrawn(some.stats, 'N = 50');
});

test('bad plant text shows #error beside the plant while the last good plots stay', async () => {
  await choosePreset((await presetOptions()).find((o) => !o.disabled).value);
  const goodText = await page.inputValue('#plant-editor');
  const good = await canvasStats();
  let count = await drawnCount();
  await page.fill('#plant-editor', `${goodText.replace(/\)[^)]*$/, '')}+(`);
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  const message = await text('#error');
  assert.ok(message.length > 10, `a readable message: ${message}`);
  assert.equal(await page.getAttribute('#plant-editor', 'aria-invalid'), 'true');
  assert.equal(await text('#plant-editor-error'), message, 'the message is shown beside the plant too');
  assert.equal(await drawnCount(), count, 'nothing was drawn for the bad text');
  const kept = await canvasStats();
  for (const id of CANVASES) assert.equal(kept[id].hash, good[id].hash, `#${id} still shows the last good plot`);
  await shot('bad-plant.png');

  // A zpk form that is not JSON is caught by the page itself, beside the plant as well.
  await page.selectOption('#plant-format', 'zpk');
  await page.fill('#plant-editor', '{"zeros": [');
  await page.waitForFunction(() => /setup\.G\.zpk/.test(document.getElementById('error').textContent));
  assert.equal(await page.getAttribute('#plant-editor', 'aria-invalid'), 'true');
  await page.selectOption('#plant-format', 'tf');
  assert.equal(await page.inputValue('#plant-editor'), `${goodText.replace(/\)[^)]*$/, '')}+(`, 'the tf draft is kept');

  // A weight the theory rules out (Wr must be outer: stable, minimum phase): named beside Wr.
  await page.fill('#plant-editor', goodText);
  await waitDrawn(count);
  const wr = await page.inputValue('#wr-editor');
  count = await drawnCount();
  await page.fill('#wr-editor', '(z-2)/z');
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.equal(await page.getAttribute('#wr-editor', 'aria-invalid'), 'true', await text('#error'));
  assert.match(await text('#wr-editor-error'), /Wr/);
  await page.fill('#wr-editor', wr);
  await waitDrawn(count);
  assert.equal(await errorShown(), false);
  assert.equal(await page.getAttribute('#plant-editor', 'aria-invalid'), null);
  assert.equal(await page.locator('.field-error').count(), 0);
  const again = await canvasStats();
  for (const id of CANVASES) assert.equal(again[id].hash, good[id].hash, `#${id} redrawn as before`);
});

test('the γ slider: marks for γ_low and γ_opt, a level above γ_opt, an error below it', async () => {
  const options = (await presetOptions()).filter((o) => !o.disabled);
  const siso = options.find((o) => /SISO.*H∞|SISO.*Hinf/i.test(o.label)) ?? options[0];
  await choosePreset(siso.value);
  let count = await drawnCount();
  await setValue('#norm', 'hinf');
  await waitDrawn(count, "d.norm === 'hinf'");
  assert.equal(await page.isVisible('#mark-gamma-opt'), true, 'γ_opt marked');
  assert.equal(await page.isVisible('#mark-gamma-low'), true, 'γ_low marked');
  const gammaOpt = Number((await text('#gamma-opt')).replace(/,/g, ''));
  assert.ok(gammaOpt > 0, `γ_opt shown: ${await text('#gamma-opt')}`);
  const at = (mark) => page.$eval(mark, (m) => Number(m.style.getPropertyValue('--at')));
  assert.ok(await at('#mark-gamma-low') <= await at('#mark-gamma-opt'), 'γ_low sits left of γ_opt');
  const good = await canvasStats();

  // Twice γ_opt: a suboptimal controller at that level.
  // The track is logarithmic from γ_low/10^0.15 to γ_opt·10^1.3 (www/design.js GammaScale).
  const gammaLow = Number((await text('#gamma-low')).replace(/,/g, ''));
  const span = Math.log10(gammaOpt / gammaLow) + 1.45;
  const position = Math.round(1000 * (await at('#mark-gamma-opt') + Math.log10(2) / span));
  count = await drawnCount();
  await setValue('#gamma', position);
  await waitDrawn(count);
  assert.equal(await page.isChecked('#gamma-optimal'), false, 'moving γ leaves the optimum');
  const level = Number((await text('#closed-loop-norm')).replace(/,/g, ''));
  assert.ok(level > 1.5 * gammaOpt && level < 2.5 * gammaOpt, `the level achieved is about 2·γ_opt: ${level} vs ${gammaOpt}`);

  // Below γ_opt: no controller; the message sits beside #gamma and the plots stay.
  const before = await canvasStats();
  count = await drawnCount();
  await setValue('#gamma', 0);
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.equal(await page.getAttribute('#gamma', 'aria-invalid'), 'true');
  assert.ok((await text('#gamma-error')).length > 10, 'a message beside the γ slider');
  assert.equal(await drawnCount(), count);
  const kept = await canvasStats();
  for (const id of CANVASES) assert.equal(kept[id].hash, before[id].hash, `#${id} kept`);

  // Back to the optimum.
  count = await drawnCount();
  await page.check('#gamma-optimal');
  await waitDrawn(count);
  assert.equal(await errorShown(), false);
  const again = await canvasStats();
  for (const id of CANVASES) assert.equal(again[id].hash, good[id].hash, `#${id} as at the optimum before`);
  count = await drawnCount();
  await setValue('#norm', 'h2');
  await waitDrawn(count, "d.norm === 'h2'");
  assert.equal(await page.isVisible('#mark-gamma-opt'), false, 'no γ marks for H2');
  assert.equal(await page.isDisabled('#gamma'), true);
});

/** The design the URL's hash carries, decoded in the page. */
const hashDesign = () => page.evaluate(() => {
  const code = new URLSearchParams(location.hash.slice(1)).get('design');
  if (!code) return null;
  const bytes = Uint8Array.from(atob(code.replace(/-/g, '+').replace(/_/g, '/')), (c) => c.charCodeAt(0));
  return JSON.parse(new TextDecoder().decode(bytes));
});

test('the design survives a reload, through the link and through local storage', async () => {
  const enabled = (await presetOptions()).filter((o) => !o.disabled);
  await choosePreset(enabled[0].value);
  await page.fill('#wu-editor', '2');
  await setValue('#information', 'output');
  await setPreview(17);
  await page.waitForFunction(() => location.hash.length > 10 && location.hash.includes('design='));
  await page.waitForFunction(() => {
    const code = new URLSearchParams(location.hash.slice(1)).get('design');
    const bytes = Uint8Array.from(atob(code.replace(/-/g, '+').replace(/_/g, '/')), (c) => c.charCodeAt(0));
    return JSON.parse(new TextDecoder().decode(bytes)).design.preview === 17;
  });
  const saved = await hashDesign();
  assert.equal(saved.design.setup.Wu, 2);
  assert.equal(saved.design.information, 'output');
  assert.equal(saved.preset, enabled[0].value);
  const link = page.url();

  const restored = async (p, how) => {
    assert.equal(await p.inputValue('#preview-number'), '17', `${how}: N`);
    assert.equal(await p.inputValue('#wu-editor'), '2', `${how}: Wu`);
    assert.equal(await p.inputValue('#information'), 'output', `${how}: information`);
    assert.equal(await p.inputValue('#preset'), enabled[0].value, `${how}: preset`);
    assert.equal(await p.$eval('#preset-description', (n) => n.classList.contains('edited')), true, `${how}: marked edited`);
  };

  await page.reload();
  await waitDrawn(0);
  await restored(page, 'reload');

  // The link alone, in a browser whose storage holds another design.
  await page.evaluate(() => localStorage.setItem('preview-lab.design', JSON.stringify({ preset: null, design: {} })));
  const other = await browser.newPage();
  watch(other);
  await other.goto(link);
  await waitDrawnOf(other, 0);
  await restored(other, 'link');
  // Storage alone: the link's design was stored on load; open the page without a hash.
  await other.waitForFunction(() => JSON.parse(localStorage.getItem('preview-lab.design')).design.preview === 17);
  await other.goto(url);
  await waitDrawnOf(other, 0);
  await restored(other, 'storage');
  // A damaged link pasted into the address bar (only the hash changes, so the page itself
  // reloads): said so, and the stored design opens instead.
  const reloaded = other.waitForEvent('load');
  await other.evaluate(() => { location.hash = 'design=not$base64'; });
  await reloaded;
  await waitDrawnOf(other, 0);
  assert.match(await other.locator('#action-status').textContent(), /damaged.*opened the stored design instead/);
  await restored(other, 'storage after a damaged link');
  await other.close();
});

/** The entries of a zip of stored (uncompressed) files, `{ name: text }`, each checked. */
function unzipStored(archive) {
  const entries = {};
  let at = 0;
  while (archive.readUInt32LE(at) === 0x04034b50) {
    const [method, crc, size, stored] = [archive.readUInt16LE(at + 8), archive.readUInt32LE(at + 14),
      archive.readUInt32LE(at + 18), archive.readUInt32LE(at + 22)];
    const [nameLength, extra] = [archive.readUInt16LE(at + 26), archive.readUInt16LE(at + 28)];
    const name = archive.toString('utf8', at + 30, at + 30 + nameLength);
    const data = archive.subarray(at + 30 + nameLength + extra, at + 30 + nameLength + extra + size);
    assert.equal(method, 0, `${name}: stored`);
    assert.equal(stored, size, `${name}: stored size`);
    assert.equal(crc32(data), crc, `${name}: CRC-32`);
    entries[name] = data.toString('utf8');
    at += 30 + nameLength + extra + size;
  }
  assert.equal(archive.readUInt32LE(at), 0x02014b50, 'the central directory follows the entries');
  return entries;
}

test('export and import the design JSON, export the controller JSON', async () => {
  const enabled = (await presetOptions()).filter((o) => !o.disabled);
  await choosePreset(enabled[0].value);
  await setPreview(12);
  const [designFile] = await Promise.all([page.waitForEvent('download'), page.click('#export-design')]);
  const exported = JSON.parse(readFileSync(await designFile.path(), 'utf8'));
  assert.equal(exported.preview, 12);
  assert.ok(exported.Ts > 0, 'the CLI schema has Ts');

  const [controllerFile] = await Promise.all([page.waitForEvent('download'), page.click('#export-controller')]);
  const controller = JSON.parse(readFileSync(await controllerFile.path(), 'utf8'));
  assert.equal(typeof controller, 'object');
  assert.ok(Object.keys(controller).length > 0, 'a controller object');

  // The controller as code: a stored zip of the files `preview export` writes, read
  // back entry by entry (names, sizes and CRC-32 checked against Node's zlib).
  const name = enabled[0].value.replace(/[^A-Za-z0-9_]/g, '_');
  const expected = {
    C: { [`${name}.h`]: `void ${name}_step(`, [`${name}.c`]: `static const ${name}_real`, [`${name}_vectors.txt`]: '#' },
    Python: { [`${name}.py`]: 'class Controller', [`${name}_vectors.txt`]: '#' },
    'MATLAB/Octave': { [`${name}.m`]: `function varargout = ${name}(`, [`${name}_vectors.txt`]: '#' },
  };
  for (const [label, files] of Object.entries(expected)) {
    await page.selectOption('#export-format', { label });
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-controller')]);
    const entries = unzipStored(readFileSync(await download.path()));
    assert.deepEqual(Object.keys(entries).sort(), Object.keys(files).sort(), `${label}: the files`);
    for (const [file, part] of Object.entries(files)) {
      assert.ok(entries[file].includes(part), `${label}: ${file} has ${part}`);
    }
    const vectors = entries[`${name}_vectors.txt`].split('\n').filter((l) => l && !l.startsWith('#'));
    assert.equal(vectors.length, 2000, `${label}: 2000 samples of test vectors`);
  }
  await page.selectOption('#export-format', { label: 'JSON' });

  const changed = { ...exported, preview: 21 };
  const file = join(artifacts, 'imported-design.json');
  writeFileSync(file, JSON.stringify(changed));
  const count = await drawnCount();
  await page.setInputFiles('#import-design', file);
  await waitDrawn(count, "d.preview === '21'");
  assert.equal(await page.inputValue('#preview-number'), '21');
  assert.equal(await errorShown(), false, await text('#error'));
  assert.equal(await page.isVisible('#matrix-form'), false);
  // Opening a file is one undo step: undo goes back to the preset, redo to the file.
  let steps = await drawnCount();
  await page.click('#undo');
  await waitDrawn(steps);
  assert.equal(await page.inputValue('#preset'), enabled[0].value, 'undo: the preset again');
  assert.notEqual(await page.inputValue('#preview-number'), '21', 'undo: not the file\'s N');
  steps = await drawnCount();
  await page.click('#redo');
  await waitDrawn(steps, "d.preview === '21'");
  assert.equal(await page.inputValue('#preset'), '', 'redo: the opened file again');

  // A design in the command line's matrix form ("plant", "weights"): synthesised and
  // drawn, its setup editors off, N still live.
  const matrices = new URL('../data/designs/h2_of_ng4_lr3_n100.json', import.meta.url).pathname;
  let before = await drawnCount();
  await page.setInputFiles('#import-design', matrices);
  await waitDrawn(before, "d.preview === '100'");
  assert.equal(await errorShown(), false, await text('#error'));
  assert.equal(await page.isVisible('#matrix-form'), true, 'the matrix form is explained');
  assert.equal(await page.inputValue('#preset'), '', 'an imported design is not a preset');
  assert.equal(await page.isDisabled('#plant-editor'), true);
  assertDrawn(await canvasStats(), 'matrix-form design');
  before = await drawnCount();
  await setValue('#preview-length', 40);
  await waitDrawn(before, "d.preview === '40'");
  assert.equal(await errorShown(), false, await text('#error'));
  await shot('matrix-form.png');
});

test('the closed loop plays in real time (1 kHz at Ts = 1 ms) over the preset reference', async (t) => {
  const options = (await presetOptions()).filter((o) => !o.disabled);
  const ch8 = options.find((o) => /ch\. ?8|chapter 8/i.test(o.label)) ?? options[0];
  await choosePreset(ch8.value);
  assert.equal(await text('#sim-rate'), '1 kHz', 'real time at Ts = 1 ms');
  await page.click('#sim-play');
  assert.equal(await page.getAttribute('#sim-play', 'aria-pressed'), 'true');
  const simTime = async () => Number(await text('#sim-time'));
  await page.waitForFunction(() => Number(document.getElementById('sim-time').textContent) > 0.1,
    null, { timeout: 30_000 });
  const [t0, wall0] = [await simTime(), Date.now()];
  await page.waitForFunction(() => Number(document.getElementById('sim-time').textContent) > 1.5,
    null, { timeout: 30_000 });
  const [t1, wall1] = [await simTime(), Date.now()];
  await page.click('#sim-play');
  assert.equal(await page.getAttribute('#sim-play', 'aria-pressed'), 'false');
  const rate = (t1 - t0) / ((wall1 - wall0) / 1000);
  t.diagnostic(`simulated ${(t1 - t0).toFixed(3)} s in ${((wall1 - wall0) / 1000).toFixed(3)} s of wall time (${rate.toFixed(2)}× real time)`);
  console.log(`[simulation] ${rate.toFixed(2)}× real time at Ts = 1 ms (printed, not asserted)`);
  assertDrawn(await canvasStats(['simulation']), 'simulation');
  const paused = await text('#sim-time');
  await page.waitForTimeout(300);
  assert.equal(await text('#sim-time'), paused, 'paused');
  await shot('simulation.png');

  // A design change restarts the run with the new controller; Reset goes back to the start.
  await page.click('#sim-play');
  await page.waitForFunction(() => Number(document.getElementById('sim-time').textContent) > 0.2,
    null, { timeout: 30_000 });
  await setPreview(Number(await page.inputValue('#preview-number')) + 10);
  await page.waitForFunction(() => Number(document.getElementById('sim-time').textContent) < 0.2,
    null, { timeout: 30_000 });
  await page.click('#sim-reset');
  assert.equal(await text('#sim-time'), '0.000');
  assert.equal(await page.getAttribute('#sim-play', 'aria-pressed'), 'false');
});

test('the bicycle preset plays its recorded run on #simulation (top view, roll and steer)', async () => {
  const options = (await presetOptions()).filter((o) => !o.disabled);
  const bicycle = options.find((o) => /bicycle/i.test(o.label));
  assert.ok(bicycle, `a bicycle preset is listed: ${JSON.stringify(options)}`);
  await choosePreset(bicycle.value);
  assertDrawn(await canvasStats(), bicycle.value);
  assert.equal(await text('#sim-rate'), '50 Hz', 'real time at Ts = 0.02 s');
  const recorded = JSON.parse(readFileSync(new URL('../../www/presets/bicycle-chicane.json', import.meta.url)));
  assert.equal(await text('#sim-length'), recorded.recording.duration_s.toFixed(2), 'the recording\'s length');
  assert.match(await page.getAttribute('#simulation', 'aria-label'), /bicycle/);
  assert.match(await text('#sim-empty'), /replays the recorded closed-loop run/);
  await page.click('#sim-play');
  assert.equal(await page.getAttribute('#sim-play', 'aria-pressed'), 'true');
  await page.waitForFunction(() => Number(document.getElementById('sim-time').textContent) > 1, null, { timeout: 30_000 });
  const early = (await canvasStats(['simulation'])).simulation;
  const t0 = Number(await text('#sim-time'));
  await page.waitForFunction((t) => Number(document.getElementById('sim-time').textContent) > t + 1, t0,
    { timeout: 30_000 });
  const later = (await canvasStats(['simulation'])).simulation;
  await page.click('#sim-play');
  assert.equal(await page.getAttribute('#sim-play', 'aria-pressed'), 'false');
  assertDrawn({ simulation: later }, 'bicycle animation');
  assert.notEqual(early.hash, later.hash, 'the frame changes as the bicycle moves');
  assert.equal(await errorShown(), false, await text('#error'));
  await shot('bicycle-simulation.png');
  await page.click('#sim-reset');
  // Another preset plays its own closed loop again.
  await choosePreset(options.find((o) => o !== bicycle).value);
  assert.match(await page.getAttribute('#simulation', 'aria-label'), /reference, output and control/);
  assert.match(await text('#sim-empty'), /over the preset's reference/);
});

test('each rig preset synthesises and plays the test data through the rig at 1 kHz', async () => {
  const rigs = (await presetOptions()).filter((o) => !o.disabled && /^rig-/.test(o.value));
  assert.deepEqual(rigs.map((o) => o.value), ['rig-force', 'rig-preprocessor']);
  for (const { value } of rigs) {
    await choosePreset(value);
    assertDrawn(await canvasStats(), value);
    assert.match(await text('#gamma-imp'), /^\d+\.\d %$/, `${value}: γ%,imp`);
    assert.equal(await text('#sim-length'), '90', `${value}: the 90 s test data`);
    await page.click('#sim-play');
    await page.waitForFunction(() => Number(document.getElementById('sim-time').textContent) > 0.5,
      null, { timeout: 60_000 });
    const first = Number(await text('#sim-time'));
    await page.waitForFunction((t) => Number(document.getElementById('sim-time').textContent) > t + 0.5,
      first, { timeout: 60_000 });
    await page.click('#sim-play');
    assert.equal(await errorShown(), false, `${value}: ${await text('#error')}`);
    assertDrawn(await canvasStats(['simulation']), `${value} simulation`);
    await shot(`simulation-${value}.png`);
    await page.click('#sim-reset');
  }
});

/**
 * The preset `match` under `norm` (H∞ at γ_opt) at each of `lengths` in turn: each is
 * drawn without an error, with N and the norm shown. Then a drag, 20 input events
 * without waiting: the page draws the last length, and no length after it. Timing is the
 * benchmark's (scripts/bench-page.sh), not a test's.
 */
async function longPreviews(match, norm, lengths) {
  const options = (await presetOptions()).filter((o) => !o.disabled);
  const preset = options.find((o) => match.test(o.label)) ?? options[0];
  await choosePreset(preset.value);
  let count = await drawnCount();
  await setValue('#norm', norm);
  await waitDrawn(count);
  if (norm === 'hinf') {
    await page.check('#gamma-optimal');
    await setPreview(0);
  }
  for (const n of lengths) {
    await setPreview(n);
    assert.equal(await errorShown(), false, `${norm} N = ${n}: ${await text('#error')}`);
    assert.equal(await page.getAttribute('#latency', 'data-preview'), String(n), `${norm}: N = ${n} is drawn`);
    assert.equal(await page.getAttribute('#latency', 'data-norm'), norm, `${norm} N = ${n}: drawn with its norm`);
    assert.match(await text('#closed-loop-norm'), /^\d/, `${norm} N = ${n}: the norm is shown`);
  }
  await setPreview(0);
  count = await drawnCount();
  await page.evaluate(() => {
    const latency = document.getElementById('latency');
    window.dragDrawn = [];
    window.dragObserver = new MutationObserver(() => window.dragDrawn.push(latency.dataset.preview));
    window.dragObserver.observe(latency, { attributes: true, attributeFilter: ['data-count'] });
  });
  const last = lengths.at(-1);
  for (let i = 1; i <= 20; i += 1) await setValue('#preview-length', Math.round((last * i) / 20));
  await waitDrawn(count, `d.preview === '${last}'`);
  await page.waitForTimeout(300);
  const drawn = await page.evaluate(() => {
    window.dragObserver.disconnect();
    return window.dragDrawn;
  });
  assert.equal(drawn.at(-1), String(last), `${norm}: the drag ends drawn at N = ${last} (${drawn})`);
  assert.equal(await errorShown(), false, await text('#error'));
}

test('H2 is drawn up to N = 1000, and a drag to it ends drawn there', async () => {
  await longPreviews(/ch\. ?8|chapter 8/i, 'h2', [10, 100, 300, 600, 1000]);
});

test('H∞ at γ_opt is drawn up to N = 300, and a drag to it ends drawn there', async () => {
  await longPreviews(/ch\. ?8|chapter 8/i, 'hinf', [10, 50, 100, 200, 300]);
  await shot('hinf-300.png');
});

test('a slow design is given up for a newer edit: the busy note counts its time, and only the newer one is drawn', async () => {
  await choosePreset('siso_hinf');
  await page.evaluate(() => {
    const latency = document.getElementById('latency');
    window.drawnPreviews = [];
    window.drawnObserver = new MutationObserver(() => window.drawnPreviews.push(latency.dataset.preview));
    window.drawnObserver.observe(latency, { attributes: true, attributeFilter: ['data-count'] });
  });
  const count = await drawnCount();
  await setValue('#preview-number', 100000);
  await page.waitForFunction(() => /N = 100000….*s; the next edit cancels it/.test(document.getElementById('busy').textContent),
    null, { timeout: SYNTHESIS_TIMEOUT });
  await setValue('#preview-number', 7);
  await waitDrawn(count, "d.preview === '7'");
  const drawn = await page.evaluate(() => {
    window.drawnObserver.disconnect();
    return window.drawnPreviews;
  });
  assert.deepEqual(drawn, ['7'], 'the design at N = 100000 was given up, not drawn');
  assert.equal(await errorShown(), false, await text('#error'));
  assert.equal(await text('#busy'), '');
});

test('a narrow screen stacks the page into one column', async () => {
  await page.setViewportSize({ width: 390, height: 844 });
  await page.waitForTimeout(300);
  const width = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(width <= 390, `no sideways scrolling (${width} px wide)`);
  assertDrawn(await canvasStats(), 'narrow');
  await shot('narrow.png');
  await page.setViewportSize({ width: 1280, height: 800 });
});

test('no console errors', () => {
  assert.deepEqual(consoleErrors, []);
});
