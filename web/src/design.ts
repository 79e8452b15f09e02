// Designer mode's numbers: the generator's chair parameters (chair_generator.h ChairDesign, read from
// defaultChairDesign) as sliders in cm and degrees, the seat materials, and the design search's answer
// (suggestDesign, paper Sec 6.3) in words. Pure functions, no DOM (tests/unit/design.test.ts).
import type { ChairDesign, DesignSuggestion } from '../../wasm/js/chairfit.js';
import { PARAMETER_ROWS } from './constants';

/** The design fields the sliders move, in the order they are shown. */
export type DesignKey = 'seatHeight_m' | 'seatDepth_m' | 'seatWidth_m' | 'seatAngle_deg' | 'seatToBackAngle_deg' |
  'backrestTop_m' | 'lumbarHeight_m' | 'armrestHeight_m';

/** What a part of the chair needs to exist: a backrest, a lumbar pad, armrests (0 in the design: none). */
export type DesignFeature = 'back' | 'lumbar' | 'arms';

export interface DesignSlider {
  key: DesignKey;
  label: string;
  hint: string;
  unit: 'cm' | 'deg';
  /** the slider's range in the design's units (metres or degrees), widened to take the design's own value */
  min: number;
  max: number;
  step: number;
  /** the part without which the slider means nothing (the design has 0 for it) */
  needs?: DesignFeature;
}

const row = (key: DesignKey): { label: string; hint: string } => {
  const r = PARAMETER_ROWS.find((p) => p.key === key);
  return { label: r?.label ?? key, hint: r?.hint ?? '' };
};

/**
 * The sliders. Ranges hold every catalogue kind's default and the design search's bounds
 * (design_search.cpp kKnobs); the generator refuses some combinations inside them (an office seat too low
 * for its base, a back reclined past 50°), which the page then says in words.
 */
export const DESIGN_SLIDERS: readonly DesignSlider[] = [
  { key: 'seatHeight_m', ...row('seatHeight_m'), unit: 'cm', min: 0.25, max: 0.8, step: 0.005 },
  { key: 'seatDepth_m', ...row('seatDepth_m'), unit: 'cm', min: 0.3, max: 0.7, step: 0.005 },
  { key: 'seatWidth_m', ...row('seatWidth_m'), unit: 'cm', min: 0.3, max: 0.8, step: 0.005 },
  { key: 'seatAngle_deg', ...row('seatAngle_deg'), unit: 'deg', min: -5, max: 15, step: 0.5 },
  { key: 'seatToBackAngle_deg', ...row('seatToBackAngle_deg'), unit: 'deg', min: 90, max: 135, step: 0.5, needs: 'back' },
  { key: 'backrestTop_m', ...row('backrestTop_m'), unit: 'cm', min: 0.25, max: 0.85, step: 0.005, needs: 'back' },
  { key: 'lumbarHeight_m', ...row('lumbarHeight_m'), unit: 'cm', min: 0.06, max: 0.32, step: 0.005, needs: 'lumbar' },
  { key: 'armrestHeight_m', ...row('armrestHeight_m'), unit: 'cm', min: 0.1, max: 0.35, step: 0.005, needs: 'arms' },
];

/** Seat materials offered (the generator takes any a-z name; these are the ones it and the viewer know). */
export const SEAT_MATERIALS: readonly { value: string; label: string }[] = [
  { value: 'medium-foam', label: 'Foam cushion' },
  { value: 'fabric', label: 'Fabric' },
  { value: 'leather', label: 'Leather' },
  { value: 'mesh', label: 'Mesh' },
  { value: 'wood', label: 'Wood (hard)' },
  { value: 'plastic', label: 'Plastic (hard)' },
  { value: 'metal', label: 'Metal (hard)' },
];

