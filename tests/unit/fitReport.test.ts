// The fit in plain words: angles, supports, contacts, notes; the scores and pressure read only when the
// report has them whole (nothing made up); the comparison ranking.
import { describe, expect, it } from 'vitest';
import type { FitReport } from '../../wasm/js/chairfit.js';
import { describeFit, fitFacts, fitSummary, mainIssue, pressureOf, rankFits, rankTried, scoresOf, type FitResultReport } from '../../web/src/fitReport';

function report(over: { support?: Partial<FitReport['pose']['support']>; pose?: Partial<FitReport['pose']>; back?: number | null; arms?: number | null } = {}): FitReport {
  const pose = {
    joints: {}, angles_deg: { l_knee: 92.75, r_knee: 92.75, l_hipFlexion: 66.7, r_hipFlexion: 70.1, l_elbow: 78, r_elbow: 78, trunkRecline: 18.95, thighSpread: 10 },
    contacts_m2: { 'buttocks-seat': 0.00785, 'thighs-seat': 0.00259, 'back-backrest': 0.0337, 'feet-floor': 0, 'forearms-armrest': 0.0008 },
    maxPenetration_m: 0.0055, energy: { contact: 0, collision: 0, joint: 0, total: 0 }, iterations: 89, resolvedIterations: 190, converged: true, seat: 0,
    optimizer: 'hill-climbing', steps: [],
    support: { feetOnFloor: false, feetOnFootrest: false, backOnBackrest: true, forearmsOnArmrests: true, handsOnThighs: false, ...over.support },
    ...over.pose,
  } as FitReport['pose'];
  const dp = { seatHeight_m: 0.5, seatWidth_m: 0.5, seatDepth_m: 0.45, seatAngle_deg: 3, seatToBackAngle_deg: 100, backrestTop_m: over.back === undefined ? 0.5 : over.back, lumbarHeight_m: null, armrestHeight_m: over.arms === undefined ? 0.22 : over.arms };
  return { chair: { seats: [{ designParameters: dp }] } as never, avatar: {} as never, pose, timings_ms: { all: 962.85, total: 362.25 } };
}

describe('describeFit', () => {
  it('says the angles, where the body rests, and the contact areas in cm²', () => {
    const d = describeFit(report());
    expect(d.angles.map((a) => [a.key, a.value])).toEqual([['knees', '93°'], ['hips', '67° left, 70° right'], ['elbows', '78°'], ['trunk', '19° back']]);
    expect(d.support.map((s) => s.text)).toEqual(['Your feet do not reach the floor.', 'Your back rests on the backrest.', 'Your forearms rest on the armrests.']);
    expect(d.support.map((s) => s.ok)).toEqual([false, true, true]);
    expect(d.contacts.find((c) => c.key === 'back-backrest')?.cm2).toBeCloseTo(337, 0);
    expect(d.contacts).toHaveLength(5);
    expect(d.coreMs).toBeCloseTo(962.85);
    expect(d.notes).toEqual([]);
  });

  it('feet on the floor or the footrest; no backrest, no armrests', () => {
    expect(describeFit(report({ support: { feetOnFloor: true } })).support[0].text).toBe('Your feet rest on the floor.');
    expect(describeFit(report({ support: { feetOnFloor: true, feetOnFootrest: true } })).support[0].text).toBe('Your feet rest on the footrest.');
    const stool = describeFit(report({ back: null, arms: null, support: { backOnBackrest: false, forearmsOnArmrests: false, handsOnThighs: true } }));
    expect(stool.support.slice(1).map((s) => s.text)).toEqual(['There is no backrest to lean on.', 'There are no armrests: your hands rest on your thighs.']);
    const far = describeFit(report({ support: { backOnBackrest: false, forearmsOnArmrests: false } }));
    expect(far.support.slice(1).map((s) => s.text)).toEqual(['Your back does not reach the backrest.', 'Your forearms do not rest on the armrests.']);
  });

  it('notes a fit that did not settle or sinks deep into the chair', () => {
    const d = describeFit(report({ pose: { converged: false, maxPenetration_m: 0.034 } }));
    expect(d.notes).toHaveLength(2);
    expect(d.notes[1]).toMatch(/3\.4 cm/);
  });

  it('one summary line for the comparison list', () => {
    expect(fitSummary(report())).toBe('feet off the floor · back on the backrest · forearms on the armrests · knees 93°');
  });
});

