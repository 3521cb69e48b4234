// Headless Debian Chromium for the browser tests (playwright-core): a fresh profile
// (user-data-dir) per run, a HiDPI 1280×800 screen so that the devicePixelRatio scaling
// is exercised, and none of Chromium's background connections, which only fail on this
// machine's closed network.
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chromium } from 'playwright-core';

/** Starts Chromium; resolves to `{ browser, page, close }` (close also removes the profile). */
export async function launch(name) {
  const profile = mkdtempSync(join(tmpdir(), `preview-lab-${name}-`));
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--disable-quic', '--no-first-run',
    ],
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 2,
  });
  const page = browser.pages()[0] ?? await browser.newPage();
  const close = async () => {
    await browser.close();
    rmSync(profile, { recursive: true, force: true });
  };
  return { browser, page, close };
}
