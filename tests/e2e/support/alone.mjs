// Running one e2e check module by itself against an app already served at a URL (a dev server or a
// preview), outside tests/e2e/run.mjs: a fresh chromium profile, PASS/FAIL lines, console errors and
// requests outside the page origin recorded and checked, exit code 1 on any failure.
import { mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

import { CHROMIUM, DESKTOP, checkRun } from './checks.mjs';

const OUT = join(dirname(fileURLToPath(import.meta.url)), '..', 'out');

/** Runs `checks({page, check, OUT, timings})` on `url` once the app is ready, then exits. */
export async function runAlone(name, url, checks) {
  const { chromium } = await import('playwright-core');
  mkdirSync(OUT, { recursive: true });
  const profile = mkdtempSync(join(tmpdir(), `chairfit-e2e-${name}-`));
  const context = await chromium.launchPersistentContext(profile, { ...CHROMIUM, ...DESKTOP });
  const { check, finish } = checkRun();
  const timings = {};
  const errors = [];
  const foreign = [];
  try {
    const page = context.pages()[0] ?? (await context.newPage());
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('worker', (w) => w.on('console', (m) => { if (m.type() === 'error') errors.push(`worker: ${m.text()}`); }));
    context.on('request', (r) => {
      const u = r.url();
      if (!u.startsWith('data:') && !u.startsWith('blob:') && new URL(u).origin !== new URL(url).origin) foreign.push(u);
    });
    await page.goto(url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.__app && window.__app.ready && window.__app.body, null, { timeout: 60_000 });
    await checks({ page, check, OUT, timings });
    check('no console errors', errors.length === 0, errors.slice(0, 3).join(' | '));
    check('no request outside the page origin', foreign.length === 0, foreign.slice(0, 3).join(' | '));
  } catch (err) {
    check(`${name} checks completed`, false, err instanceof Error ? err.stack ?? err.message : String(err));
  } finally {
    await context.close();
    rmSync(profile, { recursive: true, force: true });
  }
  console.log(`timings: ${JSON.stringify(timings)}`);
  finish();
}