describe('scores and pressure', () => {
  const scores = { position: 70, pressure: 55.5, support: 80, total: 68.9, verdict: 'good', paper: {},
    checklist: [{ id: 'seatHeight', score: 20, body: 0.44, chair: 0.46, unit: 'm', target: '0.33-0.39 m', message: 'The seat height suits your legs.' }, { id: 'junk' }] };

  it('are absent from a report without them: nothing is made up', () => {
    expect(scoresOf(report())).toBeNull();
    expect(pressureOf(report())).toBeNull();
  });

  it('are read when present and whole; broken ones are ignored', () => {
    const r: FitResultReport = { ...report(), scores, pressure: { seatPeak_kPa: 7.9, seatMean_kPa: 2.1 } };
    const s = scoresOf(r);
    expect(s).toMatchObject({ total: 68.9, verdict: 'good' });
    expect(s?.checklist).toHaveLength(1);
    expect(pressureOf(r)?.seatPeak_kPa).toBe(7.9);
    expect(scoresOf({ ...report(), scores: { ...scores, total: null } })).toBeNull();
    expect(scoresOf({ ...report(), scores: 'none' })).toBeNull();
    expect(pressureOf({ ...report(), pressure: { seatPeak_kPa: Number.NaN } })).toBeNull();
  });

  it('rank the chairs tried by total when scored, scored first, otherwise newest first', () => {
    const scored = (total: number): FitResultReport => ({ ...report(), scores: { ...scores, total } });
    const tried = [
      { chairKey: 'a', report: report(), order: 1 },
      { chairKey: 'b', report: scored(40), order: 2 },
      { chairKey: 'c', report: report(), order: 3 },
      { chairKey: 'd', report: scored(80), order: 4 },
    ];
    expect(rankTried(tried).map((t) => t.chairKey)).toEqual(['d', 'b', 'c', 'a']);
    expect(rankTried(tried.filter((t) => t.chairKey === 'a' || t.chairKey === 'c')).map((t) => t.chairKey)).toEqual(['c', 'a']);
  });
});

describe('family and catalogue rows', () => {
  const rated = (total: number, checklist: { id: string; score: number; message: string }[] = []): FitResultReport =>
    ({ ...report(), scores: { position: 50, pressure: 50, support: 50, total, verdict: 'fair', checklist: checklist.map((c) => ({ ...c, target: '' })) } });

  it('the main issue is the lowest checklist item below good, and only with scores', () => {
    expect(mainIssue(report())).toBeNull();
    expect(mainIssue(rated(60, [{ id: 'seatHeight', score: 20, message: 'Fine.' }, { id: 'seatDepth', score: -10, message: 'The seat is too deep for your thighs.' },
      { id: 'armrestHeight', score: 10, message: 'The armrests are a little low.' }]))).toBe('The seat is too deep for your thighs.');
    expect(mainIssue(rated(90, [{ id: 'seatHeight', score: 20, message: 'Fine.' }]))).toBeNull();
  });

  it('the facts of a fit without scores: feet, back, forearms, knees', () => {
    expect(fitFacts(report())).toEqual({ feet: 'off', backSupported: true, forearmsSupported: true, knee_deg: 92.75, knees: '93°' });
    expect(fitFacts(report({ support: { feetOnFloor: true, feetOnFootrest: true } })).feet).toBe('footrest');
  });

  it('ranks by E when every fit is rated', () => {
    const fits = [{ n: 'a', report: rated(40) }, { n: 'b', report: rated(80) }, { n: 'c', report: rated(60) }];
    const { ranked, by } = rankFits(fits);
    expect(by).toBe('score');
    expect(ranked.map((f) => f.n)).toEqual(['b', 'c', 'a']);
  });

  it('without scores: by the supports, then the knees nearest 90°, ties in the given order (no score made up)', () => {
    const knees = (k: number) => ({ l_knee: k, r_knee: k, l_hipFlexion: 70, r_hipFlexion: 70, l_elbow: 80, r_elbow: 80, trunkRecline: 10, thighSpread: 10 });
    const fits = [
      { n: 'two supports', report: report() },
      { n: 'three, knees 120', report: report({ support: { feetOnFloor: true }, pose: { angles_deg: knees(120) } }) },
      { n: 'three, knees 95', report: report({ support: { feetOnFloor: true }, pose: { angles_deg: knees(95) } }) },
      { n: 'none', report: report({ support: { backOnBackrest: false, forearmsOnArmrests: false } }) },
      { n: 'two again', report: report() },
    ];
    const { ranked, by } = rankFits(fits);
    expect(by).toBe('support');
    expect(ranked.map((f) => f.n)).toEqual(['three, knees 95', 'three, knees 120', 'two supports', 'two again', 'none']);
    expect(rankFits([]).by).toBe('support');
  });
});
