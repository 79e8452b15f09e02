// The bookkeeping every e2e run shares: PASS/FAIL lines with the run's elapsed time, a hard time limit,
// the closing "N passed, N failed" and exit code; and the app served from dist/ for the run.
import { existsSync } from 'node:fs';
import { createServer } from 'node:net';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..');
const CONFIG = join(ROOT, 'vite.config.js');

/**
 * How every e2e run starts Debian's chromium: headless, software WebGL through
 * SwiftShader, and none of chromium's own background requests (the runs count requests off the origin).
 */
export const CHROMIUM = {
  executablePath: '/usr/bin/chromium',
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
};

/** The desktop page every app run uses. */
export const DESKTOP = { viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 };

/**
 * A run of checks: `check(name, ok, detail)` prints one line and counts it; `skip(name, reason)` prints a
 * SKIP line (a check that needs data this machine lacks, such as ../shared/corpus) and counts it apart;
 * `secs(from)` is the time since `from` (default: the run's start); `finish()` prints the totals and exits
 * (1 on any failure). With hardTimeoutMs, a run still going after it fails and exits.
 */
export function checkRun(hardTimeoutMs = 0) {
  const t0 = Date.now();
  let passed = 0, failed = 0, skipped = 0;
  const secs = (from = t0) => ((Date.now() - from) / 1000).toFixed(1);
  const check = (name, ok, detail = '') => {
    if (ok) passed++; else failed++;
    console.log(`${ok ? 'PASS' : 'FAIL'} ${name}${detail ? ` (${detail})` : ''} [${secs()} s]`);
    return ok;
  };
  const skip = (name, reason) => {
    skipped++;
    console.log(`SKIP ${name} (${reason}) [${secs()} s]`);
  };
  const guard = hardTimeoutMs > 0 ? setTimeout(() => {
    console.log(`FAIL the whole run took over ${hardTimeoutMs / 1000} s`);
    console.log(`${passed} passed, ${failed + 1} failed`);
    process.exit(1);
  }, hardTimeoutMs) : null;
  const finish = () => {
    if (guard) clearTimeout(guard);
    console.log(`total ${secs()} s`);
    console.log(`${passed} passed, ${failed} failed${skipped ? `, ${skipped} skipped` : ''}`);
    process.exit(failed > 0 ? 1 : 0);
  };
  return { check, skip, secs, finish };
}

/** A TCP port free on 127.0.0.1 right now (several checkouts may run their browser tests at once). */
export function freePort() {
  return new Promise((resolve, reject) => {
    const probe = createServer();
    probe.once('error', reject);
    probe.listen(0, '127.0.0.1', () => { const { port } = probe.address(); probe.close(() => resolve(port)); });
  });
}

/**
 * The app to test: E2E_URL when set (a server already running), else dist/ served by vite's preview on
 * 127.0.0.1 at a free port, built first when one of `needs` (paths in dist/) is missing. close() stops the server.
 */
export async function serveApp(needs = ['index.html']) {
  if (process.env.E2E_URL) return { url: process.env.E2E_URL, close: async () => {} };
  const { build, preview } = await import('vite');
  if (needs.some((f) => !existsSync(join(ROOT, 'dist', f)))) {
    console.log('dist/ missing or old: building it with vite');
    await build({ configFile: CONFIG, logLevel: 'warn' });
  }
  const port = await freePort();
  const server = await preview({ configFile: CONFIG, logLevel: 'warn', preview: { host: '127.0.0.1', port, strictPort: true } });
  return {
    url: `http://127.0.0.1:${port}/`,
    close: () => new Promise((r) => server.httpServer.close(r)).catch(() => {}),
  };
}
