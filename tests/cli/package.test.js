// chairfit as a library: `npm pack`, the tarball installed into an empty folder with npm --offline (its runtime
// dependencies are bundled in it), then a store's script fits a chair from there through the package's
// exports, the installed `chairfit` command runs, and TypeScript checks a caller against the package's types.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync, readdirSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, ROOT } from './support/cli.js';
import { loadChairfitNode } from '../../wasm/js/node.js';

let app;
const run = (cmd, args, cwd) => spawnSync(cmd, args, { cwd, encoding: 'utf8', timeout: 300000, env: { ...process.env, npm_config_update_notifier: 'false' } });

beforeAll(async () => {
  const dir = mkdtempSync(join(tmpdir(), 'chairfit-package-'));
  const pack = run('npm', ['pack', '--pack-destination', dir, '--silent'], ROOT);
  expect(pack.status, pack.stderr).toBe(0);
  const tarball = readdirSync(dir).find((f) => f.endsWith('.tgz'));
  expect(tarball).toBeTruthy();
  app = join(dir, 'shop');
  run('mkdir', [app]);
  writeFileSync(join(app, 'package.json'), JSON.stringify({ name: 'shop', version: '1.0.0', private: true, type: 'module' }));
  const install = run('npm', ['install', '--offline', '--no-audit', '--no-fund', join(dir, tarball)], app);
  expect(install.status, install.stderr).toBe(0);
  const core = await loadChairfitNode();
  writeFileSync(join(app, 'stool.glb'), core.generateChair(core.defaultChairDesign('stool')).glb);
});

describe('the packed library', () => {
  it('fits and analyses a chair from an empty folder, as chairfit fit does', () => {
    writeFileSync(join(app, 'fit.mjs'), `
      import { readFileSync } from 'node:fs';
      import { fit, analyse, rank, batch } from 'chairfit';
      const body = { sex: 'female', stature_m: 1.63, mass_kg: 60 };
      const report = await fit({ chair: 'stool.glb', body, material: 'medium-foam' });
      const fromBytes = await analyse({ bytes: readFileSync('stool.glb'), fileName: 'upload.glb' });
      const ranking = await rank({ chairs: ['stool.glb', 'none.glb'], body });
      const results = await batch([{ id: 1, chair: 'stool.glb', body, material: 'medium-foam' }], { workers: 1 });
      console.log(JSON.stringify({ scores: report.scores, seats: fromBytes.seats.length, file: fromBytes.file,
        ranking: ranking.map((r) => [r.name, r.error?.code ?? null]), batch: results[0].scores }));
    `);
    const r = run(process.execPath, ['fit.mjs'], app);
    expect(r.status, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout);
    const cli = chairfit('fit', '--chair', 'stool.glb', '--sex', 'female', '--stature-cm', '163', '--mass-kg', '60', '--material', 'medium-foam', '--json', { cwd: app });
    expect(cli.code, cli.stderr).toBe(0);
    expect(out.scores).toEqual(JSON.parse(cli.stdout).scores);
    expect(out.batch).toEqual(out.scores);
    expect(out.seats).toBe(1);
    expect(out.file).toBe('upload.glb');
    expect(out.ranking).toEqual([['stool.glb', null], ['none.glb', 'file-not-found']]);
  });

  it('installs the chairfit command', () => {
    const r = run(join(app, 'node_modules', '.bin', 'chairfit'), ['--version'], app);
    expect(r.status, r.stderr).toBe(0);
    expect(r.stdout.trim()).toBe(JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8')).version);
  });

  it('has types a TypeScript caller checks against', () => {
    writeFileSync(join(app, 'caller.ts'), `
      import { fit, batch, ChairfitError, type FitResult, type JobResult } from 'chairfit';
      async function main(): Promise<number> {
        const r: FitResult = await fit({ chair: 'stool.glb', body: { sex: 'male', stature_m: 1.8, mass_kg: 80 }, seat: 0 });
        const results: JobResult[] = await batch([{ id: 'a', chair: 'stool.glb', avatar: 'me.glb' }]);
        try { await fit({ chair: 'x.glb', avatar: 'me.glb', stature_m: 1.7 }); } catch (e) { if (e instanceof ChairfitError) return e.code.length; }
        return r.pose.iterations + results.length;
      }
      void main;
    `);
    writeFileSync(join(app, 'bad.ts'), `
      import { fit } from 'chairfit';
      void fit({ chair: 'stool.glb', body: { sex: 'other', stature_m: 1.8, mass_kg: 80 } });
    `);
    const tsc = join(ROOT, 'node_modules', 'typescript', 'bin', 'tsc');
    const flags = ['--noEmit', '--strict', '--module', 'nodenext', '--moduleResolution', 'nodenext', '--target', 'es2022', '--skipLibCheck', 'false'];
    const good = run(process.execPath, [tsc, ...flags, 'caller.ts'], app);
    expect(good.status, good.stdout).toBe(0);
    const bad = run(process.execPath, [tsc, ...flags, 'bad.ts'], app);
    expect(bad.status).not.toBe(0);
    expect(bad.stdout).toMatch(/"other"/);
  });
});
