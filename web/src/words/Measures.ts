// Numbers with their units for the reader's language and unit system, through Intl.NumberFormat (the
// decimal sign, the unit's spelling and spacing are the language's: "165.0 cm", "165,0 cm", "5 ft 11.5 in"),
// from the metres, kilograms and degrees every API keeps. The unit system (metric or imperial) is the
// reader's choice, apart from the language (a German reader may want inches).
import { CM_PER_INCH, kgToPounds, metresToFeetInches, type UnitSystem } from '../units';

export class Measures {
  private readonly formats = new Map<string, Intl.NumberFormat>();

  constructor(readonly locale: string, readonly units: UnitSystem) {}

  /** The same language in another unit system. */
  withUnits(units: UnitSystem): Measures {
    return units === this.units ? this : new Measures(this.locale, units);
  }

  /** A length: "45.9 cm" (one decimal), or "18.1 in" below 3 ft and "5 ft 11.5 in" from 3 ft on; "–" for no number. */
  length(m: number | null | undefined): string {
    if (m === null || m === undefined || !Number.isFinite(m)) return '–';
    if (this.units === 'metric') return this.unit('centimeter', m * 100, 1, 1);
    const inches = m * 100 / CM_PER_INCH;
    if (Math.abs(inches) < 36) return this.unit('inch', inches, 1, 1);
    const { ft, in: rest } = metresToFeetInches(m, 0.5);
    return `${this.unit('foot', ft, 0, 0)} ${this.unit('inch', rest, 0, 1)}`;
  }

  /** A mass: "65.0 kg" or "143.3 lb". */
  mass(kg: number | null | undefined): string {
    if (kg === null || kg === undefined || !Number.isFinite(kg)) return '–';
    return this.units === 'metric' ? this.unit('kilogram', kg, 1, 1) : this.unit('pound', kgToPounds(kg), 1, 1);
  }

  /** A whole-number limit for a range: "120 cm" or "3 ft 11.5 in"; "30 kg" or "67 lb". */
  lengthLimit(m: number): string {
    if (this.units === 'metric') return this.unit('centimeter', m * 100, 0, 1);
    const { ft, in: rest } = metresToFeetInches(m, 0.5);
    return `${this.unit('foot', ft, 0, 0)} ${this.unit('inch', rest, 0, 1)}`;
  }

  massLimit(kg: number): string {
    return this.units === 'metric' ? this.unit('kilogram', kg, 0, 1) : this.unit('pound', kgToPounds(kg), 0, 1);
  }

  /** An angle in whole degrees: "25°". */
  angle(deg: number): string {
    return this.unit('degree', Math.round(deg), 0, 0, 'narrow');
  }

  /** An area in cm² (square inches imperial), whole numbers: "1,240 cm²". */
  area(m2: number): string {
    const metric = this.units === 'metric';
    const value = metric ? m2 * 1e4 : m2 * 1e4 / (CM_PER_INCH * CM_PER_INCH);
    return `${this.number(value, 0, 0)} ${metric ? 'cm²' : 'in²'}`;
  }

  /** A pressure in kPa, one decimal: "6.2 kPa". */
  pressure(kPa: number): string {
    return `${this.number(kPa, 1, 1)} kPa`;
  }

  /** A plain number in the language's digits. */
  number(x: number, minDecimals = 0, maxDecimals = 1): string {
    return this.format(`n:${minDecimals}:${maxDecimals}`, () => ({ minimumFractionDigits: minDecimals, maximumFractionDigits: maxDecimals })).format(x);
  }

  /** Words joined as the language lists them: "a, b and c". */
  list(items: readonly string[]): string {
    return typeof Intl.ListFormat === 'function' ? new Intl.ListFormat(this.locale, { type: 'conjunction' }).format(items) : items.join(', ');
  }

  private unit(unit: string, x: number, minDecimals: number, maxDecimals: number, display: 'short' | 'narrow' = 'short'): string {
    return this.format(`${unit}:${minDecimals}:${maxDecimals}:${display}`, () => ({
      style: 'unit', unit, unitDisplay: display, minimumFractionDigits: minDecimals, maximumFractionDigits: maxDecimals,
    })).format(x);
  }

  private format(key: string, options: () => Intl.NumberFormatOptions): Intl.NumberFormat {
    let f = this.formats.get(key);
    if (!f) {
      f = new Intl.NumberFormat(this.locale, options());
      this.formats.set(key, f);
    }
    return f;
  }
}
