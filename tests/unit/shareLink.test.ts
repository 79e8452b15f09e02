// The fit in a link (web/src/shareLink.ts): the fragment reads back as the same body and chair, to the
// core's float precision; a catalogue chair by id, a design by every parameter; anything else in a
// fragment is refused with a reason, never half-read.
import { describe, expect, it } from 'vitest';
import { floatText, readShareFragment, shareFragment, shareUrl, type SharedFit } from '../../web/src/shareLink';
import type { ChairDesign } from '../../wasm/js/chairfit.js';

const me: SharedFit['body'] = { sex: 'female', stature_m: 1.65, mass_kg: 65, age_years: 35, measurements: {} };
const read = (hash: string) => {
  const r = readShareFragment(hash);
  if (!r || !('fit' in r)) throw new Error(`not a fit: ${JSON.stringify(r)}`);
  return r.fit;
};

describe('floatText', () => {
  it('writes the fewest digits that give back the same 32-bit float', () => {
    expect(floatText(1.65)).toBe('1.65');
    expect(floatText(Math.fround(0.46))).toBe('0.46');
    // 0.46 - 0.03 in float arithmetic is not the float nearest 0.43: the digits say which float it is.
    const f = Math.fround(Math.fround(0.46) - Math.fround(0.03));
    expect(Math.fround(Number(floatText(f)))).toBe(f);
    for (const x of [0.123456789, 85.5, 1e-5, 104.99999, 3.4e38]) expect(Math.fround(Number(floatText(x)))).toBe(Math.fround(x));
  });
});

describe('shareFragment and readShareFragment', () => {
  it('a catalogue chair and a body with measurements come back the same', () => {
    const fit: SharedFit = { body: { sex: 'male', stature_m: 1.756, mass_kg: 85.5, age_years: 40, measurements: { poplitealHeight_m: 0.452, elbowRestHeight_m: 0.231 } },
      chair: { catalogue: 'sofa2' }, seat: 1 };
    const frag = shareFragment(fit);
    expect(frag).toBe('fit=1&sex=male&stature_m=1.756&mass_kg=85.5&age_years=40&poplitealHeight_m=0.452&elbowRestHeight_m=0.231&chair=sofa2&seat=1');
    expect(read(`#${frag}`)).toEqual(fit);
  });

  it('a design comes back with every field, numbers, words and flags', () => {
    const design = { kind: 'office', seatHeight_m: Math.fround(0.42), seatAngle_deg: -1.5, roundSeat: false, backStyle: 'mesh', material: 'medium-foam', seatCount: 1 } as unknown as ChairDesign;
    const fit = read(shareFragment({ body: me, chair: { design }, seat: 0 }));
    expect('design' in fit.chair && fit.chair.design).toEqual({ ...design, seatHeight_m: 0.42 });
    expect(Math.fround(('design' in fit.chair ? fit.chair.design.seatHeight_m : 0))).toBe(Math.fround(0.42));
  });

  it('a link is the page address with the fit after "#" (nothing in the query, which a server would see)', () => {
    const url = new URL(shareUrl('https://shop.example/chairfit/?lang=en#old', { body: me, chair: { catalogue: 'office' }, seat: 0 }));
    expect(url.search).toBe('?lang=en');
    expect(url.hash.startsWith('#fit=1&')).toBe(true);
    expect(read(url.hash).chair).toEqual({ catalogue: 'office' });
  });

  it('a fragment without a fit is not a share', () => {
    expect(readShareFragment('')).toBeNull();
    expect(readShareFragment('#panel')).toBeNull();
  });

  it('refuses numbers outside the body model, bad chairs and other versions, saying which', () => {
    const base = shareFragment({ body: me, chair: { catalogue: 'office' }, seat: 0 });
    const bad = (from: string, to: string) => readShareFragment(base.replace(from, to));
    expect(bad('stature_m=1.65', 'stature_m=2.9')).toEqual({ error: expect.stringMatching(/height/) });
    expect(bad('stature_m=1.65', 'stature_m=1.65e0x')).toEqual({ error: expect.stringMatching(/height/) });
    expect(bad('mass_kg=65', 'mass_kg=199')).toEqual({ error: expect.stringMatching(/BMI of 73\.1/) });
    expect(bad('&age_years=35', '')).toEqual({ error: expect.stringMatching(/age/) });
    expect(bad('sex=female', 'sex=x')).toEqual({ error: expect.stringMatching(/sex/) });
    expect(bad('chair=office', 'chair=../etc')).toEqual({ error: expect.stringMatching(/name a chair/) });
    expect(bad('seat=0', 'seat=-1')).toEqual({ error: expect.stringMatching(/seat/) });
    expect(bad('fit=1', 'fit=2')).toEqual({ error: expect.stringMatching(/newer chairfit/) });
    expect(readShareFragment(base.replace('chair=office', 'chair=design&d.seatHeight_m=0.4'))).toEqual({ error: expect.stringMatching(/kind of chair/) });
    expect(readShareFragment(base.replace('chair=office', 'chair=design&d.kind=office&d.material=%3Cscript%3E'))).toEqual({ error: expect.stringMatching(/material/) });
    expect(readShareFragment(`${base}&x=${'a'.repeat(5000)}`)).toEqual({ error: expect.stringMatching(/too long/) });
  });
});
