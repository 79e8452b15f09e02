// A fit as a link: the body's numbers and the chair in the URL's fragment (the part after "#", which the
// browser never sends to a server), so that the link opens the app on the same fit. A catalogue chair
// travels by its id, a designed chair by its design (every generator parameter); a chair or an avatar
// file of the user's own cannot travel in a link (it never leaves the device). The numbers are in the
// API's units (metres, kilograms, years, degrees), written with the fewest digits that give back the same
// 32-bit float the core computes with, so the link rebuilds exactly the body and the chair it names.
//   #fit=1&sex=female&stature_m=1.65&mass_kg=65&age_years=35&chair=office&seat=0
//   #fit=1&sex=male&stature_m=1.756&mass_kg=85.5&age_years=40&chair=design&d.kind=office&d.seatHeight_m=0.42&...
import type { ChairDesign } from '../../wasm/js/chairfit.js';
import { LIMITS, MEASUREMENTS, type BodyValues, type MeasurementKey } from './bodyProfile';

/** The chair a link names. */
export type SharedChair = { catalogue: string } | { design: ChairDesign };

export interface SharedFit {
  body: BodyValues;
  chair: SharedChair;
  /** 0-based seat of a chair with several */
  seat: number;
}

/** The fragment's format version. */
export const SHARE_VERSION = '1';
const CATALOGUE_ID = /^[a-z0-9][a-z0-9_-]{0,39}$/;
const DESIGN_KEY = /^[A-Za-z][A-Za-z0-9_]{0,39}$/;
const DESIGN_TEXT = /^[A-Za-z0-9 _-]{0,40}$/;
const MAX_DESIGN_FIELDS = 60;
const MAX_SEAT = 31;

/** The shortest decimal that reads back as the same 32-bit float as `x` (the core's precision). */
export function floatText(x: number): string {
  const f = Math.fround(x);
  for (let p = 1; p <= 9; p++) {
    const s = Number(f.toPrecision(p));
    if (Math.fround(s) === f) return String(s);
  }
  return String(f);
}

/** The fragment (without "#") for a fit. */
export function shareFragment(fit: SharedFit): string {
  const q = new URLSearchParams();
  q.set('fit', SHARE_VERSION);
  const b = fit.body;
  q.set('sex', b.sex);
  q.set('stature_m', floatText(b.stature_m));
  q.set('mass_kg', floatText(b.mass_kg));
  q.set('age_years', floatText(b.age_years));
  for (const m of MEASUREMENTS) {
    const v = b.measurements[m.key];
    if (v !== undefined) q.set(m.key, floatText(v));
  }
  if ('catalogue' in fit.chair) {
    q.set('chair', fit.chair.catalogue);
  } else {
    q.set('chair', 'design');
    for (const [k, v] of Object.entries(fit.chair.design)) {
      if (typeof v === 'number' && Number.isFinite(v)) q.set(`d.${k}`, floatText(v));
      else if (typeof v === 'boolean' || typeof v === 'string') q.set(`d.${k}`, String(v));
    }
  }
  q.set('seat', String(fit.seat));
  return q.toString();
}

/** A whole link: `base` (the page's address) with the fit in its fragment. */
export function shareUrl(base: string, fit: SharedFit): string {
  const u = new URL(base);
  u.hash = shareFragment(fit);
  return u.toString();
}

/** What a fragment holds: no fit (null), a fit, or the reason the fit in it cannot be read. */
export type ShareReading = { fit: SharedFit } | { error: string } | null;

const between = (x: number, [lo, hi]: readonly [number, number]): boolean => Number.isFinite(x) && x >= lo - 1e-9 && x <= hi + 1e-9;

function numberOf(q: URLSearchParams, key: string): number {
  const s = q.get(key);
  return s === null || s.trim() === '' || !/^-?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i.test(s.trim()) ? NaN : Number(s);
}

function readBody(q: URLSearchParams): BodyValues | string {
  const sex = q.get('sex');
  if (sex !== 'female' && sex !== 'male') return 'the sex must be female or male';
  const stature = numberOf(q, 'stature_m'), mass = numberOf(q, 'mass_kg'), age = numberOf(q, 'age_years');
  if (!between(stature, LIMITS.stature_m)) return `the height must be ${LIMITS.stature_m[0]}–${LIMITS.stature_m[1]} m`;
  if (!between(mass, LIMITS.mass_kg)) return `the weight must be ${LIMITS.mass_kg[0]}–${LIMITS.mass_kg[1]} kg`;
  if (!between(age, LIMITS.age_years)) return `the age must be ${LIMITS.age_years[0]}–${LIMITS.age_years[1]} years`;
  const bmi = mass / (stature * stature);
  if (!between(bmi, LIMITS.bmi)) return `a BMI of ${bmi.toFixed(1)} is outside the body model's ${LIMITS.bmi[0]}–${LIMITS.bmi[1]}`;
  const measurements: Partial<Record<MeasurementKey, number>> = {};
  for (const m of MEASUREMENTS) {
    if (!q.has(m.key)) continue;
    const v = numberOf(q, m.key);
    if (!between(v, m.range_m)) return `${m.label.toLowerCase()} must be ${m.range_m[0]}–${m.range_m[1]} m`;
    measurements[m.key] = v;
  }
  return { sex, stature_m: stature, mass_kg: mass, age_years: age, measurements };
}

function readDesign(q: URLSearchParams): ChairDesign | string {
  const design: Record<string, unknown> = {};
  let fields = 0;
  for (const [key, value] of q) {
    if (!key.startsWith('d.')) continue;
    const k = key.slice(2);
    if (!DESIGN_KEY.test(k) || ++fields > MAX_DESIGN_FIELDS) return `the design field "${k.slice(0, 40)}" is not one chairfit knows`;
    if (value === 'true' || value === 'false') design[k] = value === 'true';
    else if (/^-?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i.test(value)) design[k] = Number(value);
    else if (DESIGN_TEXT.test(value)) design[k] = value;
    else return `the design field ${k} has a value chairfit cannot read`;
  }
  if (typeof design.kind !== 'string' || design.kind === '') return 'the design does not say what kind of chair it is';
  return design as ChairDesign;
}

/** Reads a fragment (`location.hash`, with or without "#"). Never throws. */
export function readShareFragment(hash: string): ShareReading {
  const text = hash.startsWith('#') ? hash.slice(1) : hash;
  if (text.length > 4000) return { error: 'The link is too long to be a chairfit fit.' };
  const q = new URLSearchParams(text);
  if (!q.has('fit')) return null;
  if (q.get('fit') !== SHARE_VERSION) return { error: `The link is of a newer chairfit (format ${q.get('fit')?.slice(0, 8)}); this one reads format ${SHARE_VERSION}.` };
  const body = readBody(q);
  if (typeof body === 'string') return { error: `The body in the link cannot be used: ${body}.` };
  const chair = q.get('chair') ?? '';
  let shared: SharedChair;
  if (chair === 'design') {
    const design = readDesign(q);
    if (typeof design === 'string') return { error: `The chair design in the link cannot be used: ${design}.` };
    shared = { design };
  } else if (CATALOGUE_ID.test(chair)) {
    shared = { catalogue: chair };
  } else {
    return { error: 'The link does not name a chair.' };
  }
  const seatText = q.get('seat') ?? '0';
  const seat = /^\d{1,2}$/.test(seatText) ? Number(seatText) : NaN;
  if (!(seat >= 0 && seat <= MAX_SEAT)) return { error: 'The seat in the link is not a seat number.' };
  return { fit: { body, chair: shared, seat } };
}
