// A saved body ("Me", "Partner", ...): sex, stature, mass, age and optional measurements, in metres and
// kilograms; reading it from the form's text in either unit system, with one readable message per field.
// The limits are the app's (adults, 120-220 cm, 30-200 kg, 18-90 years), inside what the core's buildBody
// accepts (1.0-2.3 m, 25-250 kg, 16-110 years, a BMI of 12-70, measurements below the stature).
import type { BodyParams } from '../../wasm/js/chairfit.js';
import {
  feetInchesToMetres,
  formatLength,
  formatLimit,
  formatMass,
  formatMassLimit,
  kgToPounds,
  metresToFeetInches,
  parseNumber,
  poundsToKg,
  rangeIn,
  trimNumber,
  type UnitSystem,
} from './units';

export type Sex = 'female' | 'male';

/** The measurements buildBody honours when given (ANSUR II definitions). */
export type MeasurementKey = 'poplitealHeight_m' | 'buttockPoplitealLength_m' | 'hipBreadthSitting_m' | 'elbowRestHeight_m';

export interface BodyValues {
  sex: Sex;
  stature_m: number;
  mass_kg: number;
  age_years: number;
  /** only those the user gave */
  measurements: Partial<Record<MeasurementKey, number>>;
}

export interface BodyProfile extends BodyValues {
  id: string;
  name: string;
}

export const LIMITS = {
  stature_m: [1.2, 2.2],
  mass_kg: [30, 200],
  age_years: [18, 90],
  /** the core's: mass / stature squared */
  bmi: [12, 70],
} as const;

export interface MeasurementInfo {
  key: MeasurementKey;
  label: string;
  hint: string;
  range_m: readonly [number, number];
  /** the avatar report's anthropometry field that measures it */
  reportKey: string;
}

export const MEASUREMENTS: readonly MeasurementInfo[] = [
  { key: 'poplitealHeight_m', label: 'Popliteal height', hint: 'seated, feet flat: floor to the back of the knee', range_m: [0.28, 0.6], reportKey: 'poplitealHeight_m' },
  { key: 'buttockPoplitealLength_m', label: 'Buttock to back of knee', hint: 'seated: back of the buttocks to the back of the knee', range_m: [0.35, 0.65], reportKey: 'buttockPoplitealLength_m' },
  { key: 'hipBreadthSitting_m', label: 'Hip breadth, seated', hint: 'the widest part of the hips when seated', range_m: [0.25, 0.7], reportKey: 'hipBreadthSitting_m' },
  { key: 'elbowRestHeight_m', label: 'Elbow rest height', hint: 'seated, upper arm down: seat to the underside of the elbow', range_m: [0.1, 0.4], reportKey: 'sittingElbowHeight_m' },
];

/** The first bodies offered: the first is "Me"; "Add" suggests the next. */
export const SUGGESTED_BODIES: readonly Omit<BodyProfile, 'id'>[] = [
  { name: 'Me', sex: 'female', stature_m: 1.65, mass_kg: 65, age_years: 35, measurements: {} },
  { name: 'Partner', sex: 'male', stature_m: 1.78, mass_kg: 80, age_years: 35, measurements: {} },
];

/** The form's text, as typed. */
export interface BodyForm {
  sex: Sex;
  height: { cm: string } | { ft: string; in: string };
  weight: string;
  age: string;
  measurements: Partial<Record<MeasurementKey, string>>;
}

export type FieldKey = 'height' | 'weight' | 'age' | MeasurementKey;

export interface FormReading {
  /** null when a field has an error */
  values: BodyValues | null;
  errors: Partial<Record<FieldKey, string>>;
}

const between = (x: number, [lo, hi]: readonly [number, number]): boolean => x >= lo - 1e-9 && x <= hi + 1e-9;

/** A number read from a field, or the sentence saying what is wrong with it. */
type Read = { value: number; error?: undefined } | { value: number; error: string };
const bad = (error: string): Read => ({ value: NaN, error });

