// Noisy preview on the page, in headless Debian Chromium (playwright-core):
//
//   PREVIEW_URL=http://127.0.0.1:PORT/ node --test noisy.test.mjs
//
// On the uncertain-preview preset the σ box appears (and on no other preset); with
// σ > 0 the results state the brute-force design and its controller order and, once the
// table has come from its worker, tabulate the benefit of preview J(0) − J(N), falling as
// σ grows; with σ = 0 the block is
// hidden again; a negative σ shows the message at the σ box. Prints the worker's time
// for the view at the preset's N; saves tests/browser/artifacts/noisy-preview.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { artifacts, drawnCount as drawnCountOf, openPage, waitDrawn as waitDrawnOf } from './chromium.mjs';

let chromium;
let page;
const consoleErrors = [];

before(async () => {
  chromium = await openPage('noisy', consoleErrors);
  ({ page } = chromium);
});

after(async () => {
  await chromium?.close();
});

/** Runs `edit` and waits until the view it causes is drawn. */
async function drawnAfter(edit) {
  const count = await drawnCountOf(page);
  await edit();
  await waitDrawnOf(page, count, { idle: true });
}

/** Types σ into its box as a user would: the value, then one input event. */
const setSigma = (value) => drawnAfter(() => page.evaluate((v) => {
  const node = document.getElementById('preview-noise');
  node.value = v;
  node.dispatchEvent(new Event('input', { bubbles: true }));
}, value));

const visible = (selector) => page.locator(selector).isVisible();

test('σ > 0 shows the brute-force design and the benefit of preview falling; σ = 0 hides it', async () => {
  assert.equal(await visible('#preview-noise-block'), false, 'no σ box on the first preset');
  await drawnAfter(() => page.selectOption('#preset', 'uncertain-preview'));
  assert.equal(await visible('#preview-noise-block'), true, 'the σ box on the uncertain-preview preset');
  assert.equal(await visible('#noisy-preview'), false, 'σ = 0: exact preview, no noisy block');
  const exactMs = await page.evaluate(() => document.getElementById('latency').dataset.workerMs);

  await setSigma('0.3');
  assert.equal(await visible('#error'), false, await page.locator('#error').textContent());
  assert.equal(await visible('#noisy-preview'), true, 'σ > 0: the noisy block');
  const message = await page.locator('#noisy-message').textContent();
  assert.match(message, /brute-force H₂ output-feedback design, a controller of order 11/);
  assert.equal(await page.locator('#controller-order').textContent(), '11');
  // The table comes after the view, from the bench's worker.
  await page.waitForFunction(() => document.querySelectorAll('#noisy-benefit tbody tr').length > 0);
  const rows = await page.$$eval('#noisy-benefit tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
  assert.equal(rows.length, 5, JSON.stringify(rows));
  const benefit = rows.map((r) => Number(r[3]));
  assert.ok(benefit.every((b, i) => i === 0 || b < benefit[i - 1]), `benefit falls with σ: ${benefit}`);
  assert.deepEqual(rows.map((r) => r[0]), ['0', '0.03', '0.09', '0.3', '0.9']);
  const workerMs = await page.evaluate(() => document.getElementById('latency').dataset.workerMs);
  const caption = await page.locator('#noisy-benefit caption').textContent();
  console.log(`noisy view at N = 10, σ = 0.3: worker ${workerMs} ms (σ = 0: ${exactMs} ms); ${caption}; benefit ${benefit.join(', ')}`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(artifacts, 'noisy-preview.png'), fullPage: true });

  await setSigma('0');
  assert.equal(await visible('#noisy-preview'), false, 'σ = 0 hides the block again');
  assert.equal(await page.locator('#controller-order').textContent(), '1');

  const count = await drawnCountOf(page);
  await page.evaluate(() => {
    const node = document.getElementById('preview-noise');
    node.value = '-1';
    node.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.match(await page.locator('#error').textContent(), /^setup\.preview_noise: -1 is negative/);
  assert.equal(await page.locator('#preview-noise').getAttribute('aria-invalid'), 'true');
  assert.equal(await drawnCountOf(page), count, 'nothing drawn for the bad σ');
  assert.deepEqual(consoleErrors, []);
});
