// npm test (after setup): every test layer, in order, with a summary line.
//   1. native: configure + build + ctest (GoogleTest)
//   2. the same GoogleTest binary built with emscripten, run under node
//   3. vitest: the wasm module loaded in node (worker handlers, JS wrapper, the web code)
//   4. the command line as a process (tests/cli: every chairfit command, batch, the job queue on a real Redis)
//   5. the browser: a production build served locally and driven in Debian's chromium (playwright-core):
//      the app (run.mjs), then the embed on the example page and offline use (embed.mjs), then 60 embeds
//      on one category page (shop.mjs), and the element as a developer uses it (element.mjs)
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { ROOT, EM_ENV, CCACHE_ARGS } from './lib.mjs';

const results = [];
function layer(name, cmd, args, opts = {}) {
  const t0 = Date.now();
  console.log(`\n=== ${name}: ${cmd} ${args.join(' ')}`);
  const r = spawnSync(cmd, args, { cwd: ROOT, stdio: 'inherit', env: opts.env || process.env });
  const ok = r.status === 0;
  results.push({ name, ok, s: (Date.now() - t0) / 1000 });
  console.log(`=== ${name}: ${ok ? 'passed' : `FAILED (exit ${r.status ?? r.error?.message})`} in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  return ok;
}

const native = join(ROOT, 'build', 'native');
const wasmDir = join(ROOT, 'build', 'wasm');
const jobs = ['-j', '2'];

if (!existsSync(join(native, 'build.ninja'))) {
  layer('native configure', 'cmake', ['-S', ROOT, '-B', native, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release', ...CCACHE_ARGS]);
}
if (layer('native build', 'cmake', ['--build', native, ...jobs])) {
  layer('native ctest', 'ctest', ['--test-dir', native, '--output-on-failure', ...jobs]);
}
if (layer('wasm test build', 'cmake', ['--build', wasmDir, '--target', 'chairfit_tests_wasm', ...jobs], { env: EM_ENV })) {
  // --no-experimental-fetch: emscripten 3.1.6 would fetch() the .wasm by path in node 20 and fail.
  layer('wasm tests under node', process.execPath, ['--no-experimental-fetch', join(wasmDir, 'chairfit_tests_wasm.cjs')]);
}
layer('vitest', process.execPath, [join(ROOT, 'node_modules', 'vitest', 'vitest.mjs'), 'run', '--project', 'unit']);
layer('CLI process tests', process.execPath, [join(ROOT, 'node_modules', 'vitest', 'vitest.mjs'), 'run', '--project', 'cli']);
if (layer('vite build', process.execPath, [join(ROOT, 'node_modules', 'vite', 'bin', 'vite.js'), 'build', '--config', 'vite.config.js', '--logLevel', 'warn'])) {
  layer('browser e2e', process.execPath, [join(ROOT, 'tests', 'e2e', 'run.mjs')]);
  layer('browser e2e: embed, offline', process.execPath, [join(ROOT, 'tests', 'e2e', 'embed.mjs')]);
  layer('browser e2e: 60 embeds on a shop page', process.execPath, [join(ROOT, 'tests', 'e2e', 'shop.mjs')]);
  layer('browser e2e: the element\'s API, words, styles, CDN, results', process.execPath, [join(ROOT, 'tests', 'e2e', 'element.mjs')]);
}

const failed = results.filter((r) => !r.ok);
console.log('\n=== summary');
for (const r of results) console.log(`${r.ok ? 'ok  ' : 'FAIL'} ${r.name} (${r.s.toFixed(1)} s)`);
console.log(`${results.length - failed.length} passed, ${failed.length} failed`);
process.exit(failed.length ? 1 : 0);
