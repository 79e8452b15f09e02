// The embed's fit in words and the `score` event's detail (web/src/embed/fitSummary.ts), for a real fit: the
// wasm core in node seats a woman of 165 cm, 62 kg on a generated office chair through the worker's fit
// handler (the one the page's worker runs).
import { beforeAll, describe, expect, it } from 'vitest';
import { loadChairfitNode } from '../../wasm/js/node.js';
import type { FitResultReport } from '../../web/src/fitReport';
import { describeBody, describeFit, scoreDetail } from '../../web/src/embed/fitSummary';
import { handleFitChair } from '../../web/src/workerHandlers';
import { readBodyData } from './support/bodyData.js';

const params = { sex: 'female' as const, stature_m: 1.65, mass_kg: 62 };
let fit: FitResultReport;

beforeAll(async () => {
  const core = await loadChairfitNode();
  const { pack, calibration } = readBodyData();
  core.loadBodyData(pack, calibration);
  const officeGlb = core.generateChair(core.defaultChairDesign('office')).glb;
  const reply = handleFitChair(core, { type: 'fitChair', id: 1, bytes: officeGlb, fileName: 'office.glb', externals: {}, body: { params } });
  if (reply.message.type !== 'result' || reply.message.request !== 'fitChair') throw new Error(JSON.stringify(reply.message));
  fit = reply.message.report;
});

describe('the fit in words and the score event', () => {
  it('compares the seat with the sitter and says what the body rests on', () => {
    const lines = describeFit(fit, 'metric');
    expect(lines.length).toBeGreaterThanOrEqual(4);
    expect(lines[0]).toMatch(/^The seat is \d+\.\d cm high at the front, (\d+\.\d cm (higher|lower) than|about the same as) the backs of your knees \(\d+\.\d cm seated\)\.$/);
    expect(lines.some((l) => /^(Your feet (rest on the floor|rest on the footrest|do not rest flat on the floor|hang \d+\.\d cm above the floor)|Your legs lie along the seat)\.$/.test(l))).toBe(true);
    expect(lines.some((l) => /backrest/.test(l))).toBe(true);
    for (const l of lines) expect(l).not.toMatch(/undefined|NaN|null/);
    const imperial = describeFit(fit, 'imperial');
    expect(imperial[0]).toMatch(/^The seat is \d+\.\d in high/);
    expect(describeBody(params, 'metric')).toBe('a woman of 165.0 cm, 62.0 kg');
    expect(describeBody({ sex: 'male', stature_m: 1.8, mass_kg: 80 }, 'imperial')).toBe('a man of 5 ft 11 in, 176.4 lb');
  });

  it('the detail has the chair, the body, the 18-joint pose, and scores null without report.scores', () => {
    const { scores: _scores, ...unscored } = fit;
    const d = scoreDetail(unscored as typeof fit, 'https://shop.test/catalogue/office.glb', params, ['x'], 12);
    expect(d.chair).toMatchObject({ url: 'https://shop.test/catalogue/office.glb', file: 'office.glb', seat: 0, seatCount: 1 });
    expect(d.chair.designParameters?.seatHeight_m).toBeGreaterThan(0.3);
    expect(d.body).toEqual({ sex: 'female', stature_m: expect.closeTo(1.65, 2), mass_kg: expect.closeTo(62, 1) });
    expect(Object.keys(d.pose.joints)).toHaveLength(18);
    expect(d.pose.support).toEqual(fit.pose.support);
    expect(d.scores).toBeNull();
    expect(JSON.stringify(JSON.parse(JSON.stringify(d)))).toBe(JSON.stringify(d));  // plain data: a page may store or post it
    const scores = { E: 0.3, verdict: 'good' };
    expect(scoreDetail({ ...fit, scores }, 'u', params, [], 0).scores).toBe(scores);
  });
});
