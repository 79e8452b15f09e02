// The size of a model not drawn in metres (web/src/ScaleChoice.ts): when to ask (the core's suspectScale
// warning on a model analysed as drawn), what the question shows, and what the answers and the element's
// attributes send to the worker.
import { describe, expect, it } from 'vitest';
import type { ChairReport } from '../../wasm/js/chairfit.js';
import { sameScaleChoice, scaleChoiceFromAttributes, scaleFactorOf, scaleQuestion, SCALE_ANSWERS } from '../../web/src/ScaleChoice';

/** A report as the core writes it for a chair whose seat is `seat_m` high, with the given warnings and scale. */
function report(seat_m: number, warnings: ChairReport['warnings'], scale?: { factor: number; from: string; seatHeightAsDrawn_m: number }): ChairReport {
  const designParameters = { seatHeight_m: seat_m, seatWidth_m: 0.45, seatDepth_m: 0.45, seatAngle_deg: 3, seatToBackAngle_deg: 100, backrestTop_m: 0.4, lumbarHeight_m: null, armrestHeight_m: null };
  return { file: 'c.glb', labelsFrom: 'auto', forward: [0, 0, 1], seats: [{ centre: [0, seat_m, 0], frontPoint: [0, seat_m, 0.2], referencePoint: [0, seat_m, -0.2], designParameters }],
    seatCount: 1, parts: { seat: 1, back: 1, arm: 0, other: 1 }, size_m: [0.5, 1, 0.5], triangles: 10, upholstered: false, upholsteredFrom: null,
    warnings, timings_ms: { load: 0, segment: 0, measure: 0, total: 0 }, ...(scale ? { scale } : {}) } as ChairReport;
}
const suspect = (f: number) => [{ code: 'suspectScale', message: 'looks 1.5x real', suggestedFactor: f }];

describe('scaleQuestion', () => {
  it('asks about a model the core finds suspect, with the seat as drawn and at the suggested scale', () => {
    const q = scaleQuestion(report(0.7, suspect(0.667)));
    expect(q?.seatAsDrawn_m).toBe(0.7);
    expect(q?.suggestedFactor).toBe(0.667);
    expect(q?.seatAtSuggested_m).toBeCloseTo(0.4669, 6);
  });
  it('takes the seat as drawn from the core\'s scale report when it has one', () => {
    const q = scaleQuestion(report(0.7, suspect(0.5), { factor: 1, from: 'as-drawn', seatHeightAsDrawn_m: 0.9 }));
    expect(q?.seatAsDrawn_m).toBe(0.9);
    expect(q?.seatAtSuggested_m).toBeCloseTo(0.45, 6);
  });
  it('asks nothing of a plausible model, or of one analysed at a chosen scale', () => {
    expect(scaleQuestion(report(0.46, []))).toBeNull();
    expect(scaleQuestion(report(0.46, suspect(0.667), { factor: 0.667, from: 'auto', seatHeightAsDrawn_m: 0.7 }))).toBeNull();
    expect(scaleQuestion(report(0.7, [{ code: 'suspectScale', message: 'no factor' }]))).toBeNull();
  });
});

describe('the choice sent to the worker', () => {
  it('reads the element\'s attributes: a stated seat height first, then scale auto or a factor', () => {
    expect(scaleChoiceFromAttributes(null, null)).toBeNull();
    expect(scaleChoiceFromAttributes('auto', null)).toEqual({ scale: 'auto' });
    expect(scaleChoiceFromAttributes(' AUTO ', null)).toEqual({ scale: 'auto' });
    expect(scaleChoiceFromAttributes('0.01', null)).toEqual({ scale: 0.01 });
    expect(scaleChoiceFromAttributes('auto', '46')).toEqual({ realSeatHeight_m: 0.46 });
    expect(scaleChoiceFromAttributes('big', '')).toBeNull();
  });
  it('makes the three answers of the question', () => {
    expect(SCALE_ANSWERS.suggested()).toEqual({ scale: 'auto' });
    expect(SCALE_ANSWERS.asDrawn()).toEqual({ scale: 1 });
    expect(SCALE_ANSWERS.stated(0.45)).toEqual({ realSeatHeight_m: 0.45 });
    expect(sameScaleChoice({ scale: 'auto' }, SCALE_ANSWERS.suggested())).toBe(true);
    expect(sameScaleChoice(null, SCALE_ANSWERS.asDrawn())).toBe(false);
  });
  it('reads the factor the core applied (1 without one)', () => {
    expect(scaleFactorOf(report(0.46, []))).toBe(1);
    expect(scaleFactorOf(report(0.46, [], { factor: 0.667, from: 'auto', seatHeightAsDrawn_m: 0.7 }))).toBe(0.667);
  });
});
