// The README's architecture section is the tree: every source file of the core, the bindings, the web
// front end, the command line, the library, the scripts, the benches and the tools is named there (by its
// file name or its module name without the extension), and every core module it names under a stage
// folder exists in that folder.
import { describe, it, expect } from 'vitest';
import { readFileSync, readdirSync, statSync, existsSync } from 'node:fs';
import { join, basename, extname, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const readme = readFileSync(join(ROOT, 'README.md'), 'utf8');
const start = readme.indexOf('## Architecture');
const section = readme.slice(start, readme.indexOf('\n## ', start + 1));
const FOLDERS = ['wasm/src', 'wasm/include/chairfit', 'wasm/bindings', 'wasm/js', 'web/src', 'web/sw', 'web/types', 'cli', 'lib',
  'scripts', 'bench', 'tools'];

function files(dir) {
  const out = [];
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) out.push(...files(p));
    else if (!name.startsWith('.')) out.push(p);
  }
  return out;
}

/** A word of the section, not part of a longer name (seat_voxels is not named by "seat_voxels_test"). */
function named(word) {
  return new RegExp(`(^|[^A-Za-z0-9_-])${word.replace(/[.*+?^${}()|[\]\\]/g, '\\$&')}([^A-Za-z0-9_-]|$)`, 'm').test(section);
}

describe('the README architecture section', () => {
  it('names every source file of the tree', () => {
    expect(start).toBeGreaterThan(0);
    const missing = [];
    for (const folder of FOLDERS)
      for (const f of files(join(ROOT, folder))) {
        const name = basename(f);
        const stem = name.slice(0, name.length - extname(name).length).replace(/\.(d|worker)$/, '');
        if (!named(name) && !named(stem)) missing.push(relative(ROOT, f));
      }
    expect(missing).toEqual([]);
  });

  it('the core modules it lists under a stage exist in that stage folder', () => {
    // The lines "  stage/ ..." followed by "    module ..." in the wasm part of the section.
    const lines = section.split('\n');
    let stage = null;
    const listed = [];
    for (const line of lines) {
      const s = /^ {2}([a-z]+)\/\s/.exec(line);
      if (s && existsSync(join(ROOT, 'wasm', 'src', s[1]))) { stage = s[1]; continue; }
      if (/^\S/.test(line)) stage = null;
      const m = /^ {4}([a-z_]+)(, ([a-z_]+))?\s/.exec(line);
      if (stage && m) for (const mod of [m[1], m[3]].filter(Boolean)) listed.push([stage, mod]);
    }
    expect(listed.length).toBeGreaterThan(30);
    const absent = listed.filter(([stage, mod]) => !existsSync(join(ROOT, 'wasm', 'src', stage, `${mod}.cpp`)) &&
      !existsSync(join(ROOT, 'wasm', 'include', 'chairfit', stage, `${mod}.h`)));
    expect(absent).toEqual([]);
  });
});
