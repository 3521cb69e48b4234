// The page opened with a corrupt or hostile URL hash or local storage, in headless
// Debian Chromium: each time it says what it could not read (#action-status), opens the
// first preset instead, draws it, and logs no uncaught error.
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node --test hostile.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { SYNTHESIS_TIMEOUT as TIMEOUT, launch } from './chromium.mjs';
import { toBase64Url, STORAGE_KEY } from '../../www/state.js';

const url = process.env.PREVIEW_URL;
let chromium;
let browser;

before(async () => {
  assert.ok(url, 'set PREVIEW_URL to the served www/ (scripts/test.sh does)');
  chromium = await launch('hostile');
  ({ browser } = chromium);
});

after(async () => {
  await chromium?.close();
});

const code = (value) => toBase64Url(typeof value === 'string' ? value : JSON.stringify(value));

/** Hashes that must not break the page, each with a word its message must contain. */
const HASHES = [
  ['not base64url', '#design=%%%$$$', /damaged/],
  ['cut short', '#design=a', /damaged/],
  ['not UTF-8', '#design=_w', /damaged/],
  ['not JSON', `#design=${code('{"design": ')}`, /not JSON/],
  ['an array', `#design=${code([1, 2, 3])}`, /array/],
  ['no design inside', `#design=${code({ preset: 'siso_h2', design: 5 })}`, /holds no design/],
  ['a huge code', `#design=${'A'.repeat(1_200_000)}`, /damaged/],
];

/** Designs that open (they are objects) but are wrong inside: the page shows why. */
const ODD_DESIGNS = [
  ['controls that cannot show it', { preset: '<img src=x onerror=alert(1)>', design: { setup: 7, steps: 'x', preview: {} } }],
  ['a sample time that is text', { preset: null, design: { Ts: 'x', preview: 1e300, norm: 'h2' } }],
];

/** Opens the page with `hash` (and `stored` in local storage first, if given). */
async function open(hash, stored) {
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
  page.on('dialog', (d) => { errors.push(`dialog: ${d.message()}`); d.dismiss(); });
  if (stored !== undefined) {
    await page.addInitScript(([key, value]) => {
      if (!sessionStorage.getItem('seeded')) {
        localStorage.setItem(key, value);
        sessionStorage.setItem('seeded', '1');
      }
    }, [STORAGE_KEY, stored]);
  }
  await page.goto(`${url}${hash}`);
  await page.waitForFunction(() => Number(document.getElementById('latency')?.dataset.count) > 0, null, { timeout: TIMEOUT });
  return { page, errors };
}

/** The page drew the first preset's view and shows `message`. */
async function assertRecovered(page, errors, message, what) {
  const status = await page.locator('#action-status').textContent();
  assert.match(status, message, `${what}: the message says what went wrong (${status})`);
  assert.match(status, /instead/, `${what}: and what was opened instead (${status})`);
  const preset = await page.locator('#preset').inputValue();
  assert.notEqual(preset, '', `${what}: a preset is selected`);
  const inked = await page.evaluate(() => {
    const c = document.getElementById('step-response');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] < 245 || d[i + 1] < 245 || d[i + 2] < 245) n += 1;
    return n;
  });
  assert.ok(inked > 100, `${what}: the step response is drawn`);
  assert.deepEqual(errors, [], `${what}: no uncaught error`);
}

test('a corrupt or hostile link opens the first preset with a message', async () => {
  for (const [what, hash, message] of HASHES) {
    const { page, errors } = await open(hash);
    await assertRecovered(page, errors, message, what);
    await page.close();
  }
});

test('corrupt local storage opens the first preset with a message', async () => {
  for (const [what, stored, message] of [
    ['not JSON', '{"design":', /kept in this browser is not JSON/],
    ['a number', '42', /not a design object/],
    ['no design inside', JSON.stringify({ design: [1] }), /holds no design/],
  ]) {
    const { page, errors } = await open('', stored);
    await assertRecovered(page, errors, message, `storage ${what}`);
    await page.close();
  }
});

test('a link to a design that is wrong inside opens with its error and a working page', async () => {
  for (const [what, saved] of ODD_DESIGNS) {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(`uncaught: ${e.message}`));
    page.on('dialog', (d) => { errors.push(`dialog: ${d.message()}`); d.dismiss(); });
    await page.goto(`${url}#design=${code(saved)}`);
    await page.waitForFunction(() => !document.getElementById('error').hidden
      || Number(document.getElementById('latency')?.dataset.count) > 0, null, { timeout: TIMEOUT });
    assert.deepEqual(errors, [], `${what}: no uncaught error`);
    // The page still works: choosing a preset draws it.
    await page.selectOption('#preset', { index: 1 });
    await page.waitForFunction(() => Number(document.getElementById('latency')?.dataset.count) > 0, null, { timeout: TIMEOUT });
    assert.deepEqual(errors, [], `${what}: no uncaught error after choosing a preset`);
    await page.close();
  }
});