/** The height in metres, from cm or from ft and in. */
function readHeight(height: BodyForm['height'], units: UnitSystem): Read {
  const range = rangeIn(LIMITS.stature_m[0], LIMITS.stature_m[1], units, 'length');
  const rangeText = `${units === 'metric' ? trimNumber(range[0] * 100) : formatLimit(range[0], units)} and ${formatLimit(range[1], units)}`;
  let stature: number;
  if ('cm' in height) {
    const cm = parseNumber(height.cm);
    if (height.cm.trim() === '') return bad('Enter your height in centimetres.');
    if (!Number.isFinite(cm)) return bad('Height must be a number of centimetres, such as 172.');
    stature = cm / 100;
  } else {
    const ftText = height.ft.trim(), inText = height.in.trim();
    const ft = parseNumber(ftText), inches = inText === '' ? 0 : parseNumber(inText);
    if (ftText === '' && inText === '') return bad('Enter your height in feet and inches.');
    if (!Number.isFinite(ft) || !Number.isFinite(inches) || !Number.isInteger(ft)) return bad('Enter whole feet and a number of inches, such as 5 ft 8 in.');
    if (inches < 0 || inches >= 12) return bad('Inches must be from 0 to under 12.');
    stature = feetInchesToMetres(ft, inches);
  }
  return between(stature, range) ? { value: stature } : bad(`Height must be between ${rangeText}.`);
}

/** The weight in kilograms, from kg or lb. */
function readWeight(text: string, units: UnitSystem): Read {
  const range = rangeIn(LIMITS.mass_kg[0], LIMITS.mass_kg[1], units, 'mass');
  const w = parseNumber(text);
  const unitWord = units === 'metric' ? 'kilograms' : 'pounds';
  if (text.trim() === '') return bad(`Enter your weight in ${unitWord}.`);
  if (!Number.isFinite(w)) return bad(`Weight must be a number of ${unitWord}, such as ${units === 'metric' ? '70' : '155'}.`);
  const mass = units === 'metric' ? w : poundsToKg(w);
  if (!between(mass, range)) {
    return bad(`Weight must be between ${units === 'metric' ? trimNumber(range[0]) : trimNumber(kgToPounds(range[0]))} and ${formatMassLimit(range[1], units)}.`);
  }
  return { value: mass };
}

function readAge(text: string): Read {
  const a = parseNumber(text);
  if (text.trim() === '') return bad('Enter your age in years.');
  if (!Number.isFinite(a)) return bad('Age must be a number of years, such as 40.');
  if (!between(a, LIMITS.age_years)) return bad(`Age must be between ${LIMITS.age_years[0]} and ${LIMITS.age_years[1]} years (the body model is of adults).`);
  return { value: a };
}

/** The optional measurements given (metres), and an error per field that is not empty and not right. */
function readMeasurements(form: BodyForm, units: UnitSystem, errors: Partial<Record<FieldKey, string>>): Partial<Record<MeasurementKey, number>> {
  const measurements: Partial<Record<MeasurementKey, number>> = {};
  for (const m of MEASUREMENTS) {
    const text = (form.measurements[m.key] ?? '').trim();
    if (text === '') continue;
    const x = parseNumber(text);
    const range = rangeIn(m.range_m[0], m.range_m[1], units, 'length');
    const lo = units === 'metric' ? trimNumber(range[0] * 100) : trimNumber(range[0] * 100 / 2.54);
    const rangeText = `${lo} and ${formatLimit(range[1], units, true)}`;
    if (!Number.isFinite(x)) { errors[m.key] = `${m.label} must be a number (or leave it empty).`; continue; }
    const metres = units === 'metric' ? x / 100 : x * 2.54 / 100;
    if (!between(metres, range)) { errors[m.key] = `${m.label} must be between ${rangeText} (or leave it empty).`; continue; }
    measurements[m.key] = metres;
  }
  return measurements;
}

/** Reads and checks the form in the given units. */
export function readBodyForm(form: BodyForm, units: UnitSystem): FormReading {
  const errors: Partial<Record<FieldKey, string>> = {};
  const height = readHeight(form.height, units), weight = readWeight(form.weight, units), age = readAge(form.age);
  if (height.error) errors.height = height.error;
  if (weight.error) errors.weight = weight.error;
  if (age.error) errors.age = age.error;
  const stature = height.value, mass = weight.value;
  // The core's BMI range, said in the user's words.
  if (!errors.height && !errors.weight) {
    const bmi = mass / (stature * stature);
    if (!between(bmi, LIMITS.bmi)) {
      errors.weight = `${formatMass(mass, units)} at ${formatLength(stature, units)} is a BMI of ${bmi.toFixed(1)}; ` +
        `the body model covers a BMI of ${LIMITS.bmi[0]} to ${LIMITS.bmi[1]}. Check the height and the weight.`;
    }
  }
  const measurements = readMeasurements(form, units, errors);
  const ok = Object.keys(errors).length === 0;
  return { values: ok ? { sex: form.sex, stature_m: stature, mass_kg: mass, age_years: age.value, measurements } : null, errors };
}