/** The materials to offer for a design: the list above, with the design's own first when it is not in it. */
export function materialOptions(design: Partial<ChairDesign>): { value: string; label: string }[] {
  const own = typeof design.material === 'string' ? design.material : null;
  if (own === null) return [];
  return SEAT_MATERIALS.some((m) => m.value === own) ? [...SEAT_MATERIALS] : [{ value: own, label: own }, ...SEAT_MATERIALS];
}

/** Which parts the design has (0 or less for backrestTop_m, lumbarHeight_m, armrestHeight_m: none). */
export function designFeatures(design: Partial<ChairDesign>): Record<DesignFeature, boolean> {
  const pos = (x: unknown): boolean => typeof x === 'number' && x > 0;
  return { back: pos(design.backrestTop_m), lumbar: pos(design.lumbarHeight_m) && pos(design.backrestTop_m), arms: pos(design.armrestHeight_m) };
}

/** A slider for a design: its range widened to take the design's value (a chaise longue is 1.25 m deep). */
export interface PlacedSlider extends DesignSlider {
  value: number;
}

/**
 * The sliders that apply to a design, with their values; and the parts it lacks (no backrest on a stool:
 * its seat-to-back angle, backrest and lumbar sliders are left out).
 */
export function slidersFor(design: Partial<ChairDesign>): { sliders: PlacedSlider[]; missing: DesignFeature[] } {
  const has = designFeatures(design);
  const sliders: PlacedSlider[] = [];
  for (const s of DESIGN_SLIDERS) {
    if (s.needs && !has[s.needs]) continue;
    const raw = design[s.key];
    if (typeof raw !== 'number' || !Number.isFinite(raw)) continue;
    const value = snap(raw, s.step);
    const span = s.max - s.min;
    const min = value < s.min ? snap(value - 0.1 * span, s.step) : s.min;
    const max = value > s.max ? snap(value + 0.1 * span, s.step) : s.max;
    sliders.push({ ...s, min, max, value });
  }
  const missing = (['back', 'lumbar', 'arms'] as const).filter((f) => !has[f] && !(f === 'lumbar' && !has.back));
  return { sliders, missing };
}

/** Rounds to the slider's step, without float noise (0.46000000834465027 m -> 0.46). */
export function snap(x: number, step: number): number {
  const decimals = Math.max(0, Math.ceil(-Math.log10(step) - 1e-9));
  return Number((Math.round(x / step) * step).toFixed(decimals));
}

/** A design value for display: "46.0 cm", "102.0°". */
export function formatDesignValue(key: DesignKey, value: number): string {
  const s = DESIGN_SLIDERS.find((d) => d.key === key);
  return s?.unit === 'deg' ? `${value.toFixed(1)}°` : `${(value * 100).toFixed(1)} cm`;
}

/** The parts a design lacks, in words. */
export const MISSING_TEXT: Record<DesignFeature, string> = {
  back: 'no backrest',
  lumbar: 'no lumbar pad',
  arms: 'no armrests',
};

/** Two designs are the same chair when every field is equal (numbers to 0.1 mm or 0.01°). */
export function sameDesign(a: Partial<ChairDesign>, b: Partial<ChairDesign>): boolean {
  const keys = new Set([...Object.keys(a), ...Object.keys(b)]);
  for (const k of keys) {
    const x = a[k], y = b[k];
    if (typeof x === 'number' && typeof y === 'number') { if (Math.abs(x - y) > 1e-4) return false; } else if (x !== y) return false;
  }
  return true;
}

/** A short key naming a design (the slider fields and the material), for remembering its fits. */
export function designKey(design: Partial<ChairDesign>): string {
  const parts = [String(design.kind), ...DESIGN_SLIDERS.map((s) => {
    const v = design[s.key];
    return typeof v === 'number' ? String(snap(v, s.step / 10)) : '-';
  }), String(design.material ?? '')];
  return `design:${parts.join(':')}`;
}

/** One line of the search's `changed` list, read: "seatHeight_m 0.46 -> 0.43". */
export interface DesignChange {
  key: string;
  label: string;
  from: number;
  to: number;
  /** "Seat height: 46.0 cm → 43.0 cm (3.0 cm lower)" */
  text: string;
}

