// `chairfit batch`: results equal single `chairfit fit` runs of the same jobs (apart from timings), in any
// order; a bad job (not JSON, a missing or out-of-root file, an unknown field) is an ok: false line and the
// others finish; --resume skips the ids already written (mending a line cut short); --shard i/N splits the
// jobs without overlap; --chairs DIR --bodies bodies.json makes the full matrix.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, mkdirSync, writeFileSync, readFileSync, openSync, closeSync, existsSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, CLI } from './support/cli.js';
import { loadChairfitWithBodies } from '../../wasm/js/node.js';

let root;
const GOOD = [
  { id: 'stool-f', chair: 'chairs/stool.glb', body: { sex: 'female', stature_m: 1.625, mass_kg: 61 } },
  { id: 7, chair: 'chairs/dining.glb', body: { sex: 'male', stature_m: 1.81, mass_kg: 88, age_years: 40 }, material: 'wood', seat: 0 },
  { id: 'dining-avatar', chair: 'chairs/dining.glb', avatar: 'bodies/me.glb' },
];
const BAD = [
  ['{"id": "cut', 'bad-job'],
  [JSON.stringify({ id: 'missing', chair: 'chairs/none.glb', body: GOOD[0].body }), 'file-not-found'],
  [JSON.stringify({ id: 'escape', chair: '../outside.glb', body: GOOD[0].body }), 'outside-root'],
  [JSON.stringify({ id: 'typo', chair: 'chairs/stool.glb', body: GOOD[0].body, matrial: 'wood' }), 'bad-job'],
];

function lines(text) {
  return text.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
}

/** The fit flags for one good job: what a user would type for the same fit. */
function fitArgs(job) {
  const a = ['fit', '--chair', job.chair, '--json'];
  if (job.body) {
    a.push('--sex', job.body.sex, `--stature-cm=${job.body.stature_m * 100}`, `--mass-kg=${job.body.mass_kg}`);
    if (job.body.age_years) a.push('--age', String(job.body.age_years));
  } else a.push('--avatar', job.avatar);
  if (job.material) a.push('--material', job.material);
  if (job.seat !== undefined) a.push('--seat', String(job.seat));
  return a;
}

beforeAll(async () => {
  root = mkdtempSync(join(tmpdir(), 'chairfit-batch-'));
  mkdirSync(join(root, 'chairs'));
  mkdirSync(join(root, 'bodies'));
  const core = await loadChairfitWithBodies();
  for (const kind of ['stool', 'dining']) writeFileSync(join(root, 'chairs', `${kind}.glb`), core.generateChair(core.defaultChairDesign(kind)).glb);
  writeFileSync(join(root, 'bodies', 'me.glb'), core.buildBody({ sex: 'female', stature_m: 1.7, mass_kg: 70 }).glb);
  writeFileSync(join(root, 'jobs.ndjson'), [...GOOD.map((j) => JSON.stringify(j)), ...BAD.map(([l]) => l), ''].join('\n'));
});

