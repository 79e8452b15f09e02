// The message catalogue (web/src/words): every language has every message, the language is found from a
// BCP 47 tag, and Measures says numbers with their units in the language's own way (Intl.NumberFormat).
import { describe, expect, it } from 'vitest';
import { de } from '../../web/src/words/de';
import { en } from '../../web/src/words/en';
import { Measures } from '../../web/src/words/Measures';
import { langOf, wordsFor, type Words } from '../../web/src/words/Words';

/** Every message of a catalogue said with sample arguments (a function gets strings and numbers that fit). */
function said(w: Words): Record<string, string> {
  const out: Record<string, string> = {};
  for (const [key, value] of Object.entries(w)) {
    if (key === 'lang') continue;
    if (typeof value === 'string') { out[key] = value; continue; }
    const f = value as (...args: unknown[]) => string;
    const args: Record<string, unknown[]> = {
      progress: ['analysing', 'office.glb'], seatLine: ['45.9 cm', '45.0 cm', '48.0 cm', 3], bodyDescription: ['female', '165.0 cm', '65.0 kg'],
      ratedLine: ['good', 72.4], verdict: ['good'], serverAnswered: ['The chair file a.glb', 404], bmiRange: ['90 kg', '150 cm', '40.0', 12, 70],
      scaleApplied: ['auto', '0.67'], reportRow: ['seatHeight'], weightIn: ['metric'], heightEmpty: ['metric'], heightNotNumber: ['imperial'],
      weightEmpty: ['imperial'], weightNotNumber: ['metric'], scaleStatedUnit: ['metric'],
    };
    out[key] = f(...(args[key] ?? ['A', 'B', 'C', 'D']));
  }
  return out;
}

describe('the message catalogue', () => {
  it('has the same messages in every language, each a sentence of its own', () => {
    const e = said(en), g = said(de);
    expect(Object.keys(g).sort()).toEqual(Object.keys(e).sort());
    for (const [key, text] of Object.entries(g)) {
      expect(text.trim(), key).not.toBe('');
      expect(text, key).not.toMatch(/undefined|\[object|NaN/);
    }
    // German is German: all but a few words that are the same in both languages differ from the English.
    const same = Object.keys(e).filter((k) => e[k] === g[k]);
    expect(same).toEqual([]);
  });

  it('finds the language of a tag, English for any it does not speak', () => {
    expect(langOf('de-CH')).toBe('de');
    expect(langOf('DE')).toBe('de');
    expect(langOf('en-US')).toBe('en');
    expect(langOf('fr')).toBe('en');
    expect(langOf('')).toBe('en');
    expect(wordsFor('de-AT').lang).toBe('de');
    expect(wordsFor('ja').lang).toBe('en');
  });

  it('says the verdicts of the rating in German', () => {
    expect(['excellent', 'good', 'fair', 'poor', 'bad'].map((v) => de.verdict(v))).toEqual(['ausgezeichnet', 'gut', 'befriedigend', 'mangelhaft', 'schlecht']);
    expect(en.verdict('good')).toBe('good');
  });
});

describe('Measures', () => {
  it('writes lengths and masses as the app does in English (one decimal; ft and in from 3 ft)', () => {
    const m = new Measures('en', 'metric');
    expect(m.length(1.65)).toBe('165.0 cm');
    expect(m.length(0.459)).toBe('45.9 cm');
    expect(m.mass(65)).toBe('65.0 kg');
    const i = new Measures('en-GB', 'imperial');
    expect(i.length(1.81)).toBe('5 ft 11.5 in');   // 71.26 in: 5 ft 11.5 in to the half inch
    expect(i.length(1.6256)).toBe('5 ft 4 in');     // 64 in exactly: no ".0"
    expect(i.length(0.459)).toBe('18.1 in');        // below 3 ft: inches only
    expect(i.mass(80)).toBe('176.4 lb');            // 80 / 0.45359237 = 176.37
    expect(m.length(null)).toBe('–');
  });

  it('writes them with the language\'s decimal sign in German', () => {
    const m = new Measures('de', 'metric');
    expect(m.length(1.65)).toBe('165,0 cm');
    expect(m.mass(62.5)).toBe('62,5 kg');
    expect(new Measures('de', 'imperial').length(1.81)).toBe('5 ft 11,5 in');
    expect(m.angle(24.6)).toBe('25°');
    expect(m.pressure(6.24)).toBe('6,2 kPa');
  });

  it('writes the limits of a range in whole numbers', () => {
    expect(new Measures('en', 'metric').lengthLimit(1.2)).toBe('120 cm');
    expect(new Measures('en', 'metric').massLimit(30)).toBe('30 kg');
    expect(new Measures('en', 'imperial').massLimit(30)).toBe('66.1 lb');
  });
});
