// `chairfit fit` pressure and scores, `--material`, `--pressure-map`, `chairfit rank` (one body on many
// chairs, a family on one chair) and `chairfit kendall`: names fixed by the issue, bad input
// exits 2 with one line.
import { describe, it, expect, beforeAll } from 'vitest';
import { mkdtempSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { chairfit, ROOT } from './support/cli.js';
import { loadChairfitNode } from '../../wasm/js/node.js';
import { unpackGlb, packGlb } from '../unit/support/glb.js';

const MAN = ['--sex', 'male', '--stature-cm', '175.6', '--mass-kg', '85.5'];


let dir;
beforeAll(async () => {
  dir = mkdtempSync(join(tmpdir(), 'chairfit-rating-'));
  const core = await loadChairfitNode();
  for (const kind of ['office', 'dining', 'stool'])
    writeFileSync(join(dir, `${kind}.glb`), core.generateChair(core.defaultChairDesign(kind)).glb);
});

describe('chairfit fit: pressure and scores', () => {
  it('adds the fixed pressure and scores names, and writes the pressure maps', () => {
    const map = join(dir, 'map.json');
    const r = chairfit('fit', '--chair', join(dir, 'office.glb'), ...MAN, '--material', 'medium-foam', '--pressure-map', map, '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    for (const k of ['seatPeak_kPa', 'seatMean_kPa', 'backPeak_kPa', 'backMean_kPa', 'seatContact_m2', 'backContact_m2'])
      expect(typeof j.pressure[k], k).toBe('number');
    expect(j.pressure.material).toBe('medium-foam');
    expect(j.pressure.seatPeak_kPa).toBeGreaterThan(j.pressure.seatMean_kPa);
    const s = j.scores;
    // E is eq. (7) of the printed terms (to their one-decimal rounding), and the verdict the paper's band of E.
    expect(s.totalBeforeLimits).toBeCloseTo(0.5 * s.position + 0.25 * s.pressure + 0.25 * s.support, 0);
    const band = s.total >= 80 ? 'excellent' : s.total >= 60 ? 'good' : s.total >= 40 ? 'fair' : s.total >= 20 ? 'poor' : 'bad';
    expect(s.verdict).toBe(band);
    expect(s.pressureRated).toBe(true);
    expect(Object.keys(s.paper)).toEqual(expect.arrayContaining(['position', 'pressure', 'support', 'Pc', 'deltaP', 'bodySupportArea_m2']));
    expect(Object.keys(s.seated)).toEqual(expect.arrayContaining(['feet', 'feetAboveFloor_m', 'onSeatPan', 'legsAlongSeat']));
    expect(s.units).toBe('metric');
    expect(s.checklist.length).toBe(10);
    for (const item of s.checklist) {
      expect(Object.keys(item)).toEqual(expect.arrayContaining(['id', 'score', 'body', 'chair', 'target', 'source', 'message']));
      expect([20, 10, -10]).toContain(item.score);
    }
    const m = JSON.parse(readFileSync(map, 'utf8'));
    expect(m.units).toBe('kPa');
    expect(m.chair.positions.length).toBe(3 * m.chair.vertexPressure_kPa.length);
    expect(m.body.vertexPressure_kPa.length).toBe(j.avatar.vertices);
    expect(Math.max(...m.chair.vertexPressure_kPa)).toBeGreaterThan(1);
  });

  it('a wooden seat concentrates the pressure: higher peak than medium foam', () => {
    const foam = JSON.parse(chairfit('fit', '--chair', join(dir, 'office.glb'), ...MAN, '--material', 'medium-foam', '--json').stdout);
    const wood = JSON.parse(chairfit('fit', '--chair', join(dir, 'office.glb'), ...MAN, '--material', 'wood', '--json').stdout);
    expect(wood.pressure.seatPeak_kPa).toBeGreaterThan(foam.pressure.seatPeak_kPa);
    expect(wood.pressure.seatContact_m2).toBeLessThan(foam.pressure.seatContact_m2);
  });

  it('an unknown material: exit 2 and one line naming the presets', () => {
    const r = chairfit('fit', '--chair', join(dir, 'office.glb'), ...MAN, '--material', 'marshmallow');
    expect(r.code).toBe(2);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toMatch(/medium-foam/);
  });
});

describe('chairfit fit --units', () => {
  it('says the rating in inches with --units imperial, the same scores and numbers; a bad value exits 2', () => {
    const metric = JSON.parse(chairfit('fit', '--chair', join(dir, 'dining.glb'), ...MAN, '--json').stdout);
    const r = chairfit('fit', '--chair', join(dir, 'dining.glb'), ...MAN, '--units', 'imperial', '--json');
    expect(r.code, r.stderr).toBe(0);
    const imperial = JSON.parse(r.stdout);
    expect(imperial.scores.units).toBe('imperial');
    expect(imperial.scores.total).toBe(metric.scores.total);
    imperial.scores.checklist.forEach((item, i) => {
      expect(item.score).toBe(metric.scores.checklist[i].score);
      expect(item.chair).toBe(metric.scores.checklist[i].chair);
      expect(item.message).not.toMatch(/ cm\b/);
    });
    const miss = metric.scores.checklist.find((i) => / \d+ cm /.test(i.message));
    if (miss) expect(imperial.scores.checklist.find((i) => i.id === miss.id).message).toMatch(/ \d+(\.\d)? in /);
    const text = chairfit('fit', '--chair', join(dir, 'dining.glb'), ...MAN, '--units', 'imperial');
    expect(text.code).toBe(0);
    expect(text.stdout).toMatch(/score \d+ \((excellent|good|fair|poor|bad)\)/);
    const bad = chairfit('fit', '--chair', join(dir, 'dining.glb'), ...MAN, '--units', 'furlongs');
    expect(bad.code).toBe(2);
    expect(bad.stderr.trim().split('\n')).toHaveLength(1);
    expect(bad.stderr).toMatch(/--units must be metric or imperial/);
  });
});

describe('chairfit rank and kendall', () => {
  it('ranks chairs for one body, best first, and compares two rankings', () => {
    const chairs = ['office', 'dining', 'stool'].map((k) => join(dir, `${k}.glb`));
    const a = chairfit('rank', ...MAN, ...chairs, '--json');
    expect(a.code, a.stderr).toBe(0);
    const ra = JSON.parse(a.stdout);
    expect(ra.ranking).toHaveLength(3);
    for (let i = 1; i < 3; i++) expect(ra.ranking[i - 1].total).toBeGreaterThanOrEqual(ra.ranking[i].total);
    const text = chairfit('rank', ...MAN, ...chairs, '--top', '2');
    expect(text.code).toBe(0);
    expect(text.stdout.trim().split('\n')).toHaveLength(4);  // title, header, two rows
    const b = chairfit('rank', '--sex', 'female', '--stature-cm', '152.5', '--mass-kg', '53', ...chairs, '--json');
    writeFileSync(join(dir, 'a.json'), a.stdout);
    writeFileSync(join(dir, 'b.json'), b.stdout);
    const k = chairfit('kendall', join(dir, 'a.json'), join(dir, 'b.json'), '--json');
    expect(k.code, k.stderr).toBe(0);
    const tau = JSON.parse(k.stdout);
    expect(tau.items).toBe(3);
    // Kendall's tau-b of the two rankings' totals, by hand: the three pairs' concordance.
    const ta = ra.ranking, tb = JSON.parse(b.stdout).ranking;
    const of = (rows, name) => rows.find((r) => r.name === name).total;
    let c = 0, d = 0, tx = 0, ty = 0;
    for (let i = 0; i < 3; i++) for (let j = i + 1; j < 3; j++) {
      const x = of(ta, chairs[i]) - of(ta, chairs[j]), y = of(tb, chairs[i]) - of(tb, chairs[j]);
      if (x === 0 && y === 0) continue;
      if (x === 0) tx++; else if (y === 0) ty++; else if (x * y > 0) c++; else d++;
    }
    expect(tau.tau).toBeCloseTo((c - d) / Math.sqrt((c + d + tx) * (c + d + ty)), 9);
    const self = JSON.parse(chairfit('kendall', join(dir, 'a.json'), join(dir, 'a.json'), '--json').stdout);
    expect(self.tau).toBeCloseTo(1, 9);
  });

  it('ranks a chair without a seat, and a missing file, last with their reasons instead of stopping', () => {
    const { json, bin } = unpackGlb(readFileSync(join(dir, 'dining.glb')));
    const leg = json.nodes.findIndex((n) => /leg/.test(n.name || ''));
    json.scenes[0].nodes = [leg >= 0 ? leg : 0];
    for (const n of json.nodes) delete n.children;
    const pole = join(dir, 'pole.glb');
    writeFileSync(pole, packGlb(json, bin));
    const missing = join(dir, 'missing.glb');
    const r = chairfit('rank', ...MAN, pole, join(dir, 'stool.glb'), missing, '--json');
    expect(r.code, r.stderr).toBe(0);
    const rows = JSON.parse(r.stdout).ranking;
    expect(rows.map((x) => x.name)).toEqual([join(dir, 'stool.glb'), pole, missing]);
    expect(rows[0].total).toBeGreaterThan(0);
    expect(rows[1]).toMatchObject({ total: null, error: { code: 'no-seat' } });
    expect(rows[1].error.message).toMatch(/pole\.glb: .*sit on/);
    expect(rows[2]).toMatchObject({ total: null, error: { code: 'file-not-found' } });
    // Nothing that can be fitted: exit 2 with the first reason.
    const none = chairfit('rank', ...MAN, pole, missing);
    expect(none.code).toBe(2);
    expect(none.stderr.trim().split('\n')).toHaveLength(1);
    expect(none.stderr).toMatch(/pole\.glb: .*sit on/);
  });

  it('ranks a family on one chair', () => {
    const family = join(dir, 'family.json');
    writeFileSync(family, JSON.stringify([
      { name: 'Anna', sex: 'female', stature_cm: 158, mass_kg: 55 },
      { name: 'Ben', sex: 'male', stature_cm: 188, mass_kg: 95 },
    ]));
    const r = chairfit('rank', '--chair', join(dir, 'dining.glb'), '--family', family, '--json');
    expect(r.code, r.stderr).toBe(0);
    const j = JSON.parse(r.stdout);
    expect(j.ranking.map((x) => x.name).sort()).toEqual(['Anna', 'Ben']);
    const bad = join(dir, 'bad-family.json');
    writeFileSync(bad, JSON.stringify([{ name: 'Cy', sex: 'other', stature_cm: 170, mass_kg: 70 }]));
    const e = chairfit('rank', '--chair', join(dir, 'dining.glb'), '--family', bad);
    expect(e.code).toBe(2);
    expect(e.stderr).toMatch(/Cy.*sex/);
  });
});
