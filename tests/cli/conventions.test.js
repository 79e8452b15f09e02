// The command line to node's conventions: usage on stderr with exit 2 when no command is given, --help
// and -h per command on stdout, --version, --flag=value, and an unknown or misspelt flag (or command)
// refused with exit 2 and one line naming the nearest one.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, oneErrorLine, ROOT } from './support/cli.js';
import { loadChairfitNode } from '../../wasm/js/node.js';

const COMMANDS = readdirSync(join(ROOT, 'cli', 'commands')).filter((f) => f.endsWith('.mjs')).map((f) => f.replace(/\.mjs$/, ''));

let dir;
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-conventions-'));
  const core = await loadChairfitNode();
  writeFileSync(join(dir, 'stool.glb'), core.generateChair(core.defaultChairDesign('stool')).glb);
});

describe('chairfit with no command', () => {
  it('prints the usage on stderr and exits 2', () => {
    const r = chairfit();
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toMatch(/^usage: chairfit <command>/);
    for (const c of COMMANDS) expect(r.stderr).toMatch(new RegExp(`^  ${c} `, 'm'));
  });

  it('--help and -h print it on stdout and exit 0', () => {
    for (const flag of ['--help', '-h']) {
      const r = chairfit(flag);
      expect(r.code).toBe(0);
      expect(r.stdout).toMatch(/^usage: chairfit <command>/);
      expect(r.stderr).toBe('');
    }
  });

  it('--version prints the package version', () => {
    const r = chairfit('--version');
    expect(r.code).toBe(0);
    expect(r.stdout.trim()).toBe(JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8')).version);
  });

  it('an unknown command names the nearest one', () => {
    expect(oneErrorLine(chairfit('chiar', 'x.glb'), expect)).toBe("chairfit: unknown command 'chiar' (did you mean 'chair'?)");
  });
});

describe.each(COMMANDS)('chairfit %s', (command) => {
  it('--help and -h print its own usage and options on stdout', () => {
    for (const flag of ['--help', '-h']) {
      const r = chairfit(command, flag);
      expect(r.code, r.stderr).toBe(0);
      expect(r.stdout).toMatch(new RegExp(`^usage:\\n  chairfit ${command}`));
      expect(r.stdout).toMatch(/^options:$/m);
      expect(r.stdout).toMatch(/-h, --help/);
    }
  });

  it('refuses a misspelt flag with exit 2, naming the nearest', () => {
    const r = chairfit(command, '--hlep');
    expect(oneErrorLine(r, expect)).toBe(`chairfit: ${command}: unknown option --hlep (did you mean --help?)`);
  });
});

describe('flags', () => {
  it('--jsn (which once printed text silently) is refused, naming --json', () => {
    const r = chairfit('chair', join(dir, 'stool.glb'), '--jsn');
    expect(oneErrorLine(r, expect)).toBe('chairfit: chair: unknown option --jsn (did you mean --json?)');
  });

  it('a flag of another command is refused too, naming the nearest of this one', () => {
    const line = oneErrorLine(chairfit('fit', '--chair', join(dir, 'stool.glb'), '--family', 'f.json'), expect);
    expect(line).toMatch(/^chairfit: fit: unknown option --family \(did you mean --[a-z-]+\?\)$/);
  });

  it('--flag=value is the same as --flag value', () => {
    const a = chairfit('fit', `--chair=${join(dir, 'stool.glb')}`, '--sex=female', '--stature-cm=163', '--mass-kg=60', '--material=wood', '--json');
    const b = chairfit('fit', '--chair', join(dir, 'stool.glb'), '--sex', 'female', '--stature-cm', '163', '--mass-kg', '60', '--material', 'wood', '--json');
    expect(a.code, a.stderr).toBe(0);
    expect(b.code, b.stderr).toBe(0);
    const strip = (j) => { const o = JSON.parse(j); delete o.timings_ms; delete o.chair.timings_ms; delete o.avatar.timings_ms; delete o.pose.steps; return o; };
    expect(strip(a.stdout)).toEqual(strip(b.stdout));
  });

  it('a missing value, a value for a switch and an unexpected argument: exit 2, one line', () => {
    expect(oneErrorLine(chairfit('fit', '--chair'), expect)).toMatch(/--chair needs a value/);
    expect(oneErrorLine(chairfit('chair', join(dir, 'stool.glb'), '--json=yes'), expect)).toMatch(/--json takes no value/);
    expect(oneErrorLine(chairfit('fit', 'stool.glb'), expect)).toMatch(/unexpected argument 'stool\.glb'/);
    expect(oneErrorLine(chairfit('chair', 'a.glb', 'b.glb'), expect)).toMatch(/unexpected argument 'b\.glb'/);
  });

  it('-o is --out for avatar', () => {
    const out = join(dir, 'body.glb');
    const r = chairfit('avatar', '--sex', 'male', '--stature-cm', '175', '--mass-kg', '80', '-o', out);
    expect(r.code, r.stderr).toBe(0);
    expect(readFileSync(out).readUInt32LE(0)).toBe(0x46546c67);
  });
});
