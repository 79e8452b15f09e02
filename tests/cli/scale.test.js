// The CLI's --scale and --real-seat-height-cm (cli/common.mjs, the fit, rank and chair commands), as processes: a chair that looks drawn
// at another scale is refused by `fit` and `rank` with one line naming the flags and the factor, fitted
// at the scale asked for, and only reported by `chair`. On a generated dining chair exported 1.5x too big
// (as game assets are) and on the corpus's game-scale and near-real-scale chairs.
import { describe, it, expect, beforeAll } from 'vitest';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { unpackGlb, packGlb } from '../unit/support/glb.js';

const ROOT = fileURLToPath(new URL('../..', import.meta.url));
const CLI = join(ROOT, 'cli', 'chairfit.mjs');
const CORPUS = join(ROOT, '..', 'shared', 'corpus', 'chairs');
const HAVE_CORPUS = existsSync(join(CORPUS, 'kenney_chair.glb'));
const BODY = ['--sex', 'male', '--stature-cm', '175.6', '--mass-kg', '85.5'];

function chairfit(...args) {
  const r = spawnSync(process.execPath, [CLI, ...args], { encoding: 'utf8', timeout: 120000 });
  return { code: r.status, stdout: r.stdout, stderr: r.stderr };
}

/** A refusal: exit 2, nothing on stdout, exactly one line on stderr. */
function expectOneLineRefusal(r) {
  expect(r.code, r.stdout).toBe(2);
  expect(r.stdout).toBe('');
  expect(r.stderr.trim().split('\n')).toHaveLength(1);
  return r.stderr.trim();
}

let dir, big, real, design;
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-scale-'));
  const core = await loadChairfitNode();
  const dining = core.generateChair(core.defaultChairDesign('dining'), { labelled: false });
  design = dining.expected;
  real = join(dir, 'dining.glb');
  writeFileSync(real, dining.glb);
  // The same chair under one root node scaled 1.5x.
  const { json, bin } = unpackGlb(dining.glb);
  json.nodes.push({ name: 'game', scale: [1.5, 1.5, 1.5], children: json.scenes[0].nodes });
  json.scenes[0].nodes = [json.nodes.length - 1];
  big = join(dir, 'dining-1.5x.glb');
  writeFileSync(big, packGlb(json, bin));
});

describe('a chair drawn 1.5x too big', () => {
  it('chairfit chair reports the warning and the scale it measured at, and analyses it as drawn', () => {
    const r = chairfit('chair', big, '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    const w = j.warnings.find((x) => x.code === 'suspectScale');
    expect(w).toBeDefined();
    expect(w.suggestedFactor).toBeCloseTo(1 / 1.5, 1);
    expect(j.scale).toEqual({ factor: 1, from: 'as-drawn', seatHeightAsDrawn_m: j.seats[0].designParameters.seatHeight_m });
    expect(j.seats[0].designParameters.seatHeight_m).toBeCloseTo(1.5 * design.seatHeight_m, 1);
    const text = chairfit('chair', big);
    expect(text.stdout).toMatch(/suggested scale factor 0\.\d+ \(--scale auto\)/);
  });

  it('fit and rank refuse it with one line naming the flags and the factor', () => {
    const fit = expectOneLineRefusal(chairfit('fit', '--chair', big, ...BODY, '--json'));
    expect(fit).toMatch(/dining-1\.5x\.glb/);
    expect(fit).toMatch(/suggested scale factor 0\.6\d/);
    expect(fit).toMatch(/--scale auto/);
    expect(fit).toMatch(/--real-seat-height-cm N/);
    const rank = expectOneLineRefusal(chairfit('rank', ...BODY, big, real));
    expect(rank).toMatch(/dining-1\.5x\.glb.*--scale auto/);
  });

  it('chairfit chair --scale F measures the chair at that scale, with no warning left', () => {
    const r = chairfit('chair', big, '--json', '--scale', String(1 / 1.5));
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.scale.from).toBe('factor');
    expect(j.scale.factor).toBeCloseTo(1 / 1.5, 4);
    expect(j.warnings.filter((x) => x.code === 'suspectScale')).toEqual([]);
    const p = j.seats[0].designParameters;
    expect(Math.abs(p.seatHeight_m - design.seatHeight_m)).toBeLessThan(0.01);
    expect(Math.abs(p.seatDepth_m - design.seatDepth_m)).toBeLessThan(0.01);
    expect(Math.abs(p.seatWidth_m - design.seatWidth_m)).toBeLessThan(0.01);
  });

  it('fit --real-seat-height-cm seats the body on the chair at that seat height', () => {
    const r = chairfit('fit', '--chair', big, ...BODY, '--real-seat-height-cm', String(design.seatHeight_m * 100), '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.chair.scale.from).toBe('real-seat-height');
    expect(j.chair.scale.factor).toBeCloseTo(1 / 1.5, 2);
    expect(Math.abs(j.chair.seats[0].designParameters.seatHeight_m - design.seatHeight_m)).toBeLessThan(0.005);
    // The body sits on the seat at 0.46 m, not on the 0.69 m seat as drawn.
    const pelvisY = j.pose.joints.pelvis[1];
    expect(pelvisY).toBeGreaterThan(design.seatHeight_m);
    expect(pelvisY).toBeLessThan(design.seatHeight_m + 0.2);
  });

  it('rank --scale auto ranks both chairs, the real one left as it is', () => {
    const r = chairfit('rank', ...BODY, '--scale', 'auto', '--json', real, big);
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.ranking).toHaveLength(2);
    for (const row of j.ranking) expect(row.total).toBeGreaterThan(0);
  });

  it('bad scale options are refused by name', () => {
    expect(expectOneLineRefusal(chairfit('fit', '--chair', big, ...BODY, '--scale', '0'))).toMatch(/--scale must be auto or a positive number/);
    expect(expectOneLineRefusal(chairfit('chair', big, '--scale', 'big'))).toMatch(/--scale must be auto or a positive number, not 'big'/);
    expect(expectOneLineRefusal(chairfit('chair', big, '--scale', 'auto', '--real-seat-height-cm', '45'))).toMatch(/not both/);
    expect(expectOneLineRefusal(chairfit('chair', big, '--real-seat-height-cm', '4600'))).toMatch(/real seat height must be from 10 to 150 cm/);
    expect(expectOneLineRefusal(chairfit('rank', ...BODY, '--real-seat-height-cm', '45', real, big))).toMatch(/--scale auto or --scale F/);
  });
});

