// `chairfit accommodate`: a seeded sample of ANSUR II bodies on a chair. Its shares agree with the same bodies
// fitted one by one through `chairfit batch` (verdicts and checklist items counted here), the same seed gives
// the same answer, an adjustable seat is rated at each body's best setting (no body then fails the seat
// height on a wide range), and `chairfit fit --seat-height-range-cm` says the setting it rated.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, oneErrorLine, ROOT } from './support/cli.js';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { sampleBodies } from '../../lib/population.js';

const POPULATIONS = JSON.parse(readFileSync(join(ROOT, 'data', 'populations.json'), 'utf8'));
const SAMPLE = 4, SEED = 5;
let dir, plain;
const lines = (text) => text.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));

beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-accommodate-'));
  const core = await loadChairfitNode();
  writeFileSync(join(dir, 'office.glb'), core.generateChair(core.defaultChairDesign('office')).glb);
  const r = chairfit('accommodate', 'office.glb', '--population', 'ansur-women', '--sample', String(SAMPLE), '--seed', String(SEED), '--json', { cwd: dir });
  expect(r.code, r.stderr).toBe(0);
  plain = JSON.parse(r.stdout);
});

describe('chairfit accommodate', () => {
  it('reports the fixed names, and the shares of the same bodies fitted one by one', () => {
    expect(plain).toMatchObject({ population: 'ansur-women', sample: SAMPLE, seed: SEED, fitted: SAMPLE, notFitted: [] });
    const bodies = sampleBodies(POPULATIONS, 'ansur-women', SAMPLE, SEED);
    writeFileSync(join(dir, 'bodies.ndjson'), bodies.map((body, id) => JSON.stringify({ id, chair: 'office.glb', body })).join('\n'));
    const b = chairfit('batch', 'bodies.ndjson', { cwd: dir });
    expect(b.code, b.stderr).toBe(0);
    const results = lines(b.stdout).sort((x, y) => x.id - y.id);
    const good = results.filter((r) => ['good', 'excellent'].includes(r.scores.verdict));
    expect(plain.accommodated).toBeCloseTo(good.length / SAMPLE, 4);
    const ids = results[0].scores.checklist.map((i) => i.id);
    expect(Object.keys(plain.items).sort()).toEqual([...ids].sort());
    for (const id of ids) {
      const failing = results.filter((r) => r.scores.checklist.find((i) => i.id === id).score === -10).length;
      expect(plain.items[id], id).toBeCloseTo(failing / SAMPLE, 4);
    }
    const statures = good.map((r) => bodies[r.id].stature_m).sort((x, y) => x - y);
    expect(plain.statureRange_m).toEqual(statures.length ? [statures[0], statures.at(-1)] : null);
  });

  it('gives the same answer for the same seed', () => {
    const again = chairfit('accommodate', 'office.glb', '--population=ansur-women', `--sample=${SAMPLE}`, `--seed=${SEED}`, '--json', { cwd: dir });
    expect(JSON.parse(again.stdout)).toEqual(plain);
  });

  it('rates an adjustable seat at each body\'s best setting, and says which', () => {
    const r = chairfit('accommodate', 'office.glb', '--population', 'ansur-women', '--sample', String(SAMPLE), '--seed', String(SEED),
      '--seat-height-range-cm', '30-60', '--json', { cwd: dir });
    expect(r.code, r.stderr).toBe(0);
    const adj = JSON.parse(r.stdout);
    expect(adj.seatHeightRange_m).toEqual([0.3, 0.6]);
    expect(adj.items.seatHeight).toBe(0);
    expect(adj.settings_m.low).toBeGreaterThan(0.3);
    expect(adj.settings_m.high).toBeLessThan(0.6);
    const text = chairfit('accommodate', 'office.glb', '--population', 'ansur-women', '--sample', '1', '--seat-height-range-cm', '42-53', { cwd: dir });
    expect(text.code, text.stderr).toBe(0);
    expect(text.stdout).toMatch(/adjustable seat 42-53 cm, each body at its best setting: \d+-\d+ cm used/);
  });

  it('chairfit fit --seat-height-range-cm sits the body at its best setting and says so', () => {
    const r = chairfit('fit', '--chair', 'office.glb', '--sex', 'female', '--stature-cm', '152.5', '--mass-kg', '53', '--seat-height-range-cm', '35-55', '--json', { cwd: dir });
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.setting.range_m).toEqual([0.35, 0.55]);
    expect(j.chair.seats[0].designParameters.seatHeight_m).toBeCloseTo(j.setting.seatHeight_m, 3);
    expect(j.scores.checklist.find((i) => i.id === 'seatHeight').score).toBe(20);
    const text = chairfit('fit', '--chair', 'office.glb', '--sex', 'female', '--stature-cm', '152.5', '--mass-kg', '53', '--seat-height-range-cm', '35-55', { cwd: dir });
    expect(text.stdout).toMatch(/adjustable seat 35\.0-55\.0 cm, rated at \d+\.\d cm: the setting best for this body/);
  });

  it('refuses a bad range, an unknown population and a bad seed with exit 2 and one line', () => {
    expect(oneErrorLine(chairfit('accommodate', 'office.glb', '--seat-height-range-cm', '53-42', { cwd: dir }), expect)).toMatch(/LOW-HIGH in centimetres/);
    expect(oneErrorLine(chairfit('accommodate', 'office.glb', '--population', 'martians', { cwd: dir }), expect)).toMatch(/unknown population 'martians' \(ansur-women, ansur-men, ansur\)/);
    expect(oneErrorLine(chairfit('accommodate', 'office.glb', '--seed', 'x', { cwd: dir }), expect)).toMatch(/--seed must be a whole number/);
    expect(oneErrorLine(chairfit('accommodate', 'none.glb', '--sample', '2', { cwd: dir }), expect)).toMatch(/none\.glb: no such file/);
  });
});