/** The form's text for stored values, in the given units (the inverse of readBodyForm up to rounding). */
export function bodyFormOf(values: BodyValues, units: UnitSystem): BodyForm {
  const measurements: Partial<Record<MeasurementKey, string>> = {};
  for (const m of MEASUREMENTS) {
    const v = values.measurements[m.key];
    if (v !== undefined) measurements[m.key] = units === 'metric' ? trimNumber(v * 100) : trimNumber(v * 100 / 2.54);
  }
  if (units === 'metric') {
    return { sex: values.sex, height: { cm: trimNumber(values.stature_m * 100) }, weight: trimNumber(values.mass_kg), age: trimNumber(values.age_years, 0), measurements };
  }
  const { ft, in: inches } = metresToFeetInches(values.stature_m, 0.5);
  return { sex: values.sex, height: { ft: String(ft), in: trimNumber(inches) }, weight: trimNumber(kgToPounds(values.mass_kg)), age: trimNumber(values.age_years, 0), measurements };
}

/** The core's parameters for a body. */
export function bodyParamsOf(values: BodyValues): BodyParams {
  return { sex: values.sex, stature_m: values.stature_m, mass_kg: values.mass_kg, age_years: values.age_years, ...values.measurements };
}

/** The identity of a body from numbers (the fits made for it are kept under it): "numbers:<params>". */
export function bodyKeyOf(params: BodyParams): string {
  return `numbers:${JSON.stringify(params)}`;
}

/** The numbers of a body from its key (bodyKeyOf), as BodyValues; null for another kind of body (a file). */
export function valuesOfBodyKey(key: string): BodyValues | null {
  if (!key.startsWith('numbers:')) return null;
  let p: Partial<BodyParams> & Record<string, unknown>;
  try { p = JSON.parse(key.slice('numbers:'.length)) as typeof p; } catch { return null; }
  if ((p.sex !== 'female' && p.sex !== 'male') || typeof p.stature_m !== 'number' || typeof p.mass_kg !== 'number') return null;
  const measurements: Partial<Record<MeasurementKey, number>> = {};
  for (const m of MEASUREMENTS) if (typeof p[m.key] === 'number') measurements[m.key] = p[m.key] as number;
  return { sex: p.sex, stature_m: p.stature_m, mass_kg: p.mass_kg, age_years: typeof p.age_years === 'number' ? p.age_years : NaN, measurements };
}

/** True when two bodies would build the same (to 0.1 mm, 1 g, 0.01 year). */
export function sameBody(a: BodyValues, b: BodyValues): boolean {
  const close = (x: number | undefined, y: number | undefined, eps: number): boolean =>
    (x === undefined && y === undefined) || (x !== undefined && y !== undefined && Math.abs(x - y) < eps);
  return a.sex === b.sex && close(a.stature_m, b.stature_m, 1e-4) && close(a.mass_kg, b.mass_kg, 1e-3) &&
    close(a.age_years, b.age_years, 1e-2) && MEASUREMENTS.every((m) => close(a.measurements[m.key], b.measurements[m.key], 1e-4));
}

/** A checked copy of something read back from storage, or null when it is not a usable body. */
export function sanitiseProfile(x: unknown): BodyProfile | null {
  if (typeof x !== 'object' || x === null) return null;
  const p = x as Record<string, unknown>;
  const num = (v: unknown): number => (typeof v === 'number' && Number.isFinite(v) ? v : NaN);
  const stature = num(p.stature_m), mass = num(p.mass_kg), age = num(p.age_years);
  if (typeof p.id !== 'string' || !p.id || typeof p.name !== 'string') return null;
  if (p.sex !== 'female' && p.sex !== 'male') return null;
  if (!between(stature, LIMITS.stature_m) || !between(mass, LIMITS.mass_kg) || !between(age, LIMITS.age_years)) return null;
  const measurements: Partial<Record<MeasurementKey, number>> = {};
  const given = (typeof p.measurements === 'object' && p.measurements !== null ? p.measurements : {}) as Record<string, unknown>;
  for (const m of MEASUREMENTS) {
    const v = num(given[m.key]);
    if (between(v, m.range_m)) measurements[m.key] = v;
  }
  return { id: p.id, name: cleanName(p.name) || 'Body', sex: p.sex, stature_m: stature, mass_kg: mass, age_years: age, measurements };
}

/** A body's name as shown: trimmed, single spaces, at most 40 characters. */
export function cleanName(name: string): string {
  return name.replace(/\s+/g, ' ').trim().slice(0, 40);
}
