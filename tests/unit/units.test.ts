// Unit conversions and the numbers people type.
import { describe, expect, it } from 'vitest';
import {
  feetInchesToMetres, formatLength, formatLimit, formatMass, kgToPounds, metresToFeetInches, parseNumber, poundsToKg, rangeIn, roundTo,
} from '../../web/src/units';

describe('units', () => {
  it('parses numbers as typed, with a decimal point or comma', () => {
    expect(parseNumber('72')).toBe(72);
    expect(parseNumber(' 72.5 ')).toBe(72.5);
    expect(parseNumber('72,5')).toBe(72.5);
    expect(parseNumber('.5')).toBe(0.5);
    for (const bad of ['', ' ', 'abc', '7 2', '1e3', '72kg', '--1', '1.2.3']) expect(parseNumber(bad), bad).toBeNaN();
  });

  it('converts feet and inches both ways, carrying a rounding up to 12 inches into the feet', () => {
    expect(feetInchesToMetres(5, 10)).toBeCloseTo(1.778, 4);
    expect(metresToFeetInches(1.778)).toEqual({ ft: 5, in: 10 });
    expect(metresToFeetInches(1.8288)).toEqual({ ft: 6, in: 0 });   // exactly 6 ft
    expect(metresToFeetInches(1.8270)).toEqual({ ft: 6, in: 0 });   // 71.93 in rounds to 72
    expect(metresToFeetInches(1.65)).toEqual({ ft: 5, in: 5 });     // 64.96 in
    expect(roundTo(0.1 + 0.2, 0.1)).toBe(0.3);
  });

  it('converts pounds and kilograms', () => {
    expect(kgToPounds(100)).toBeCloseTo(220.462, 3);
    expect(poundsToKg(kgToPounds(68))).toBeCloseTo(68, 10);
  });

  it('formats lengths and masses in both systems', () => {
    expect(formatLength(1.63, 'metric')).toBe('163.0 cm');
    expect(formatLength(1.63, 'imperial')).toBe('5 ft 4 in');
    expect(formatLength(0.43, 'imperial')).toBe('16.9 in');
    expect(formatLength(null, 'metric')).toBe('–');
    expect(formatMass(68, 'metric')).toBe('68.0 kg');
    expect(formatMass(68, 'imperial')).toBe('149.9 lb');
  });

  it('moves imperial limits inward to whole steps, so that the range said is the range accepted', () => {
    const [lo, hi] = rangeIn(1.2, 2.2, 'imperial', 'length');
    expect(lo).toBeGreaterThanOrEqual(1.2);
    expect(hi).toBeLessThanOrEqual(2.2);
    expect(formatLimit(lo, 'imperial')).toBe('3 ft 11.5 in');
    expect(formatLimit(hi, 'imperial')).toBe('7 ft 2.5 in');
    const [mlo, mhi] = rangeIn(30, 200, 'imperial', 'mass');
    expect(kgToPounds(mlo)).toBeCloseTo(67, 9);
    expect(kgToPounds(mhi)).toBeCloseTo(440, 9);
    expect(rangeIn(1.2, 2.2, 'metric', 'length')).toEqual([1.2, 2.2]);
  });
});
