// custom-elements.json (the Custom Elements Manifest, schema 2.0.0: what editors, Storybook and framework
// wrappers read to know an element's attributes, properties, events, parts and custom properties), made
// from elementSpec.ts. The committed file is checked against this by tests/unit/elementSpec.test.ts
// (UPDATE_MANIFEST=1 writes it again).
import { CHAIR_FIT, CHAIR_FIT_BODY, type ElementSpec } from './elementSpec';

/** The module the elements are defined in, as a page loads it. */
export const EMBED_MODULE = 'chairfit-embed.js';

function declaration(spec: ElementSpec): Record<string, unknown> {
  return {
    kind: 'class',
    customElement: true,
    tagName: spec.tagName,
    name: spec.className,
    description: spec.summary,
    superclass: { name: 'HTMLElement' },
    attributes: spec.attributes.map((a) => ({
      name: a.name, fieldName: a.property, type: { text: a.tsType }, ...(a.default !== undefined ? { default: JSON.stringify(a.default) } : {}), description: a.description,
    })),
    members: [
      ...spec.attributes.map((a) => ({
        kind: 'field', name: a.property, type: { text: a.tsType }, attribute: a.name, reflects: true,
        ...(a.default !== undefined ? { default: JSON.stringify(a.default) } : {}), description: a.description,
      })),
      ...spec.members.map((m) => (m.kind === 'method'
        ? { kind: 'method', name: m.name, return: { type: { text: m.tsType.replace(/^\(\) => /, '') } }, description: m.description }
        : { kind: 'field', name: m.name, type: { text: m.tsType }, readonly: m.readonly ?? false, description: m.description })),
    ],
    events: spec.events.map((e) => ({ name: e.name, type: { text: `CustomEvent<${e.detail}>` }, description: `${e.description}${e.bubbles ? '' : ' Does not bubble.'}` })),
    cssParts: spec.parts.map((p) => ({ name: p.name, description: p.description })),
    cssProperties: spec.cssProperties.map((p) => ({ name: p.name, ...(p.default ? { default: p.default } : {}), description: p.description })),
  };
}

/** The manifest of the embed script's two elements. */
export function customElementsManifest(): Record<string, unknown> {
  const specs = [CHAIR_FIT, CHAIR_FIT_BODY];
  return {
    schemaVersion: '2.0.0',
    readme: 'README.md',
    modules: [{
      kind: 'javascript-module',
      path: EMBED_MODULE,
      declarations: specs.map(declaration),
      exports: specs.flatMap((s) => [
        { kind: 'js', name: s.className, declaration: { name: s.className, module: EMBED_MODULE } },
        { kind: 'custom-element-definition', name: s.tagName, declaration: { name: s.className, module: EMBED_MODULE } },
      ]),
    }],
  };
}
