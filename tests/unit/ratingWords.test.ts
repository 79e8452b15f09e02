// What the app's card and the embed say of a rated fit, from real fits of the wasm core: the verdict's
// limit is read and said (a 155 cm woman whose feet hang from the office chair), the feet follow the
// core's seated facts (legs along a chaise longue, no seat depth against the thighs there), and the words
// come in the units the fit was asked in.
import { beforeAll, describe, expect, it } from 'vitest';
import type { Chairfit, FitReport } from '../../wasm/js/chairfit.js';
import { loadChairfitWithBodies } from '../../wasm/js/node.js';
import { describeFit as describeForCard, mainIssue, scoresOf } from '../../web/src/fitReport';
import { describeFit as describeForEmbed } from '../../web/src/embed/fitSummary';

let core: Chairfit;
const woman155 = { sex: 'female' as const, stature_m: 1.55, mass_kg: 55 };
const meanWoman = { sex: 'female' as const, stature_m: 1.629, mass_kg: 67.8 };

function fit(kind: string, params: typeof woman155, units: 'metric' | 'imperial' = 'metric'): FitReport {
  const { glb } = core.generateChair(core.defaultChairDesign(kind));
  return core.fitChair(glb, `${kind}.glb`, {}, { params }, { units }).report;
}

beforeAll(async () => {
  core = await loadChairfitWithBodies();
});

describe('a rated fit in words', () => {
  it('a verdict held at fair says why, on the card, in the main issue and in the embed', () => {
    const report = fit('office', woman155);
    const s = scoresOf(report);
    // Her popliteal height (about 36.5 cm) is far below the 46 cm seat: her feet hang.
    if (!s?.seated) throw new Error('the report has no scores.seated');
    expect(s.seated.feetReachInShoes).toBe(false);
    expect(s.total).toBeLessThan(60);
    expect(['fair', 'poor', 'bad']).toContain(s.verdict);
    expect(s.limits.map((l) => l.id)).toContain('feetDoNotReach');
    expect(mainIssue(report)).toBe(s.limits[0].message);
    const words = describeForEmbed(report, 'metric');
    expect(words).toContain(`Rated ${s.verdict}, ${Math.round(s.total)} of 100.`);
    expect(words).toContain(s.limits[0].message);
    const hang = words.find((l) => l.startsWith('Your feet hang '));
    expect(hang).toMatch(/^Your feet hang \d+\.\d cm above the floor\.$/);
    expect(Math.abs(Number(hang?.match(/(\d+\.\d) cm/)?.[1]) - s.seated.feetAboveFloor_m * 100)).toBeLessThanOrEqual(0.05);
  }, 120_000);

  it('legs along a chaise longue: the feet line says so and no seat depth is held against the thighs', () => {
    const report = fit('chaise', meanWoman);
    const s = scoresOf(report);
    if (!s?.seated) throw new Error('the report has no scores.seated');
    expect(s.seated.legsAlongSeat).toBe(true);
    expect(s.checklist.map((i) => i.id)).not.toContain('seatDepth');
    expect(describeForCard(report).support.find((l) => l.key === 'feet')).toEqual({ key: 'feet', ok: true, text: 'Your legs lie along the seat.' });
    const words = describeForEmbed(report, 'metric');
    expect(words).toContain('Your legs lie along the seat.');
    expect(words.some((l) => /deep, .* your thighs/.test(l))).toBe(false);
  }, 120_000);

  it('in imperial units the core\'s sentences and the embed\'s words are in inches', () => {
    const report = fit('office', woman155, 'imperial');
    const s = scoresOf(report);
    expect(s).not.toBeNull();
    for (const i of s?.checklist ?? []) expect(i.message).not.toMatch(/ cm\b/);
    for (const l of describeForEmbed(report, 'imperial')) expect(l).not.toMatch(/ cm\b/);
    expect((report.scores as { units?: string }).units).toBe('imperial');
  }, 120_000);
});
