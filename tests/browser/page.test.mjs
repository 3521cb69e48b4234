// End-to-end test of the page in headless Debian Chromium, driven by playwright-core.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node --test     (scripts/test.sh serves www/)
//
// Loads the page, types transfer functions into #plant-editor, and checks that the
// #pole-zero canvas is drawn, that bad text shows a message in #error while the last good
// plot stays, and that nothing is logged as a console error. Screenshots are saved in
// tests/browser/artifacts/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

const url = process.env.PREVIEW_URL;
const artifacts = new URL('./artifacts/', import.meta.url).pathname;
const chromiumPath = process.env.CHROMIUM ?? '/usr/bin/chromium';

let browser;
let page;
let profile;
const consoleErrors = [];

before(async () => {
  assert.ok(url, 'set PREVIEW_URL to the served www/ (scripts/test.sh does)');
  mkdirSync(artifacts, { recursive: true });
  profile = mkdtempSync(join(tmpdir(), 'preview-lab-chromium-'));
  // A fresh profile (user-data-dir) per run, and a HiDPI screen so that the
  // devicePixelRatio scaling is exercised.
  browser = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath,
    // On this machine's closed network Chromium's background connections only fail.
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--disable-quic', '--no-first-run',
    ],
    viewport: { width: 1100, height: 800 },
    deviceScaleFactor: 2,
  });
  page = browser.pages()[0] ?? await browser.newPage();
  page.on('console', (msg) => { if (msg.type() === 'error') consoleErrors.push(msg.text()); });
  page.on('pageerror', (err) => consoleErrors.push(`uncaught: ${err.message}`));
  page.on('requestfailed', (req) => consoleErrors.push(`request failed: ${req.url()}`));
  await page.goto(url);
  // The module has loaded the wasm and drawn the default plant once the poles are listed.
  await page.waitForFunction(() => document.getElementById('poles').textContent !== '–');
});

after(async () => {
  await browser?.close();
  if (profile) rmSync(profile, { recursive: true, force: true });
});

/** What the canvas holds: its backing-store size, CSS size, and a pixel census. */
function canvasStats() {
  return page.evaluate(() => {
    const canvas = document.getElementById('pole-zero');
    const { width, height } = canvas;
    const data = canvas.getContext('2d').getImageData(0, 0, width, height).data;
    let inked = 0; // pixels that are not white
    let pole = 0; // pixels near the pole colour (Okabe–Ito vermilion, 213 94 0)
    let hash = 0;
    for (let i = 0; i < data.length; i += 4) {
      const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
      if (r < 250 || g < 250 || b < 250) inked += 1;
      if (Math.abs(r - 213) < 40 && Math.abs(g - 94) < 40 && b < 60) pole += 1;
      hash = (hash * 31 + r + 7 * g + 13 * b) >>> 0;
    }
    return { width, height, cssWidth: canvas.clientWidth, cssHeight: canvas.clientHeight,
      ratio: window.devicePixelRatio, inked, pole, hash };
  });
}

async function type(selector, text) {
  // fill() sets the value and fires one input event, as typing the last key would.
  await page.fill(selector, text);
}

const errorText = () => page.locator('#error').textContent();
const errorShown = () => page.locator('#error').isVisible();

test('the default plant is drawn sharp at the device pixel ratio', async () => {
  const s = await canvasStats();
  assert.equal(s.ratio, 2);
  assert.equal(s.width, Math.round(s.cssWidth * 2), 'backing store is CSS width × devicePixelRatio');
  assert.equal(s.height, Math.round(s.cssHeight * 2));
  assert.ok(s.inked > 0.01 * s.width * s.height, `canvas drawn (${s.inked} inked pixels)`);
  assert.equal(await errorShown(), false);
});

test('typing a discrete transfer function redraws its poles and zeros', async () => {
  await type('#sample-time', '0.1');
  await type('#plant-editor', '(z-0.5)/(z^2-1.2z+0.5)');
  const before = await canvasStats();
  assert.match(await page.locator('#poles').textContent(), /^0\.6 ± 0\.37417j$/);
  assert.equal(await page.locator('#zeros').textContent(), '0.5');
  assert.ok(before.pole > 50, `pole markers drawn (${before.pole} pole-coloured pixels)`);
  await page.locator('#pole-zero').screenshot({ path: join(artifacts, 'pole-zero-discrete.png') });

  await type('#plant-editor', '(z-0.5)/((z-0.9)*(z-0.2)*(z+0.4))');
  const after = await canvasStats();
  assert.notEqual(after.hash, before.hash, 'the plot changed');
  assert.equal(await page.locator('#poles').textContent(), '-0.4, 0.2, 0.9');
});

test('a continuous transfer function is drawn against the imaginary axis', async () => {
  await type('#plant-editor', '101/(s^3+2s^2+101s)');
  assert.equal(await errorShown(), false, await errorText());
  assert.equal(await page.locator('#poles').textContent(), '-1 ± 10j, 0');
  assert.equal(await page.locator('#zeros').textContent(), 'none');
  assert.ok((await canvasStats()).pole > 50);
  await page.screenshot({ path: join(artifacts, 'page-continuous.png') });
});

test('bad text shows a message in #error and the last good plot stays', async () => {
  await type('#plant-editor', '(z-0.5)/(z^2-1.2z+0.5)');
  const good = await canvasStats();
  await type('#plant-editor', '(z-0.5)/(z^2-');
  assert.equal(await errorShown(), true);
  const message = await errorText();
  assert.ok(message.length > 10, `a readable message: ${message}`);
  assert.equal(await page.locator('#plant-editor').getAttribute('aria-invalid'), 'true');
  const kept = await canvasStats();
  assert.equal(kept.hash, good.hash, 'the canvas still shows the last good plot');
  assert.ok(kept.inked > 0.01 * kept.width * kept.height);
  await page.screenshot({ path: join(artifacts, 'page-error.png') });

  // A z expression without a sample time names the sample time.
  await type('#plant-editor', '(z-0.5)/(z^2-1.2z+0.5)');
  await type('#sample-time', '');
  assert.match(await errorText(), /sample time/);
  assert.equal(await page.locator('#sample-time').getAttribute('aria-invalid'), 'true');

  // Fixing the text clears the message and redraws.
  await type('#sample-time', '0.1');
  assert.equal(await errorShown(), false);
  assert.equal((await canvasStats()).hash, good.hash);
});

test('no console errors', () => {
  assert.deepEqual(consoleErrors, []);
});
