// npm run bench:long: the long runs kept out of npm test, timed end to end through the command line:
//   batch        the demo catalogue (10 chairs) x 20 ANSUR II bodies (seed 1) = 200 jobs, `chairfit batch` at
//                --workers 2, every result checked ok
//   accommodate  `chairfit accommodate office.glb --sample 200 --seed 1` (half women, half men)
// One JSON line each: {name, jobs | sample, workers, seconds, per_min, ...}.
//   node scripts/long-runs.mjs [--workers 2] [--only batch|accommodate]
import { mkdtempSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { ROOT } from './lib.mjs';
import { sampleBodies } from '../lib/population.js';

const arg = (name, dflt) => { const i = process.argv.indexOf(`--${name}`); return i > 0 ? process.argv[i + 1] : dflt; };
const WORKERS = Number(arg('workers', 2));
const ONLY = arg('only', null);
const CLI = join(ROOT, 'cli', 'chairfit.mjs');
const dir = mkdtempSync(join(tmpdir(), 'chairfit-long-'));
const emit = (o) => console.log(JSON.stringify(o));

function timed(args) {
  const t0 = performance.now();
  const r = spawnSync(process.execPath, [CLI, ...args], { cwd: ROOT, encoding: 'utf8', maxBuffer: 1 << 30 });
  const seconds = (performance.now() - t0) / 1000;
  if (r.status !== 0) throw new Error(`chairfit ${args.join(' ')}: exit ${r.status}: ${r.stderr}`);
  return { seconds, stdout: r.stdout };
}

if (!ONLY || ONLY === 'batch') {
  const populations = JSON.parse(readFileSync(join(ROOT, 'data', 'populations.json'), 'utf8'));
  const bodies = sampleBodies(populations, 'ansur', 20, 1).map((b, i) => ({ name: `ansur-${i}`, ...b }));
  const bodiesFile = join(dir, 'bodies.json');
  writeFileSync(bodiesFile, JSON.stringify(bodies));
  const { seconds, stdout } = timed(['batch', '--chairs', 'public/catalogue', '--bodies', bodiesFile, '--workers', String(WORKERS)]);
  const results = stdout.trim().split('\n').map((l) => JSON.parse(l));
  emit({ name: 'long-batch', jobs: results.length, ok: results.filter((r) => r.ok).length, workers: WORKERS,
    seconds: +seconds.toFixed(1), jobs_per_min: +((results.length / seconds) * 60).toFixed(1) });
}

if (!ONLY || ONLY === 'accommodate') {
  const { seconds, stdout } = timed(['accommodate', 'public/catalogue/office.glb', '--sample', '200', '--seed', '1', '--workers', String(WORKERS), '--json']);
  const r = JSON.parse(stdout);
  emit({ name: 'long-accommodate', chair: 'office.glb', population: r.population, sample: r.sample, fitted: r.fitted, workers: WORKERS,
    seconds: +seconds.toFixed(1), bodies_per_min: +((r.sample / seconds) * 60).toFixed(1), accommodated: r.accommodated,
    statureRange_m: r.statureRange_m, items: r.items });
}
