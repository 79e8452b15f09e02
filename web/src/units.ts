// Metric (cm, kg) and imperial (ft + in, lb) for the body's numbers: conversions, parsing what people
// type, and formatting. The app keeps metres and kilograms; only the inputs and labels change units.

export type UnitSystem = 'metric' | 'imperial';

export const CM_PER_INCH = 2.54;
export const KG_PER_POUND = 0.45359237;

/** A number as people type it: "72", "72.5", "72,5", " 72 "; NaN for empty or anything else. */
export function parseNumber(text: string): number {
  const t = text.trim().replace(',', '.');
  if (!/^[+-]?(\d+\.?\d*|\.\d+)$/.test(t)) return NaN;
  return Number(t);
}

/** Rounds to `step` (e.g. 0.1 or 0.5) without float noise (0.30000000000000004). */
export function roundTo(x: number, step: number): number {
  const decimals = Math.max(0, Math.ceil(-Math.log10(step) - 1e-9));
  return Number((Math.round(x / step) * step).toFixed(decimals));
}

/** Metres to feet and inches, the inches rounded to `step` (a rounding up to 12 in carries into the feet). */
export function metresToFeetInches(m: number, step = 0.5): { ft: number; in: number } {
  let totalIn = roundTo(m * 100 / CM_PER_INCH, step);
  if (totalIn < 0) totalIn = 0;
  const ft = Math.floor(totalIn / 12 + 1e-9);
  return { ft, in: roundTo(totalIn - ft * 12, step) };
}

export const feetInchesToMetres = (ft: number, inches: number): number => (ft * 12 + inches) * CM_PER_INCH / 100;
export const kgToPounds = (kg: number): number => kg / KG_PER_POUND;
export const poundsToKg = (lb: number): number => lb * KG_PER_POUND;

/** A number with at most `decimals` decimals and no trailing zeros: 72, 72.5. */
export function trimNumber(x: number, decimals = 1): string {
  return String(Number(x.toFixed(decimals)));
}

/** A stature or other body length for display: "163.0 cm", or "5 ft 4 in" / "16.9 in" (below 3 ft, inches only). */
export function formatLength(m: number | null | undefined, units: UnitSystem): string {
  if (m === null || m === undefined || !Number.isFinite(m)) return '–';
  if (units === 'metric') return `${(m * 100).toFixed(1)} cm`;
  const inches = m * 100 / CM_PER_INCH;
  if (inches < 36) return `${inches.toFixed(1)} in`;
  const { ft, in: rest } = metresToFeetInches(m, 0.5);
  return `${ft} ft ${trimNumber(rest)} in`;
}

/** A mass for display: "68.0 kg" or "149.9 lb". */
export function formatMass(kg: number | null | undefined, units: UnitSystem): string {
  if (kg === null || kg === undefined || !Number.isFinite(kg)) return '–';
  return units === 'metric' ? `${kg.toFixed(1)} kg` : `${kgToPounds(kg).toFixed(1)} lb`;
}

/** A length for a range in a message: "120 cm" or "4 ft 0 in"; `short` lengths as inches only ("9.5 in"). */
export function formatLimit(m: number, units: UnitSystem, short = false): string {
  if (units === 'metric') return `${trimNumber(m * 100)} cm`;
  if (short) return `${trimNumber(m * 100 / CM_PER_INCH)} in`;
  const { ft, in: rest } = metresToFeetInches(m, 0.5);
  return `${ft} ft ${trimNumber(rest)} in`;
}

/** A mass for a range in a message: "30 kg" or "67 lb". */
export function formatMassLimit(kg: number, units: UnitSystem): string {
  return units === 'metric' ? `${trimNumber(kg)} kg` : `${trimNumber(kgToPounds(kg))} lb`;
}

/**
 * A range in metres (or kg) as it applies in `units`: imperial limits are moved inward to whole steps
 * (0.5 in, 1 lb), so that the range a message shows is exactly the range accepted.
 */
export function rangeIn(lo: number, hi: number, units: UnitSystem, kind: 'length' | 'mass'): [number, number] {
  if (units === 'metric') return [lo, hi];
  if (kind === 'mass') return [poundsToKg(Math.ceil(kgToPounds(lo) - 1e-9)), poundsToKg(Math.floor(kgToPounds(hi) + 1e-9))];
  const toIn = (m: number): number => m * 100 / CM_PER_INCH;
  const toM = (i: number): number => i * CM_PER_INCH / 100;
  return [toM(Math.ceil(toIn(lo) * 2 - 1e-9) / 2), toM(Math.floor(toIn(hi) * 2 + 1e-9) / 2)];
}

/** Imperial where people measure in feet and pounds (the browser's language en-US, en-LR, my); metric everywhere else. */
export function localUnits(language: string = typeof navigator !== 'undefined' ? navigator.language : ''): UnitSystem {
  const lang = (language || '').toLowerCase();
  return /^en-(us|lr)$|^my\b/.test(lang) ? 'imperial' : 'metric';
}
