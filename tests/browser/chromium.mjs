// Headless Debian Chromium for the browser tests (playwright-core): a fresh profile
// (user-data-dir) per run, a HiDPI 1280×800 screen so that the devicePixelRatio scaling
// is exercised, and none of Chromium's background connections, which only fail on this
// machine's closed network. Also the helpers every page test shares: console errors
// collected, the page opened at PREVIEW_URL, waiting for the page's next drawn view, and
// choosing a preset.
import assert from 'node:assert/strict';
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

/** Where the tests' screenshots go ([`openPage`] makes it). */
export const artifacts = new URL('./artifacts/', import.meta.url).pathname;

/** Generous: the first H∞ synthesis at N = 300 of a dev (unoptimised) wasm build. */
export const SYNTHESIS_TIMEOUT = 120_000;

/**
 * Starts Chromium; resolves to `{ browser, page, close }` (close also removes the
 * profile). `options` are playwright context options that replace the defaults, e.g.
 * `{ hasTouch: true }`, `{ acceptDownloads: true }` or another `viewport`.
 */
export async function launch(name, options = {}) {
  const profile = mkdtempSync(join(tmpdir(), `preview-lab-${name}-`));
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--disable-quic', '--no-first-run',
    ],
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 2,
    ...options,
  });
  const page = browser.pages()[0] ?? await browser.newPage();
  const close = async () => {
    await browser.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { browser, page, close };
}

/** Collects into `errors` what `page` logs as an error, throws uncaught, or fails to load. */
export function watchErrors(page, errors) {
  page.on('console', (msg) => { if (msg.type() === 'error') errors.push(msg.text()); });
  page.on('pageerror', (err) => errors.push(`uncaught: ${err.message}`));
  page.on('requestfailed', (req) => errors.push(`request failed: ${req.url()}`));
}

/** How many views the page has drawn (it counts them on #latency). */
export const drawnCount = (page) => page.evaluate(() => Number(document.getElementById('latency').dataset.count));

/**
 * Waits until `page` has drawn more than `count` views. `predicate` (source over the
 * #latency dataset `d`, e.g. "d.preview === '12'") must hold of the drawn view;
 * `idle` also waits until nothing is being synthesised (#busy is empty).
 */
export async function waitDrawn(page, count, { predicate = '', idle = false } = {}) {
  await page.waitForFunction(([n, p, quiet]) => {
    const node = document.getElementById('latency');
    return Number(node.dataset.count) > n
      && (p === '' || new Function('d', `return ${p}`)(node.dataset))
      && (!quiet || document.getElementById('busy').textContent === '');
  }, [count, predicate, idle], { timeout: SYNTHESIS_TIMEOUT });
}

/**
 * Chromium ([`launch`] with `context` options) on the served page at PREVIEW_URL, what it
 * logs as an error collected into `errors`, once its first view is drawn (with `idle`,
 * and nothing is being synthesised); makes the [`artifacts`] folder. Resolves to
 * `launch`'s `{ browser, page, close }`.
 */
export async function openPage(name, errors, { context = {}, idle = false } = {}) {
  const url = process.env.PREVIEW_URL;
  assert.ok(url, 'set PREVIEW_URL to the served www/ (scripts/test.sh does)');
  mkdirSync(artifacts, { recursive: true });
  const opened = await launch(name, context);
  watchErrors(opened.page, errors);
  await opened.page.goto(url);
  await waitDrawn(opened.page, 0, { idle });
  return opened;
}

/** Chooses the preset `value` on `page` and waits until its view is drawn (`idle` as for [`waitDrawn`]). */
export async function choosePreset(page, value, { idle = false } = {}) {
  const count = await drawnCount(page);
  await page.selectOption('#preset', value);
  await waitDrawn(page, count, { idle });
}
