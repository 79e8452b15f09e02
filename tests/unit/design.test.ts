// Designer mode's numbers: the sliders for each generator kind (values snapped, ranges widened to take
// the design's own value, parts the kind lacks left out), the materials, and the design search's
// `changed` lines and scores in words.
import { describe, expect, it } from 'vitest';
import type { ChairDesign, DesignSuggestion } from '../../wasm/js/chairfit.js';
import {
  DESIGN_SLIDERS, combineSuggestions, designKey, designProblem, formatDesignValue, materialOptions, otherStarts, parseChange, sameDesign, slidersFor, snap, summariseSuggestion,
} from '../../web/src/design';

// The generator's defaults as defaultChairDesign returns them (float32 noise and all).
const office = {
  armSides: 2, armrestHeight_m: 0.2199999988079071, backMaterial: 'mesh', backSlats: 3, backStyle: 'solid', backWrap_m: 0.029999999329447746,
  backrestTop_m: 0.550000011920929, cushionGap_m: 0.014999999664723873, cushionThickness_m: 0.07000000029802322, detail: 1, frameMaterial: 'plastic',
  kind: 'office', lumbarDepth_m: 0.02500000037252903, lumbarHeight_m: 0.20000000298023224, material: 'medium-foam', roundSeat: false, seatAngle_deg: 3,
  seatCount: 1, seatDepth_m: 0.44999998807907104, seatHeight_m: 0.46000000834465027, seatSlats: 0, seatToBackAngle_deg: 102, seatWidth_m: 0.47999998927116394,
} as ChairDesign;
const stool = { ...office, kind: 'stool', backrestTop_m: 0, lumbarHeight_m: 0, armrestHeight_m: 0, seatHeight_m: 0.6499999761581421, material: 'wood' } as ChairDesign;
const chaise = { ...office, kind: 'chaise', seatDepth_m: 1.25, lumbarHeight_m: 0, seatToBackAngle_deg: 125 } as ChairDesign;

describe('slidersFor', () => {
  it('an office chair gets all eight sliders, in the brief order, its values snapped to the step', () => {
    const { sliders, missing } = slidersFor(office);
    expect(sliders.map((s) => s.key)).toEqual(['seatHeight_m', 'seatDepth_m', 'seatWidth_m', 'seatAngle_deg', 'seatToBackAngle_deg', 'backrestTop_m', 'lumbarHeight_m', 'armrestHeight_m']);
    expect(sliders.map((s) => s.value)).toEqual([0.46, 0.45, 0.48, 3, 102, 0.55, 0.2, 0.22]);
    expect(missing).toEqual([]);
    for (const s of sliders) expect(s.value >= s.min && s.value <= s.max, s.key).toBe(true);
  });

  it('a stool has no back or arms: those sliders are left out and named as missing', () => {
    const { sliders, missing } = slidersFor(stool);
    expect(sliders.map((s) => s.key)).toEqual(['seatHeight_m', 'seatDepth_m', 'seatWidth_m', 'seatAngle_deg']);
    expect(missing).toEqual(['back', 'arms']);
  });

  it('widens a range to take a value outside it (a chaise longue 1.25 m deep)', () => {
    const depth = slidersFor(chaise).sliders.find((s) => s.key === 'seatDepth_m')!;
    expect(depth.value).toBe(1.25);
    expect(depth.max).toBeGreaterThan(1.25);
    expect(depth.min).toBe(0.3);
    expect(slidersFor(chaise).missing).toEqual(['lumbar']);
  });
});

describe('values and keys', () => {
  it('formats cm and degrees with one decimal', () => {
    expect(formatDesignValue('seatHeight_m', 0.43)).toBe('43.0 cm');
    expect(formatDesignValue('seatToBackAngle_deg', 102)).toBe('102.0°');
    expect(snap(0.46000000834465027, 0.005)).toBe(0.46);
    expect(snap(-1.26, 0.5)).toBe(-1.5);
  });

  it('a design key changes with any slider or the material, not with float noise', () => {
    expect(designKey(office)).toBe(designKey({ ...office, seatHeight_m: 0.46 }));
    expect(designKey(office)).not.toBe(designKey({ ...office, seatHeight_m: 0.43 }));
    expect(designKey(office)).not.toBe(designKey({ ...office, material: 'wood' }));
    expect(sameDesign(office, { ...office, seatHeight_m: 0.46000001 })).toBe(true);
    expect(sameDesign(office, { ...office, backStyle: 'vertical-slats' })).toBe(false);
  });

  it('materials: the known list, with a design\'s own unknown material first', () => {
    expect(materialOptions(office).map((m) => m.value)).toContain('medium-foam');
    expect(materialOptions({ ...office, material: 'velvet' })[0]).toEqual({ value: 'velvet', label: 'velvet' });
    expect(materialOptions({ kind: 'x' })).toEqual([]);
  });

  it('every slider has a label and a hint from the parameter panel', () => {
    for (const s of DESIGN_SLIDERS) {
      expect(s.label.length, s.key).toBeGreaterThan(3);
      expect(s.hint.length, s.key).toBeGreaterThan(3);
    }
  });
});

