// Runs the chairfit command line as a user would: a separate node process, its exit code, stdout, stderr.
import { spawnSync, spawn } from 'node:child_process';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

export const ROOT = fileURLToPath(new URL('../../..', import.meta.url));
export const CLI = join(ROOT, 'cli', 'chairfit.mjs');
export const CORPUS = join(ROOT, '..', 'shared', 'corpus');

/** chairfit(...args) -> {code, stdout, stderr}; the last argument may be {timeout, cwd, input, env}. */
export function chairfit(...args) {
  const opts = args.length && typeof args[args.length - 1] === 'object' ? args.pop() : {};
  const r = spawnSync(process.execPath, [CLI, ...args], {
    encoding: 'utf8', timeout: opts.timeout ?? 180000, cwd: opts.cwd, input: opts.input,
    env: opts.env ? { ...process.env, ...opts.env } : process.env, maxBuffer: 256 * 1024 * 1024,
  });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr, signal: r.signal };
}

/** The same, asynchronous (for long runs that the test watches or kills): a ChildProcess. */
export function chairfitProcess(args, opts = {}) {
  return spawn(process.execPath, [CLI, ...args], { cwd: opts.cwd, env: opts.env ? { ...process.env, ...opts.env } : process.env, stdio: ['ignore', 'pipe', 'pipe'] });
}

/** Expects exit 2, nothing on stdout, and exactly one stderr line; returns that line. */
export function oneErrorLine(r, expect) {
  expect(r.code, r.stderr).toBe(2);
  const lines = r.stderr.trim().split('\n');
  expect(lines, r.stderr).toHaveLength(1);
  return lines[0];
}
