// The `body` attribute of <chair-fit>: JSON such as {"sex":"female","stature_m":1.65,"mass_kg":62}, with an
// optional age_years and the optional measurements buildBody honours (metres). Checked against the app's
// limits (bodyProfile.ts LIMITS) with one readable sentence per problem; nothing unchecked reaches the core.
import type { BodyParams } from '../../../wasm/js/chairfit.js';
import { LIMITS, MEASUREMENTS } from '../bodyProfile';

export type BodyAttribute = { ok: true; params: BodyParams } | { ok: false; message: string };

const within = (x: number, [lo, hi]: readonly [number, number]): boolean => x >= lo - 1e-9 && x <= hi + 1e-9;

/** Reads the attribute's text. */
export function parseBodyAttribute(text: string): BodyAttribute {
  const fail = (message: string): BodyAttribute => ({ ok: false, message: `The body attribute ${message}` });
  let data: unknown;
  try {
    data = JSON.parse(text);
  } catch {
    return fail('is not JSON; write it as {"sex": "female", "stature_m": 1.65, "mass_kg": 62}.');
  }
  if (typeof data !== 'object' || data === null || Array.isArray(data)) return fail('must be a JSON object such as {"sex": "female", "stature_m": 1.65, "mass_kg": 62}.');
  const d = data as Record<string, unknown>;
  if (d.sex !== 'female' && d.sex !== 'male') return fail('needs "sex": "female" or "male".');
  const num = (k: string): number | null => (typeof d[k] === 'number' && Number.isFinite(d[k]) ? d[k] as number : null);
  const stature = num('stature_m'), mass = num('mass_kg');
  if (stature === null) return fail('needs "stature_m", the height in metres (such as 1.65).');
  if (!within(stature, LIMITS.stature_m)) return fail(`has a stature_m of ${stature}; it must be between ${LIMITS.stature_m[0]} and ${LIMITS.stature_m[1]} metres.`);
  if (mass === null) return fail('needs "mass_kg", the weight in kilograms (such as 62).');
  if (!within(mass, LIMITS.mass_kg)) return fail(`has a mass_kg of ${mass}; it must be between ${LIMITS.mass_kg[0]} and ${LIMITS.mass_kg[1]} kg.`);
  const bmi = mass / (stature * stature);
  if (!within(bmi, LIMITS.bmi)) return fail(`gives a BMI of ${bmi.toFixed(1)}; the body model covers ${LIMITS.bmi[0]} to ${LIMITS.bmi[1]}.`);
  const params: BodyParams = { sex: d.sex, stature_m: stature, mass_kg: mass };
  if (d.age_years !== undefined) {
    const age = num('age_years');
    if (age === null || !within(age, LIMITS.age_years)) return fail(`has an age_years outside ${LIMITS.age_years[0]} to ${LIMITS.age_years[1]}.`);
    params.age_years = age;
  }
  for (const m of MEASUREMENTS) {
    if (d[m.key] === undefined) continue;
    const v = num(m.key);
    if (v === null || !within(v, m.range_m)) return fail(`has a ${m.key} outside ${m.range_m[0]} to ${m.range_m[1]} metres.`);
    params[m.key] = v;
  }
  return { ok: true, params };
}