/** Reads a `changed` line; null when it is not "<field> <number> -> <number>". */
export function parseChange(line: string): DesignChange | null {
  const m = /^\s*([A-Za-z][\w]*)\s+(-?[\d.]+(?:e[+-]?\d+)?)\s*->\s*(-?[\d.]+(?:e[+-]?\d+)?)\s*$/.exec(line);
  if (!m) return null;
  const key = m[1], from = Number(m[2]), to = Number(m[3]);
  if (!Number.isFinite(from) || !Number.isFinite(to)) return null;
  const slider = DESIGN_SLIDERS.find((s) => s.key === key);
  if (!slider) return { key, label: key, from, to, text: `${key}: ${m[2]} → ${m[3]}` };
  const fmt = (v: number): string => formatDesignValue(slider.key, v);
  const d = to - from;
  const amount = slider.unit === 'deg' ? `${Math.abs(d).toFixed(1)}°` : `${(Math.abs(d) * 100).toFixed(1)} cm`;
  const words: Partial<Record<DesignKey, [string, string]>> = { seatDepth_m: ['deeper', 'shallower'], seatWidth_m: ['wider', 'narrower'] };
  const [up, down] = words[slider.key] ?? (slider.unit === 'deg' ? ['more', 'less'] : ['higher', 'lower']);
  const way = d > 0 ? up : down;
  return { key, label: slider.label, from, to, text: `${slider.label}: ${fmt(from)} → ${fmt(to)} (${amount} ${way})` };
}

const mean = (xs: readonly number[]): number | null => {
  const ok = xs.filter((x) => Number.isFinite(x));
  return ok.length ? ok.reduce((a, b) => a + b, 0) / ok.length : null;
};

/** The search's answer as the page shows it. */
export interface SuggestionSummary {
  /** mean over the bodies of the score (E without the pressure term, 0-100), before and after; null when absent */
  before: number | null;
  after: number | null;
  /** per body, in the order given: [before, after] */
  perBody: [number, number][];
  /** the search's own measure (the score less the distance of measurements outside their target ranges), before and after */
  objectiveBefore: number | null;
  objectiveAfter: number | null;
  changes: { text: string; change: DesignChange | null }[];
  evaluations: number;
  /** true when the search found nothing better than the start */
  unchanged: boolean;
}

export function summariseSuggestion(s: DesignSuggestion): SuggestionSummary {
  const startScores = Array.isArray(s.start?.scores) ? s.start.scores : [];
  const bestScores = Array.isArray(s.best?.scores) ? s.best.scores : [];
  const changed = Array.isArray(s.changed) ? s.changed.filter((c): c is string => typeof c === 'string') : [];
  return {
    before: mean(startScores),
    after: mean(bestScores),
    perBody: startScores.map((b, i) => [b, bestScores[i] ?? NaN] as [number, number]),
    objectiveBefore: Number.isFinite(s.start?.meanScore) ? s.start.meanScore : null,
    objectiveAfter: Number.isFinite(s.best?.meanScore) ? s.best.meanScore : null,
    changes: changed.map((text) => {
      const change = parseChange(text);
      return { text: change ? change.text : text, change };
    }),
    evaluations: Number.isFinite(s.evaluations) ? s.evaluations : 0,
    unchanged: changed.length === 0,
  };
}

/** The other designs a suggestion also searches from, in parallel (the kind's standard designs), without repeats. */
export function otherStarts(start: ChairDesign, candidates: readonly (ChairDesign | null | undefined)[]): ChairDesign[] {
  const out: ChairDesign[] = [];
  for (const c of candidates) {
    if (!c || c.kind !== start.kind || sameDesign(c, start) || out.some((o) => sameDesign(o, c))) continue;
    out.push(c);
  }
  return out;
}

