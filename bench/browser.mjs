// npm run bench:browser: the app in Debian's chromium, timed (JSON lines like npm run bench, never asserted):
//   first-view: page load to the first chair drawn (window.__app.ready), median of RUNS cold loads
//   rank-catalogue: "Rank the catalogue for me" for the mean man, click to the ranking shown, per pool size
// Each run uses a fresh browser profile. The machine's load average is printed with each line, since
// other work on a shared machine slows every figure.
import { mkdtempSync, rmSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { CHROMIUM, DESKTOP, serveApp } from '../tests/e2e/support/checks.mjs';

const RUNS = Number(process.env.BENCH_RUNS || 3);
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const emit = (o) => console.log(JSON.stringify({ ...o, load1: +loadavg()[0].toFixed(2) }));
const only = process.argv.slice(2);
const want = (name) => only.length === 0 || only.includes(name);

const { chromium } = await import('playwright-core');
const server = await serveApp(['index.html']);

/** A fresh chromium with the app loaded and ready; `init` runs in the page before its scripts. */
async function openApp(init) {
  const profile = mkdtempSync(join(tmpdir(), 'chairfit-bench-'));
  const context = await chromium.launchPersistentContext(profile, { ...CHROMIUM, ...DESKTOP });
  const page = context.pages()[0] ?? (await context.newPage());
  if (init) await page.addInitScript(init);
  const t0 = Date.now();
  await page.goto(server.url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.__app && window.__app.ready && !window.__app.busy, null, { timeout: 120_000 });
  const firstView_ms = Date.now() - t0;
  const close = async () => { await context.close(); rmSync(profile, { recursive: true, force: true }); };
  return { page, firstView_ms, close };
}

try {
  if (want('first-view')) {
    const ms = [];
    for (let i = 0; i < RUNS; i++) {
      const { firstView_ms, close } = await openApp();
      ms.push(firstView_ms);
      await close();
    }
    emit({ name: 'first-view', runtime: 'chromium', median_ms: median(ms), runs: RUNS, all_ms: ms });
  }
  if (want('rank-catalogue')) {
    const sizes = (process.env.BENCH_POOL || '1,default').split(',');
    for (const size of sizes) {
      const ms = [];
      let chairs = 0, workers = null;
      for (let i = 0; i < RUNS; i++) {
        const init = size === 'default' ? undefined : `window.__chairfitPoolSize = ${Number(size)};`;
        const { page, close } = await openApp(init);
        await page.waitForFunction(() => !window.__app.bodyBusy && window.__app.body, null, { timeout: 60_000 });
        const t0 = Date.now();
        await page.locator('#rank-catalogue').click();
        await page.waitForFunction(() => !['running', 'idle'].includes(window.__app.ranking.state), null, { timeout: 300_000 });
        ms.push(Date.now() - t0);
        const r = await page.evaluate(() => ({ n: window.__app.ranking.rows.length, state: window.__app.ranking.state, workers: window.__app.ranking.workers ?? null }));
        chairs = r.n;
        workers = r.workers;
        if (r.state !== 'done') throw new Error(`ranking ended ${r.state}`);
        await close();
      }
      emit({ name: 'rank-catalogue', runtime: 'chromium', pool: size, workers, chairs, median_ms: median(ms), runs: RUNS, all_ms: ms });
    }
  }
} finally {
  await server.close();
}
