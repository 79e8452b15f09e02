// Populations (lib/population.js): seeded sampling from the ANSUR II summary (data/populations.json) and the
// accommodation summary of a set of fits, on hand-made reports with exact answers.
import { describe, it, expect } from 'vitest';
import { readFileSync } from 'node:fs';
import { sampleBodies, accommodationSummary, cholesky, POPULATION_VARIABLES } from '../../lib/population.js';

const DATA = JSON.parse(readFileSync(new URL('../../data/populations.json', import.meta.url), 'utf8'));

describe('sampleBodies', () => {
  it('gives the same bodies for the same seed, other bodies for another', () => {
    expect(sampleBodies(DATA, 'ansur', 20, 7)).toEqual(sampleBodies(DATA, 'ansur', 20, 7));
    expect(sampleBodies(DATA, 'ansur', 20, 8)).not.toEqual(sampleBodies(DATA, 'ansur', 20, 7));
  });

  it('splits ansur half and half, and the sexes of the one-sex populations', () => {
    const mixed = sampleBodies(DATA, 'ansur', 11, 1);
    expect(mixed.filter((b) => b.sex === 'female')).toHaveLength(6);
    expect(mixed.filter((b) => b.sex === 'male')).toHaveLength(5);
    expect(new Set(sampleBodies(DATA, 'ansur-women', 10, 1).map((b) => b.sex))).toEqual(new Set(['female']));
    expect(() => sampleBodies(DATA, 'martians', 10, 1)).toThrow(/unknown population 'martians' \(ansur-women, ansur-men, ansur\)/);
  });

  it("draws from the summary's distribution: sample means within 4 standard errors of its means", () => {
    const n = 20000;
    for (const [population, sex] of [['ansur-women', 'female'], ['ansur-men', 'male']]) {
      const s = DATA.sexes[sex];
      const bodies = sampleBodies(DATA, population, n, 11);
      const values = (j) => bodies.map((b) => (j === 1 ? Math.log(b.mass_kg) : b[POPULATION_VARIABLES[j]]));
      POPULATION_VARIABLES.forEach((name, j) => {
        const v = values(j);
        const mean = v.reduce((a, b) => a + b, 0) / n;
        const se = Math.sqrt(s.covariance[j][j] / n);
        expect(Math.abs(mean - s.mean[j]), `${sex} ${name}`).toBeLessThan(4 * se + 1e-4);  // + the 0.1 mm rounding
      });
    }
  });

  it('the committed Cholesky factors reproduce their covariances', () => {
    for (const s of Object.values(DATA.sexes)) {
      const L = s.cholesky;
      s.covariance.forEach((row, i) => row.forEach((c, j) => {
        const llt = L[i].reduce((sum, v, k) => sum + v * L[j][k], 0);
        expect(Math.abs(llt - c)).toBeLessThan(1e-5 * Math.max(1e-4, Math.abs(c)) + 1e-9);
      }));
      expect(cholesky([[4, 2], [2, 5]])).toEqual([[2, 0], [1, 2]]);
    }
  });
});

describe('accommodationSummary', () => {
  const report = (verdict, failing, setting) => ({
    scores: { verdict, checklist: ['seatHeight', 'seatDepth'].map((id) => ({ id, score: failing.includes(id) ? -10 : 10 })) },
    ...(setting ? { setting: { seatHeight_m: setting } } : {}),
  });
  const bodies = [1.5, 1.6, 1.7, 1.8, 1.9].map((stature_m) => ({ sex: 'female', stature_m }));

  it('counts verdicts good or better, items scoring -10, and the statures accommodated', () => {
    const s = accommodationSummary({ bodies, reports: [
      report('fair', ['seatHeight']), report('good', []), report('excellent', ['seatDepth']), null, report('poor', ['seatHeight', 'seatDepth']),
    ] });
    expect(s).toEqual({ accommodated: 0.5, items: { seatHeight: 0.5, seatDepth: 0.5 }, statureRange_m: [1.6, 1.7], fitted: 4 });
  });

  it('reports the settings of an adjustable seat, and nobody accommodated as null statures', () => {
    const s = accommodationSummary({ bodies: bodies.slice(0, 3), reports: [report('bad', [], 0.44), report('fair', [], 0.42), report('poor', [], 0.47)] });
    expect(s.accommodated).toBe(0);
    expect(s.statureRange_m).toBeNull();
    expect(s.settings_m).toEqual({ low: 0.42, median: 0.44, high: 0.47 });
  });
});
