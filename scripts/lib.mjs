// Small helpers shared by the setup, test and bench scripts.
import { spawnSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');

/** Environment for emscripten: Debian's emcc needs node modules (acorn) from /usr/share/nodejs. */
export const EM_ENV = { ...process.env, NODE_PATH: ['/usr/share/nodejs', process.env.NODE_PATH].filter(Boolean).join(':') };

/** Runs a command with inherited output; exits the process with a clear message on failure. */
export function run(cmd, args, { env = process.env, cwd = ROOT, quiet = false, allowFail = false } = {}) {
  const r = spawnSync(cmd, args, { cwd, env, stdio: quiet ? ['ignore', 'pipe', 'pipe'] : 'inherit', encoding: 'utf8' });
  if (r.error) {
    if (allowFail) return r;
    console.error(`setup: could not run ${cmd}: ${r.error.message}`);
    process.exit(1);
  }
  if (r.status !== 0 && !allowFail) {
    if (quiet) process.stderr.write(`${r.stdout || ''}${r.stderr || ''}`);
    console.error(`setup: '${cmd} ${args.join(' ')}' failed with exit code ${r.status}`);
    process.exit(r.status || 1);
  }
  return r;
}

/** `-DCMAKE_CXX_COMPILER_LAUNCHER=ccache` when ccache is installed (a developer's speed-up; setup never
 *  installs it and the build is the same without it). */
export const CCACHE_ARGS = spawnSync('ccache', ['--version'], { stdio: 'ignore' }).status === 0
  ? ['-DCMAKE_CXX_COMPILER_LAUNCHER=ccache'] : [];
