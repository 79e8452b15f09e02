// The <chair-fit> body attribute (web/src/embed/embedBody.ts): the documented JSON read and checked against
// the app's limits, one sentence naming the field for each problem.
import { describe, expect, it } from 'vitest';
import { parseBodyAttribute } from '../../web/src/embed/embedBody';

const params = { sex: 'female' as const, stature_m: 1.65, mass_kg: 62 };

describe('parseBodyAttribute', () => {
  it('reads the documented form and the optional age and measurements', () => {
    expect(parseBodyAttribute('{"sex":"female","stature_m":1.65,"mass_kg":62}')).toEqual({ ok: true, params });
    const r = parseBodyAttribute('{"sex":"male","stature_m":1.8,"mass_kg":80,"age_years":50,"poplitealHeight_m":0.45}');
    expect(r).toEqual({ ok: true, params: { sex: 'male', stature_m: 1.8, mass_kg: 80, age_years: 50, poplitealHeight_m: 0.45 } });
  });
  it('says what is wrong, in one sentence naming the field', () => {
    const msg = (t: string): string => { const r = parseBodyAttribute(t); if (r.ok) throw new Error('accepted'); return r.message; };
    expect(msg('{sex: female}')).toMatch(/not JSON/);
    expect(msg('[1]')).toMatch(/JSON object/);
    expect(msg('{"stature_m":1.7,"mass_kg":70}')).toMatch(/"sex"/);
    expect(msg('{"sex":"female","stature_m":165,"mass_kg":62}')).toMatch(/stature_m of 165.*between 1.2 and 2.2 metres/);
    expect(msg('{"sex":"female","stature_m":1.65}')).toMatch(/mass_kg/);
    expect(msg('{"sex":"female","stature_m":1.3,"mass_kg":190}')).toMatch(/BMI of 112.4/);
    expect(msg('{"sex":"female","stature_m":1.65,"mass_kg":62,"age_years":5}')).toMatch(/age_years/);
    expect(msg('{"sex":"female","stature_m":1.65,"mass_kg":62,"hipBreadthSitting_m":2}')).toMatch(/hipBreadthSitting_m/);
  });
});