describe('the design search in words', () => {
  it('reads each `changed` line into cm or degrees with the direction', () => {
    expect(parseChange('seatHeight_m 0.46 -> 0.43')).toMatchObject({ key: 'seatHeight_m', from: 0.46, to: 0.43, text: 'Seat height: 46.0 cm → 43.0 cm (3.0 cm lower)' });
    expect(parseChange('seatAngle_deg 3 -> 5')?.text).toBe('Seat tilt: 3.0° → 5.0° (2.0° more)');
    expect(parseChange('seatWidth_m 0.48 -> 0.52')?.text).toBe('Seat width: 48.0 cm → 52.0 cm (4.0 cm wider)');
    expect(parseChange('cushion 1 -> 2')?.text).toBe('cushion: 1 → 2');
    expect(parseChange('nonsense')).toBeNull();
  });

  it('summarises the scores before and after (mean over the bodies) and the changes', () => {
    const s = {
      start: { design: office, meanScore: 85.8, scores: [88.9, 80] }, best: { design: office, meanScore: 96.8, scores: [97.8, 90] },
      evaluations: 12, changed: ['seatHeight_m 0.46 -> 0.43', 'lumbarHeight_m 0.2 -> 0.22'], history: [85.8, 96.8],
    } as DesignSuggestion;
    const sum = summariseSuggestion(s);
    expect(sum.before).toBeCloseTo(84.45, 5);
    expect(sum.after).toBeCloseTo(93.9, 5);
    expect(sum.perBody).toEqual([[88.9, 97.8], [80, 90]]);
    expect(sum.changes.map((c) => c.text)).toEqual(['Seat height: 46.0 cm → 43.0 cm (3.0 cm lower)', 'Lumbar support: 20.0 cm → 22.0 cm (2.0 cm higher)']);
    expect(sum.unchanged).toBe(false);
    expect(summariseSuggestion({ ...s, changed: [] }).unchanged).toBe(true);
  });
});

describe('designProblem', () => {
  it('says the generator\'s refusals in words and centimetres', () => {
    expect(designProblem("chairfit generator: chair design: office: the seat's rear underside is 0.156417 m above the floor, below the 0.25 m its base needs (raise seatHeight_m or reduce seatAngle_deg / cushionThickness_m)"))
      .toBe("The seat's rear underside is 15.6 cm above the floor, below the 25.0 cm its base needs (raise the seat height or reduce the seat tilt / the cushion thickness).");
    expect(designProblem('chairfit generator: chair design: seatHeight_m = 0.05 is outside [0.15, 1]')).toBe('The seat height of 5.0 cm is outside 15.0 cm to 100.0 cm.');
    expect(designProblem('chairfit generator: chair design: back recline (seatToBackAngle_deg - 90 + seatAngle_deg) = 55 is outside [0, 50]'))
      .toBe('The backrest would lean 55.0° back from upright (the seat-to-back angle less 90°, plus the seat tilt); chairs are made from 0° to 50°.');
  });
});

describe('suggestions searched from several designs at once', () => {
  const office = { kind: 'office', seatHeight_m: 0.46, seatDepth_m: 0.45, seatWidth_m: 0.48 } as unknown as ChairDesign;
  const moved = { ...office, seatHeight_m: 0.52 } as ChairDesign;
  const candidate = (design: ChairDesign, meanScore: number, scores: number[]) => ({ design, meanScore, scores });
  const search = (start: ChairDesign, best: ChairDesign, startScore: number, bestScore: number, changed: string[]) =>
    ({ start: candidate(start, startScore, [startScore]), best: candidate(best, bestScore, [bestScore]), evaluations: 12, changed, history: [startScore, bestScore] });

  it('other starts: the kind\'s standard designs that differ from the sliders\', each once', () => {
    expect(otherStarts(office, [office, null, { ...office }])).toEqual([]);
    expect(otherStarts(moved, [office, office, { ...office, kind: 'dining' } as ChairDesign])).toEqual([office]);
  });

  it('the best design any search found wins, said as the change from the sliders\' design', () => {
    const fromSliders = search(moved, { ...moved, seatHeight_m: 0.49 } as ChairDesign, 60, 70, ['seatHeight_m 0.52 -> 0.49']);
    const fromStandard = search(office, { ...office, seatHeight_m: 0.43, seatDepth_m: 0.42 } as ChairDesign, 65, 78, ['seatHeight_m 0.46 -> 0.43', 'seatDepth_m 0.45 -> 0.42']);
    const s = combineSuggestions([fromSliders, fromStandard]);
    expect(s?.from).toBe(1);
    expect(s?.start.design).toBe(moved);
    expect(s?.best.meanScore).toBe(78);
    expect(s?.changed).toEqual(['seatHeight_m 0.52 -> 0.43', 'seatDepth_m 0.45 -> 0.42']);
    expect(s?.evaluations).toBe(24);
    expect(summariseSuggestion(s!).changes.map((c) => c.change?.key)).toEqual(['seatHeight_m', 'seatDepth_m']);
  });

  it('a tie, or a search that failed, leaves the sliders\' search\'s answer', () => {
    const a = search(moved, moved, 60, 60, []);
    expect(combineSuggestions([a, search(office, office, 60, 60, [])])?.from).toBe(0);
    expect(combineSuggestions([a, null])?.changed).toEqual([]);
    expect(combineSuggestions([null, a])).toBeNull();
  });
});
