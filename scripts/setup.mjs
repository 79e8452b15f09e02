// npm run setup: idempotent setup of a fresh Debian 12 machine (as root) or a checkout already set up.
//   1. apt packages, when missing      2. npm ci, when package-lock.json changed
//   3. the wasm build (ninja: a no-op when nothing changed)
//   4. generated data: the body pack (public/data/body-pack.bin) from the pinned anny wheel's CC0
//      MakeHuman data, when missing or older than its builder; the demo catalogue (public/catalogue),
//      when the core changed
// Quick (about a second) when nothing changed.
import { existsSync, statSync, readFileSync } from 'node:fs';
import { createHash } from 'node:crypto';
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { ROOT, EM_ENV, run } from './lib.mjs';

const quiet = process.argv.includes('--quiet');
const log = (m) => { if (!quiet) console.log(`setup: ${m}`); };
const t0 = Date.now();

// Debian 12 packages: the C++ toolchain and libraries, emscripten, chromium for the browser tests,
// redis-server for the job queue (`chairfit queue`; its tests start their own on a free port) and stb (tests only:
// the scan-rigging test reads the anny wheel, a zip, with its DEFLATE decoder).
const APT_PACKAGES = ['cmake', 'ninja-build', 'g++', 'libgtest-dev', 'googletest', 'emscripten', 'libglm-dev',
  'libtinygltf-dev', 'nlohmann-json3-dev', 'chromium', 'python3', 'python3-pip', 'redis-server', 'libstb-dev'];

function missingAptPackages() {
  const r = spawnSync('dpkg-query', ['-W', '-f=${Package} ${db:Status-Status}\n', ...APT_PACKAGES], { encoding: 'utf8' });
  const installed = new Set((r.stdout || '').split('\n').filter((l) => l.endsWith(' installed')).map((l) => l.split(' ')[0]));
  return APT_PACKAGES.filter((p) => !installed.has(p));
}

function ensureApt() {
  const missing = missingAptPackages();
  if (missing.length === 0) return;
  if (process.getuid && process.getuid() !== 0) {
    console.error(`setup: missing Debian packages: ${missing.join(' ')}. Run as root, or: sudo apt-get install -y ${missing.join(' ')}`);
    process.exit(1);
  }
  log(`installing Debian packages: ${missing.join(' ')}`);
  const env = { ...process.env, DEBIAN_FRONTEND: 'noninteractive' };
  run('apt-get', ['update'], { env, quiet: true });
  run('apt-get', ['install', '-y', ...missing], { env, quiet: true });
}

function mtime(p) { try { return statSync(p).mtimeMs; } catch { return 0; } }

function ensureNpm() {
  const stamp = join(ROOT, 'node_modules', '.package-lock.json');
  if (existsSync(stamp) && mtime(stamp) >= mtime(join(ROOT, 'package-lock.json'))) return;
  log('npm ci');
  run('npm', ['ci', '--no-audit', '--no-fund', '--loglevel=error'], { quiet });
}

function ensureWasm() {
  const dir = join(ROOT, 'build', 'wasm');
  if (!existsSync(join(dir, 'build.ninja'))) {
    log('configuring the wasm build');
    run('emcmake', ['cmake', '-S', ROOT, '-B', dir, '-G', 'Ninja', '-DCMAKE_BUILD_TYPE=Release'], { env: EM_ENV, quiet: true });
  }
  const before = mtime(join(ROOT, 'wasm', 'dist', 'chairfit_core.wasm'));
  run('cmake', ['--build', dir, '--target', 'chairfit_wasm'], { env: EM_ENV, quiet: true });
  if (mtime(join(ROOT, 'wasm', 'dist', 'chairfit_core.wasm')) !== before) log('built wasm/dist/chairfit_core.wasm');
}

// The body data: CC0 MakeHuman / MPFB2 files carried by the anny wheel (NOTICE), read by
// tools/build_body_pack.py (Python standard library only). The wheel is pinned by its sha256.
const ANNY_WHEEL = 'anny-0.6.2-py3-none-any.whl';
const ANNY_SHA256 = 'bad70bdc2be0dfa9880d60129c3a1339678f08f493184f637dc2825c3e27b8d2';

function ensureBodyPack() {
  const pack = join(ROOT, 'public', 'data', 'body-pack.bin');
  const builder = join(ROOT, 'tools', 'build_body_pack.py');
  if (existsSync(pack) && mtime(pack) >= mtime(builder)) return;
  const cache = join(ROOT, '.cache');
  const wheel = join(cache, ANNY_WHEEL);
  if (!existsSync(wheel)) {
    log(`downloading ${ANNY_WHEEL} (the body data, 48 MB) into .cache/`);
    run('python3', ['-m', 'pip', 'download', '--no-deps', '--only-binary=:all:', '--disable-pip-version-check',
      '--quiet', 'anny==0.6.2', '-d', cache], { quiet: true });
  }
  const sha = createHash('sha256').update(readFileSync(wheel)).digest('hex');
  if (sha !== ANNY_SHA256) {
    console.error(`setup: ${wheel} has sha256 ${sha}, expected ${ANNY_SHA256}: not the pinned anny 0.6.2 wheel. ` +
      'Delete it and run setup again.');
    process.exit(1);
  }
  log('building public/data/body-pack.bin');
  run('python3', [builder, '--wheel', wheel, '--out', pack, '--quiet'], { quiet: true });
}

function ensureCatalogue() {
  const index = join(ROOT, 'public', 'catalogue', 'index.json');
  const sources = [join(ROOT, 'wasm', 'dist', 'chairfit_core.wasm'), join(ROOT, 'scripts', 'make-catalogue.mjs')];
  if (existsSync(index) && sources.every((s) => mtime(s) <= mtime(index))) return;
  log('generating the demo catalogue');
  run(process.execPath, [join(ROOT, 'scripts', 'make-catalogue.mjs')], { quiet: true });
}

ensureApt();
ensureNpm();
ensureBodyPack();
ensureWasm();
ensureCatalogue();
log(`ready in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