/** A change line as the core writes it ("seatHeight_m 0.46 -> 0.43": %.3g). */
const changeLine = (key: string, a: number, b: number): string => `${key} ${Number(a.toPrecision(3))} -> ${Number(b.toPrecision(3))}`;

/**
 * One suggestion from searches started at different designs (the first at the sliders' design): the best
 * design any found (by the search's own objective; a tie goes to the first), the sliders' design and
 * score as the start, and the change from the sliders' design to it. Null when none gave an answer.
 */
export function combineSuggestions(searches: readonly (DesignSuggestion | null)[]): (DesignSuggestion & { from: number }) | null {
  const first = searches[0];
  if (!first) return null;
  let from = 0;
  searches.forEach((s, i) => { if (s && s.best.meanScore > (searches[from] as DesignSuggestion).best.meanScore) from = i; });
  const best = (searches[from] as DesignSuggestion).best;
  const changed = from === 0 ? first.changed : DESIGN_SLIDERS
    .filter((k) => typeof first.start.design[k.key] === 'number' && typeof best.design[k.key] === 'number' &&
      Math.abs((first.start.design[k.key] as number) - (best.design[k.key] as number)) > 1e-4)
    .map((k) => changeLine(k.key, first.start.design[k.key] as number, best.design[k.key] as number));
  const evaluations = searches.reduce((n, s) => n + (s?.evaluations ?? 0), 0);
  return { ...first, best, changed, evaluations, from };
}

/** Plain names of the design fields the generator's messages name. */
const FIELD_WORDS: Record<string, string> = {
  seatHeight_m: 'the seat height', seatDepth_m: 'the seat depth', seatWidth_m: 'the seat width', seatAngle_deg: 'the seat tilt',
  seatToBackAngle_deg: 'the seat-to-back angle', backrestTop_m: 'the backrest top', lumbarHeight_m: 'the lumbar height',
  armrestHeight_m: 'the armrest height', cushionThickness_m: 'the cushion thickness', lumbarDepth_m: 'the lumbar depth',
};

/**
 * The generator's refusal in a shopper's words: the "chairfit generator: chair design: <kind>: " prefix
 * dropped, field names as words, metres as cm ("the seat's rear underside is 15.6 cm above the floor,
 * below the 25.0 cm its base needs (raise the seat height or reduce the seat tilt / the cushion thickness)").
 */
export function designProblem(message: string): string {
  let m = message.replace(/^chairfit generator:\s*/, '').replace(/^chair design:\s*/, '').replace(/^[a-z0-9]+:\s+(?=[a-z])/, '');
  const cm = (x: string): string => `${(Number(x) * 100).toFixed(1)} cm`;
  m = m.replace(/^back recline \([^)]*\) = (-?[\d.]+) is outside \[(-?[\d.]+), (-?[\d.]+)\]/,
    (_all, v: string, lo: string, hi: string) => `the backrest would lean ${Number(v).toFixed(1)}° back from upright (the seat-to-back angle less 90°, plus the seat tilt); chairs are made from ${lo}° to ${hi}°`);
  m = m.replace(/\b(\w+_(m|deg)) = (-?[\d.]+) is outside \[(-?[\d.]+), (-?[\d.]+)\]/g, (_all, key: string, unit: string, v: string, lo: string, hi: string) => {
    const name = FIELD_WORDS[key] ?? key;
    return unit === 'm' ? `${name} of ${cm(v)} is outside ${cm(lo)} to ${cm(hi)}` : `${name} of ${Number(v).toFixed(1)}° is outside ${lo}° to ${hi}°`;
  });
  m = m.replace(/(-?\d*\.?\d+) m\b/g, (_all, x: string) => cm(x));
  m = m.replace(/\b\w+_(m|deg)\b/g, (key) => FIELD_WORDS[key] ?? key);
  m = m.trim();
  m = m.charAt(0).toUpperCase() + m.slice(1);
  return /[.!?]$/.test(m) ? m : `${m}.`;
}
