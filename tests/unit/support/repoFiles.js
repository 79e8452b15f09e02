// Files of the repository and a TypeScript compile, for the TS tests (they have no node types, so the
// node calls live here).
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..', '..', '..');

/** @param {string} path relative to the repository root @returns {string} */
export function readRepoFile(path) {
  return readFileSync(join(ROOT, path), 'utf8');
}

/** @param {string} path @param {string} text */
export function writeRepoFile(path, text) {
  writeFileSync(join(ROOT, path), text);
}

/** @param {string} name @returns {string | undefined} */
export function envVar(name) {
  return process.env[name];
}

/**
 * Type-checks `files` (name -> text, in a fresh folder) with the repository's TypeScript in strict mode;
 * `main` is the file to compile. @returns {{status: number | null, output: string}}
 */
export function compileTypeScript(files, main) {
  const dir = mkdtempSync(join(tmpdir(), 'chairfit-types-'));
  try {
    for (const [name, text] of Object.entries(files)) writeFileSync(join(dir, name), text);
    writeFileSync(join(dir, 'tsconfig.json'), JSON.stringify({
      compilerOptions: { strict: true, noEmit: true, target: 'ES2022', module: 'ESNext', moduleResolution: 'bundler', lib: ['ES2022', 'DOM'], types: [] },
      files: [main],
    }));
    const r = spawnSync(process.execPath, [join(ROOT, 'node_modules', 'typescript', 'bin', 'tsc'), '-p', join(dir, 'tsconfig.json')], { encoding: 'utf8' });
    return { status: r.status, output: `${r.stdout}${r.stderr}` };
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
