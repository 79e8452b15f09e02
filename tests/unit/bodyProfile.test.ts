// Reading the body form: both unit systems, a message per field, the core's BMI range, round trips.
import { describe, expect, it } from 'vitest';
import { bodyFormOf, bodyParamsOf, readBodyForm, sameBody, sanitiseProfile, type BodyForm } from '../../web/src/bodyProfile';

const metric = (over: Partial<BodyForm> = {}): BodyForm => ({ sex: 'female', height: { cm: '163' }, weight: '68', age: '40', measurements: {}, ...over });

describe('readBodyForm', () => {
  it('reads a metric body', () => {
    const r = readBodyForm(metric(), 'metric');
    expect(r.errors).toEqual({});
    expect(r.values).toEqual({ sex: 'female', stature_m: 1.63, mass_kg: 68, age_years: 40, measurements: {} });
  });

  it('reads an imperial body: 5 ft 8 in, 150 lb; empty inches are 0', () => {
    const r = readBodyForm({ ...metric(), height: { ft: '5', in: '8' }, weight: '150' }, 'imperial');
    expect(r.values?.stature_m).toBeCloseTo(1.7272, 4);
    expect(r.values?.mass_kg).toBeCloseTo(68.039, 3);
    expect(readBodyForm({ ...metric(), height: { ft: '6', in: '' }, weight: '180' }, 'imperial').values?.stature_m).toBeCloseTo(1.8288, 4);
  });

  it('says what is wrong with each field, in the units shown', () => {
    const cases: [BodyForm, 'metric' | 'imperial', string, RegExp][] = [
      [metric({ height: { cm: '' } }), 'metric', 'height', /Enter your height in centimetres/],
      [metric({ height: { cm: 'tall' } }), 'metric', 'height', /number of centimetres/],
      [metric({ height: { cm: '1.75' } }), 'metric', 'height', /between 120 and 220 cm/],
      [metric({ height: { cm: '230' } }), 'metric', 'height', /between 120 and 220 cm/],
      [metric({ height: { ft: '5', in: '13' } }), 'imperial', 'height', /under 12/],
      [metric({ height: { ft: '5.5', in: '' } }), 'imperial', 'height', /whole feet/],
      [metric({ height: { ft: '8', in: '0' } }), 'imperial', 'height', /between 3 ft 11\.5 in and 7 ft 2\.5 in/],
      [metric({ weight: '' }), 'metric', 'weight', /kilograms/],
      [metric({ weight: '20' }), 'metric', 'weight', /between 30 and 200 kg/],
      [metric({ weight: '500' }), 'imperial', 'weight', /between 67 and 440 lb/],
      [metric({ age: '12' }), 'metric', 'age', /between 18 and 90 years/],
      [metric({ age: 'old' }), 'metric', 'age', /number of years/],
      [metric({ height: { cm: '150' }, weight: '190' }), 'metric', 'weight', /BMI of 84\.4.*12 to 70/],
      [metric({ measurements: { poplitealHeight_m: '4' } }), 'metric', 'poplitealHeight_m', /Popliteal height must be between 28 and 60 cm/],
      [metric({ measurements: { hipBreadthSitting_m: 'wide' } }), 'metric', 'hipBreadthSitting_m', /must be a number/],
    ];
    for (const [form, units, field, pattern] of cases) {
      const r = readBodyForm(form, units);
      expect(r.values, JSON.stringify(form)).toBeNull();
      expect(Object.keys(r.errors), JSON.stringify(form)).toEqual([field]);
      expect(r.errors[field as keyof typeof r.errors]).toMatch(pattern);
    }
  });

  it('takes optional measurements in cm or inches and leaves empty ones out', () => {
    const m = readBodyForm(metric({ measurements: { poplitealHeight_m: '42', elbowRestHeight_m: ' ' } }), 'metric');
    expect(m.values?.measurements).toEqual({ poplitealHeight_m: 0.42 });
    const i = readBodyForm({ ...metric({ measurements: { buttockPoplitealLength_m: '19' } }), height: { ft: '5', in: '4' }, weight: '150' }, 'imperial');
    expect(i.values?.measurements.buttockPoplitealLength_m).toBeCloseTo(0.4826, 4);
    expect(bodyParamsOf(m.values!)).toEqual({ sex: 'female', stature_m: 1.63, mass_kg: 68, age_years: 40, poplitealHeight_m: 0.42 });
  });

  it('round-trips stored values through the form in both systems (to display rounding)', () => {
    const values = { sex: 'male' as const, stature_m: 1.7813, mass_kg: 81.26, age_years: 52, measurements: { hipBreadthSitting_m: 0.391 } };
    for (const units of ['metric', 'imperial'] as const) {
      const back = readBodyForm(bodyFormOf(values, units), units).values!;
      expect(Math.abs(back.stature_m - values.stature_m)).toBeLessThan(units === 'metric' ? 0.0006 : 0.0064);
      expect(Math.abs(back.mass_kg - values.mass_kg)).toBeLessThan(0.06);
      expect(back.age_years).toBe(52);
      expect(Math.abs(back.measurements.hipBreadthSitting_m! - 0.391)).toBeLessThan(0.0013);
    }
    expect(bodyFormOf(values, 'imperial').height).toEqual({ ft: '5', in: '10' });
    expect(sameBody(values, { ...values })).toBe(true);
    expect(sameBody(values, { ...values, measurements: {} })).toBe(false);
  });
});

describe('sanitiseProfile', () => {
  it('keeps a good stored body and drops bad ones or bad fields', () => {
    const good = { id: 'a', name: '  My   body ', sex: 'male', stature_m: 1.8, mass_kg: 80, age_years: 30, measurements: { poplitealHeight_m: 0.44, hipBreadthSitting_m: 9 } };
    expect(sanitiseProfile(good)).toEqual({ id: 'a', name: 'My body', sex: 'male', stature_m: 1.8, mass_kg: 80, age_years: 30, measurements: { poplitealHeight_m: 0.44 } });
    for (const bad of [null, 3, 'x', { ...good, sex: 'x' }, { ...good, stature_m: '1.8' }, { ...good, stature_m: 175 }, { ...good, id: '' }]) {
      expect(sanitiseProfile(bad), JSON.stringify(bad)).toBeNull();
    }
  });
});