describe('a chair at real scale', () => {
  it('is fitted as drawn without a scale option, and --scale auto leaves it as drawn', () => {
    const j = JSON.parse(chairfit('chair', real, '--json', '--scale', 'auto').stdout);
    expect(j.scale.factor).toBe(1);
    expect(j.scale.from).toBe('auto');
    expect(j.warnings).toEqual([]);
  });
});

describe.skipIf(!HAVE_CORPUS)('corpus chairs (../shared/corpus)', () => {
  it('a Kenney (game-scale) chair is refused as drawn and fitted with --scale auto', () => {
    const f = join(CORPUS, 'kenney_chair.glb');
    expect(expectOneLineRefusal(chairfit('fit', '--chair', f, ...BODY))).toMatch(/kenney_chair\.glb: .*game scale \(suggested scale factor 0\.\d+\); give --scale auto/);
    const r = chairfit('fit', '--chair', f, ...BODY, '--scale', 'auto', '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.chair.scale.from).toBe('auto');
    expect(j.chair.scale.factor).toBeLessThan(0.8);
    const h = j.chair.seats[0].designParameters.seatHeight_m;
    expect(h).toBeCloseTo(j.chair.scale.seatHeightAsDrawn_m * j.chair.scale.factor, 2);
    expect(j.chair.warnings.filter((w) => w.code === 'suspectScale')).toEqual([]);
  });

  it('the KayKit chair (seat drawn near real height) is not flagged, so it is fitted as drawn', () => {
    const r = chairfit('fit', '--chair', join(CORPUS, 'kaykit', 'chair_A.gltf'), ...BODY, '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.chair.scale).toMatchObject({ factor: 1, from: 'as-drawn' });
    expect(j.chair.warnings.filter((w) => w.code === 'suspectScale')).toEqual([]);
  });

  it('the Kenney sofa at a stated real seat height keeps its seats and loses the warning', () => {
    const r = chairfit('chair', join(CORPUS, 'kenney_loungeSofa.glb'), '--real-seat-height-cm', '44', '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(Math.abs(j.seats[0].designParameters.seatHeight_m - 0.44)).toBeLessThan(0.005);
    expect([2, 3]).toContain(j.seatCount);  // 1.55 m of cushion at real size: 2 comfortably, 3 by width (the corpus table)
    expect(j.warnings.filter((w) => w.code === 'suspectScale')).toEqual([]);
  });
});