describe('chairfit batch', () => {
  let results;
  it('runs every job on two workers, a bad job as ok: false, and nothing on stderr when it is not a terminal', () => {
    const r = chairfit('batch', 'jobs.ndjson', '--workers', '2', { cwd: root });
    expect(r.code, r.stderr).toBe(0);
    expect(r.stderr).toBe('');
    results = lines(r.stdout);
    expect(results).toHaveLength(GOOD.length + BAD.length);
    for (const job of GOOD) {
      const res = results.find((x) => x.id === job.id);
      expect(res?.ok, JSON.stringify(res?.error)).toBe(true);
      expect(Object.keys(res).sort()).toEqual(['id', 'ok', 'pose', 'pressure', 'scores']);
    }
    expect(results.find((x) => x.id === 'line 4')).toMatchObject({ ok: false, error: { code: 'bad-job' } });
    for (const [l, code] of BAD.slice(1)) {
      const res = results.find((x) => x.id === JSON.parse(l).id);
      expect(res, l).toMatchObject({ ok: false, error: { code } });
      expect(res.error.message.split('\n')).toHaveLength(1);
    }
    expect(results.find((x) => x.id === 'typo').error.message).toMatch(/"matrial" \(did you mean "material"\?\)/);
  });

  it('gives exactly what chairfit fit gives for the same jobs (apart from timings)', () => {
    for (const job of GOOD) {
      const r = chairfit(...fitArgs(job), { cwd: root });
      expect(r.code, r.stderr).toBe(0);
      const fit = JSON.parse(r.stdout);
      const res = results.find((x) => x.id === job.id);
      expect(res.scores, `${job.id} scores`).toEqual(fit.scores);
      expect(res.pressure, `${job.id} pressure`).toEqual(fit.pressure);
      const { steps, ...pose } = fit.pose;
      expect(steps.length).toBeGreaterThan(0);
      expect(res.pose, `${job.id} pose`).toEqual(pose);
    }
  });

  it('--resume skips the ids already written, after mending a last line cut short', () => {
    const out = join(root, 'out.ndjson');
    const first = results.filter((x) => x.ok).slice(0, 2).map((x) => JSON.stringify(x));
    writeFileSync(out, `${first[0]}\n${first[1].slice(0, 40)}`);  // the second line was being written when the run stopped
    const fd = openSync(out, 'a');
    const r = spawnSync(process.execPath, [CLI, 'batch', 'jobs.ndjson', '--resume', 'out.ndjson', '--workers', '2'],
      { cwd: root, stdio: ['ignore', fd, 'pipe'], encoding: 'utf8', timeout: 600000 });
    closeSync(fd);
    expect(r.status, r.stderr).toBe(0);
    const all = readFileSync(out, 'utf8').split('\n').filter(Boolean);
    const parsed = all.flatMap((l) => { try { return [JSON.parse(l)]; } catch { return []; } });
    expect(all.length - parsed.length).toBe(1);  // only the cut line is not JSON
    const ids = parsed.map((x) => x.id);
    expect(new Set(ids).size).toBe(ids.length);
    expect(ids.sort()).toEqual(results.map((x) => x.id).sort());
  });

  it('--shard 1/3, 2/3 and 3/3 split the jobs without overlap', () => {
    // Jobs that fail at once (no such chair): the shards are about which ids run, not the fits.
    const ids = Array.from({ length: 12 }, (_, i) => `shard-job-${i}`);
    writeFileSync(join(root, 'shards.ndjson'), ids.map((id) => JSON.stringify({ id, chair: 'none.glb', body: GOOD[0].body })).join('\n'));
    const shards = ['1/3', '2/3', '3/3'].map((s) => lines(chairfit('batch', 'shards.ndjson', `--shard=${s}`, { cwd: root }).stdout).map((x) => x.id));
    expect(shards.flat().sort()).toEqual([...ids].sort());         // every id once
    for (const s of shards) expect(s.length).toBeGreaterThan(0);
    expect(chairfit('batch', 'jobs.ndjson', '--shard', '3/2', { cwd: root }).code).toBe(2);
  });

  it.skipIf(!existsSync('/usr/bin/script'))('shows progress (count, rate, time left) on stderr when it is a terminal', () => {
    // util-linux script(1) gives the command a terminal; stdout goes to a file, so the terminal sees stderr alone.
    writeFileSync(join(root, 'one.ndjson'), JSON.stringify(GOOD[0]) + '\n');
    const r = spawnSync('/usr/bin/script', ['-qec', `${process.execPath} ${CLI} batch one.ndjson --workers 1 > progress-out.ndjson`, '/dev/null'],
      { cwd: root, encoding: 'utf8', timeout: 600000 });
    expect(r.status, r.stdout).toBe(0);
    expect(r.stdout).toMatch(/1\/1 jobs, [\d.]+\/(s|min)/);
    expect(r.stdout).toMatch(/1 job in \d+ s/);
    expect(lines(readFileSync(join(root, 'progress-out.ndjson'), 'utf8'))).toHaveLength(1);
  });

  it('--chairs DIR --bodies bodies.json is every chair times every body', () => {
    writeFileSync(join(root, 'bodies.json'), JSON.stringify([
      { name: 'small', sex: 'female', stature_m: 1.52, mass_kg: 50 },
      { name: 'me', avatar: 'bodies/me.glb' },
    ]));
    const r = chairfit('batch', '--chairs', 'chairs', '--bodies', 'bodies.json', '--material', 'wood', { cwd: root });
    expect(r.code, r.stderr).toBe(0);
    const ids = lines(r.stdout).map((x) => x.id).sort();
    expect(ids).toEqual(['chairs/dining.glb|me', 'chairs/dining.glb|small', 'chairs/stool.glb|me', 'chairs/stool.glb|small']);
    // --material reaches every job (the core reports wood, plastic and metal as one rigid material).
    expect(lines(r.stdout).map((x) => x.ok && x.pressure.material)).toEqual(['rigid', 'rigid', 'rigid', 'rigid']);
  });
});
