// What <chair-fit> and <chair-fit-body> offer a page, in one table: the attributes (each reflected as a
// property), the read-only properties and methods, the events, the ::parts and the CSS custom properties.
// The elements take their observed attributes and property accessors from it, scripts/custom-elements.mjs
// writes custom-elements.json from it, and a unit test checks the README documents every row of it.

export type AttributeType = 'string' | 'boolean' | 'number';

export interface AttributeSpec {
  name: string;
  /** the property reflecting it */
  property: string;
  type: AttributeType;
  /** the TypeScript type of the property (for the manifest) */
  tsType: string;
  default?: string;
  description: string;
}

export interface MemberSpec {
  name: string;
  kind: 'field' | 'method';
  tsType: string;
  readonly?: boolean;
  description: string;
}

export interface EventSpec {
  name: string;
  /** the detail's type (in chairfit-embed.d.ts) */
  detail: string;
  bubbles: boolean;
  description: string;
}

export interface NamedSpec {
  name: string;
  description: string;
  default?: string;
}

export interface ElementSpec {
  tagName: string;
  className: string;
  summary: string;
  attributes: AttributeSpec[];
  members: MemberSpec[];
  events: EventSpec[];
  parts: NamedSpec[];
  cssProperties: NamedSpec[];
}

export const CHAIR_FIT: ElementSpec = {
  tagName: 'chair-fit',
  className: 'ChairFitElement',
  summary: 'Try a chair on: the product drawn in 3D with its own materials, the shopper seated on it by chairfit, the fit in plain words.',
  attributes: [
    { name: 'chair', property: 'chair', type: 'string', tsType: 'string', description: 'URL of the chair, a .glb or a .gltf (its buffers and images fetched beside it), on the page’s own site (or, with crossorigin, on the site it names).' },
    { name: 'body', property: 'body', type: 'string', tsType: 'string | null', description: 'Optional JSON body: sex ("female" or "male"), stature_m, mass_kg, optionally age_years and measurements in metres. Without it the page’s one body (the <chair-fit-body> bar, or the card’s own form) is used.' },
    { name: 'units', property: 'units', type: 'string', tsType: "'metric' | 'imperial' | null", description: 'metric or imperial for the form and the words; without it the shopper’s saved choice or the browser’s language.' },
    { name: 'loading', property: 'loading', type: 'string', tsType: "'lazy' | 'eager'", default: 'lazy', description: 'lazy: fetch, analyse and draw the chair when the card comes within a screen of the viewport; eager: at once.' },
    { name: 'poster', property: 'poster', type: 'string', tsType: 'string | null', description: 'URL of an image shown in the view until the chair is drawn.' },
    { name: 'alt', property: 'alt', type: 'string', tsType: 'string | null', description: 'The 3D view’s text for screen readers; default “3D view of” the product name.' },
    { name: 'product-name', property: 'productName', type: 'string', tsType: 'string | null', description: 'The product’s name, used in the words, the alt text, the picture and the report; default the chair’s file name.' },
    { name: 'variant', property: 'variant', type: 'string', tsType: 'string | null', description: 'A KHR_materials_variants variant of the file (its name, or its 0-based number) to draw; without it the file’s own materials.' },
    { name: 'parts', property: 'parts', type: 'boolean', tsType: 'boolean', description: 'Lays the part colours chairfit reads (seat, back, armrests, frame) over the product.' },
    { name: 'scale', property: 'scale', type: 'string', tsType: "'auto' | `${number}` | null", description: 'For a model not drawn in metres: auto (the scale chairfit suggests) or a factor, such as 0.01 for centimetres.' },
    { name: 'real-seat-height-cm', property: 'realSeatHeightCm', type: 'number', tsType: 'number | null', description: 'For a model not drawn in metres: the seat height the product page states, in cm; the model is scaled to it.' },
    { name: 'crossorigin', property: 'crossOrigin', type: 'string', tsType: "'anonymous' | 'use-credentials' | null", description: 'Opt-in for a chair on another site (a CDN) that allows this page by CORS: anonymous (no cookies) or use-credentials. Off by default: no request to another site is ever made without it.' },
    { name: 'lang', property: 'lang', type: 'string', tsType: 'string', description: 'The language of the words (en, de); without it the nearest lang of the page, then the browser’s.' },
  ],
  members: [
    { name: 'state', kind: 'field', tsType: "'idle' | 'loading' | 'ready' | 'fitting' | 'fitted' | 'error'", readonly: true, description: 'What the element is doing: idle (lazy, not near the viewport yet), loading, ready, fitting, fitted, error.' },
    { name: 'error', kind: 'field', tsType: 'string | null', readonly: true, description: 'The message shown for the latest failure, or null.' },
    { name: 'report', kind: 'field', tsType: 'ChairReport | null', readonly: true, description: 'chairfit’s analysis of the chair (seats, design parameters, scale), once loaded.' },
    { name: 'variants', kind: 'field', tsType: 'readonly string[]', readonly: true, description: 'The names of the file’s KHR_materials_variants variants ([] without any).' },
    { name: 'lastScore', kind: 'field', tsType: 'ScoreDetail | null', readonly: true, description: 'The detail of the last score event, for listeners that attach late.' },
    { name: 'tryIt', kind: 'method', tsType: '() => Promise<void>', description: 'Seats the body on the chair (what the Try it button does).' },
    { name: 'toBlob', kind: 'method', tsType: '() => Promise<Blob>', description: 'A PNG picture of the view (the seated body on the chair after a fit) with a caption band: the score and the verdict, who sat on what.' },
    { name: 'savePicture', kind: 'method', tsType: '() => Promise<void>', description: 'Offers that PNG as a download (what the Save a picture button does).' },
    { name: 'reportHtml', kind: 'method', tsType: '() => Promise<string>', description: 'The one-page printable report of the last fit as an HTML document: the body’s numbers, the chair’s parameters, the score, the reasons, the pressure map.' },
    { name: 'printReport', kind: 'method', tsType: '() => Promise<void>', description: 'Prints that report (what the Print a report button does).' },
  ],
  events: [
    { name: 'load', detail: 'LoadDetail', bubbles: false, description: 'The chair is analysed and drawn: detail.report (the analysis), detail.url.' },
    { name: 'error', detail: 'ErrorDetail', bubbles: false, description: 'Something failed (the chair, the body, the fit): detail.message (the sentence shown), detail.code.' },
    { name: 'progress', detail: 'ProgressDetail', bubbles: false, description: 'A stage began: detail.stage (fetching, waiting, analysing, loading-body-data, fitting, drawing, ...), detail.message.' },
    { name: 'score', detail: 'ScoreDetail', bubbles: true, description: 'A fit finished: detail.chair, body, pose, scores (the core’s rating, or null), summary (the sentences shown), elapsed_ms. Bubbles and is composed.' },
  ],
  parts: [
    { name: 'root', description: 'The card’s frame.' },
    { name: 'title', description: 'The “Try this chair” line.' },
    { name: 'view', description: 'The 3D view (size it with --chairfit-view-aspect).' },
    { name: 'poster', description: 'The poster image, until the chair is drawn.' },
    { name: 'chair-line', description: 'The seat’s height, depth and width.' },
    { name: 'body-line', description: 'Who is tried on (when the page’s body bar or the body attribute gives the body).' },
    { name: 'form', description: 'The card’s own body form (sex, height, weight), when the page has no body bar.' },
    { name: 'input', description: 'Each field of the form.' },
    { name: 'try-button', description: 'The Try it button.' },
    { name: 'button', description: 'Every secondary button (save a picture, print, pressure, change).' },
    { name: 'status', description: 'The progress line.' },
    { name: 'error', description: 'The message when something failed.' },
    { name: 'scale', description: 'The question about the size of a model not drawn in metres.' },
    { name: 'summary', description: 'The fit in plain words.' },
    { name: 'score', description: 'The score line (verdict and E out of 100) in the summary.' },
  ],
  cssProperties: [
    { name: '--chairfit-font', default: 'system-ui, sans-serif', description: 'The font of every word in the card.' },
    { name: '--chairfit-font-size', default: '15px', description: 'The base font size.' },
    { name: '--chairfit-text', default: '#1b2230', description: 'The text colour.' },
    { name: '--chairfit-muted', default: '#4f5968', description: 'The colour of secondary text.' },
    { name: '--chairfit-background', default: '#ffffff', description: 'The card’s background.' },
    { name: '--chairfit-border', default: '#d8dde5', description: 'The card’s border colour.' },
    { name: '--chairfit-radius', default: '10px', description: 'The card’s corner radius.' },
    { name: '--chairfit-padding', default: '12px', description: 'The space inside the card.' },
    { name: '--chairfit-accent', default: '#0a58a8', description: 'The Try it button and links.' },
    { name: '--chairfit-accent-text', default: '#ffffff', description: 'The text on the Try it button.' },
    { name: '--chairfit-view-background', default: '#f1f3f6', description: 'The 3D view’s background (drawn in the view, so any CSS colour).' },
    { name: '--chairfit-view-aspect', default: '4 / 3', description: 'The 3D view’s aspect ratio.' },
    { name: '--chairfit-view-max-height', default: '340px', description: 'The 3D view’s largest height.' },
  ],
};

