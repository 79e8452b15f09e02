// npm run test:sanitize: the native GoogleTest suite built with AddressSanitizer and UndefinedBehaviorSanitizer
// (gcc's -fsanitize=address,undefined) and run with every finding fatal: loader (io), mesh and BVH (core),
// chair, body, avatar and scan import, fit, seat and rating tests. The corpus acceptance runs are left out
// (they repeat the same code on real files; the fuzz script, scripts/fuzz.mjs, covers hostile inputs).
//   npm run test:sanitize [-- --filter 'Gltf*:Bvh*']
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { ROOT, CCACHE_ARGS } from './lib.mjs';

const dir = join(ROOT, 'build', 'sanitize');
const at = process.argv.indexOf('--filter');
const filter = at > 0 ? process.argv[at + 1] : '-CorpusChairs.*';
const FLAGS = '-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g';

function step(name, cmd, args, env = process.env) {
  const t0 = Date.now();
  console.log(`=== ${name}`);
  const r = spawnSync(cmd, args, { cwd: ROOT, stdio: 'inherit', env });
  console.log(`=== ${name}: ${r.status === 0 ? 'ok' : `FAILED (exit ${r.status ?? r.error?.message})`} in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  if (r.status !== 0) process.exit(1);
}

if (!existsSync(join(dir, 'build.ninja'))) {
  step('configure (ASan + UBSan)', 'cmake', ['-S', ROOT, '-B', dir, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=RelWithDebInfo',
    `-DCMAKE_CXX_FLAGS=${FLAGS}`, `-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined`, ...CCACHE_ARGS]);
}
step('build chairfit_tests and the fuzz driver', 'cmake', ['--build', dir, '--target', 'chairfit_tests', 'chairfit_fuzz_driver', '-j', '2']);
step(`run (${filter})`, join(dir, 'chairfit_tests'), [`--gtest_filter=${filter}`], {
  ...process.env,
  ASAN_OPTIONS: 'detect_leaks=1:abort_on_error=0:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1',
  UBSAN_OPTIONS: 'print_stacktrace=1:halt_on_error=1',
});
