// What <chair-fit> and <chair-fit-body> offer a page (web/src/embed/elementSpec.ts) is what the manifest,
// the types and the README say: custom-elements.json is the manifest made from the table (UPDATE_MANIFEST=1
// writes it again), web/types/chairfit-embed.d.ts declares every property, member and event and compiles
// with a page's use of them, and the README's embedding section names every attribute, property, event,
// part and custom property.
import { describe, expect, it } from 'vitest';
import { CHAIR_FIT, CHAIR_FIT_BODY } from '../../web/src/embed/elementSpec';
import { customElementsManifest } from '../../web/src/embed/manifest';
import { compileTypeScript, envVar, readRepoFile, writeRepoFile } from './support/repoFiles.js';

const read = (p: string): string => readRepoFile(p);
const specs = [CHAIR_FIT, CHAIR_FIT_BODY];

describe('custom-elements.json', () => {
  it('is the manifest of the element table', () => {
    const made = `${JSON.stringify(customElementsManifest(), null, 2)}\n`;
    if (envVar('UPDATE_MANIFEST')) writeRepoFile('custom-elements.json', made);
    expect(read('custom-elements.json')).toBe(made);
  });
  it('lists each element\'s tag, attributes, events, parts and custom properties', () => {
    const m = JSON.parse(read('custom-elements.json'));
    const decls = m.modules[0].declarations;
    expect(decls.map((d: { tagName: string }) => d.tagName)).toEqual(['chair-fit', 'chair-fit-body']);
    const fit = decls[0];
    expect(fit.attributes.map((a: { name: string }) => a.name)).toContain('real-seat-height-cm');
    expect(fit.events.map((e: { name: string }) => e.name)).toEqual(['load', 'error', 'progress', 'score']);
    expect(fit.cssParts.length).toBeGreaterThan(10);
    expect(fit.cssProperties.every((p: { name: string }) => p.name.startsWith('--chairfit-'))).toBe(true);
  });
});

describe('chairfit-embed.d.ts', () => {
  const dts = read('web/types/chairfit-embed.d.ts');
  it('declares every property, member and event of the table', () => {
    for (const s of specs) {
      const body = dts.slice(dts.indexOf(`export interface ${s.className} extends HTMLElement`));
      const block = body.slice(0, body.indexOf('\n}\n'));
      for (const a of s.attributes) expect(block, `${s.tagName} ${a.property}`).toMatch(new RegExp(`\\n  ${a.property}: `));
      for (const m of s.members) expect(block, `${s.tagName} ${m.name}`).toMatch(new RegExp(`\\n  (readonly )?${m.name}[:(]`));
      for (const e of s.events) expect(dts, `${s.tagName} ${e.name}`).toMatch(new RegExp(`\\n  ${e.name}: CustomEvent<${e.detail}>`));
    }
  });
  it('compiles with a page\'s use of the elements', () => {
    const page = `
import type { ChairFitElement, ScoreDetail } from './chairfit-embed';
const el = document.createElement('chair-fit');
el.chair = '/products/halden.glb';
el.loading = 'eager';
el.realSeatHeightCm = 46;
el.parts = true;
el.addEventListener('score', (e) => { const d: ScoreDetail = e.detail; console.log(d.scores?.total, d.pose.support.feetOnFloor); });
el.addEventListener('load', (e) => console.log(e.detail.report.seats[0].designParameters.seatHeight_m));
el.addEventListener('error', (e) => console.log(e.detail.code.toUpperCase()));
const bar = document.querySelector('chair-fit-body');
bar?.addEventListener('change', (e) => console.log(e.detail.stature_m));
const s: ChairFitElement['state'] = el.state;
void el.toBlob().then((b) => b.size);
// @ts-expect-error: loading is lazy or eager
el.loading = 'soon';
console.log(s);
`;
    const r = compileTypeScript({ 'chairfit-embed.d.ts': dts, 'page.ts': page }, 'page.ts');
    expect(r.output).toBe('');
    expect(r.status).toBe(0);
  });
});

describe('the README\'s embedding section', () => {
  const readme = read('README.md');
  const start = readme.indexOf('### Embedding in a product page');
  const section = readme.slice(start, readme.indexOf('\n### ', start + 10));
  it('documents every attribute, property, event, part and custom property', () => {
    expect(start).toBeGreaterThan(0);
    for (const s of specs) {
      const names = [s.tagName, ...s.attributes.flatMap((a) => [a.name, a.property]), ...s.members.map((m) => m.name), ...s.events.map((e) => e.name),
        ...s.parts.map((p) => p.name), ...s.cssProperties.map((p) => p.name)];
      for (const n of names) {
        const named = [`\`${n}\``, `\`${n}()\``, `\`<${n}>\``].some((form) => section.includes(form));
        expect(named, `${s.tagName}: ${n} is not named in the README's embedding section`).toBe(true);
      }
    }
  });
});