export const CHAIR_FIT_BODY: ElementSpec = {
  tagName: 'chair-fit-body',
  className: 'ChairFitBodyElement',
  summary: 'The page’s one “Your body” bar: the shopper’s sex, height and weight, shared by every <chair-fit> on the page (and the other tabs of the site) at once.',
  attributes: [
    { name: 'units', property: 'units', type: 'string', tsType: "'metric' | 'imperial' | null", description: 'metric or imperial; without it the shopper’s saved choice or the browser’s language, with a link to switch.' },
    { name: 'lang', property: 'lang', type: 'string', tsType: 'string', description: 'The language of the words (en, de).' },
  ],
  members: [
    { name: 'value', kind: 'field', tsType: 'BodyParams', readonly: true, description: 'The body shown (metres, kilograms).' },
  ],
  events: [
    { name: 'change', detail: 'BodyParams', bubbles: true, description: 'The shopper changed the body (valid numbers only): detail is the body in metres and kilograms.' },
  ],
  parts: [
    { name: 'bar', description: 'The bar.' },
    { name: 'input', description: 'Each field.' },
  ],
  cssProperties: [
    { name: '--chairfit-font', default: 'system-ui, sans-serif', description: 'The font.' },
    { name: '--chairfit-text', default: '#1b2230', description: 'The text colour.' },
    { name: '--chairfit-background', default: '#ffffff', description: 'The bar’s background.' },
    { name: '--chairfit-border', default: '#d8dde5', description: 'The bar’s border colour.' },
    { name: '--chairfit-accent', default: '#0a58a8', description: 'Links and the focus ring.' },
  ],
};

/**
 * Defines each attribute's property on `proto`: a string attribute reads as the attribute (or its default,
 * or null) and writing null removes it; a boolean is present or not; a number reads as a number or null.
 */
export function reflectAttributes(proto: HTMLElement, spec: ElementSpec): void {
  for (const a of spec.attributes) {
    if (a.property === 'lang') continue;  // HTMLElement's own
    Object.defineProperty(proto, a.property, {
      configurable: true,
      enumerable: true,
      get(this: HTMLElement) {
        const v = this.getAttribute(a.name);
        if (a.type === 'boolean') return v !== null;
        if (a.type === 'number') return v === null || v.trim() === '' || !Number.isFinite(Number(v)) ? null : Number(v);
        return v ?? a.default ?? null;
      },
      set(this: HTMLElement, value: unknown) {
        if (a.type === 'boolean') this.toggleAttribute(a.name, Boolean(value));
        else if (value === null || value === undefined) this.removeAttribute(a.name);
        else this.setAttribute(a.name, String(value));
      },
    });
  }
}
