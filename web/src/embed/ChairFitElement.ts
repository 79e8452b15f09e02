// <chair-fit chair="catalogue/office.glb" body='{"sex":"female","stature_m":1.65,"mass_kg":62}' units="metric">:
// a product page's "try this chair on" box. Shadow DOM (the page's styles stay out, its own stay in): a small
// 3D view of the chair, the shopper's body (the `body` attribute, or a compact form remembered in
// localStorage under the app's key), "Try it", and the fit in plain words. The fit runs in the embed's
// worker (EmbedCore); when it finishes the element dispatches `score` (bubbles, composed) with a ScoreDetail.
// Attributes: chair (URL on the page's own origin), body (JSON, optional), units (metric | imperial, optional).
import calibration from '../../../data/body-calibration.json';
import type { BodyParams, ChairReport } from '../../../wasm/js/chairfit.js';
import { BodyStore } from '../BodyStore';
import { CoreError } from '../CoreClient';
import { bodyFormOf, bodyParamsOf, readBodyForm, type BodyForm, type FieldKey, type Sex } from '../bodyProfile';
import { readableMessage } from '../messages';
import type { ChairMeshData } from '../protocol';
import { formatLength, type UnitSystem } from '../units';
import css from './embed.css?inline';
import { EmbedCore } from './EmbedCore';
import { EmbedViewer } from './EmbedViewer';
import { parseBodyAttribute } from './embedBody';
import { describeBody, describeFit, scoreDetail, type ScoreDetail } from './fitSummary';
import type { FitResultReport } from './fitProtocol';

/** What the element is doing; also reflected for tests and for the page's own styling hooks. */
export type ChairFitState = 'idle' | 'loading' | 'ready' | 'fitting' | 'fitted' | 'error';

/** Where the site's files are (the directory of chairfit-embed.js): the body pack is under it. */
let assetBase = new URL('./', document.baseURI);
export function setAssetBase(url: URL): void { assetBase = url; }

interface LoadedChair {
  url: string;
  fileName: string;
  bytes: Uint8Array;
  externals: Record<string, Uint8Array>;
  report: ChairReport;
}

/** What the view shows, kept so the element can draw it again after being moved in the page. */
type Shown = { kind: 'chair'; mesh: ChairMeshData; forward: number[]; name: string }
  | { kind: 'fit'; mesh: ChairMeshData; forward: number[]; glb: Uint8Array; name: string };

/** Imperial where people measure in feet and pounds (as the app decides). */
function localUnits(): UnitSystem {
  const lang = (navigator.language || '').toLowerCase();
  return /^en-(us|lr)$|^my\b/.test(lang) ? 'imperial' : 'metric';
}

function h<K extends keyof HTMLElementTagNameMap>(tag: K, props: Partial<HTMLElementTagNameMap[K]> & { class?: string } = {}, ...children: (Node | string)[]): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  const { class: cls, ...rest } = props;
  if (cls) e.className = cls;
  Object.assign(e, rest);
  e.append(...children);
  return e;
}

async function loadBodyData(): Promise<{ pack: Uint8Array; calibration: object }> {
  const url = new URL('data/body-pack.bin', assetBase);
  let res: Response;
  try {
    res = await fetch(url, { credentials: 'same-origin' });
  } catch (err) {
    throw new CoreError('body-data', `the body model (${url.pathname}) did not load: ${err instanceof Error ? err.message : String(err)}`);
  }
  if (!res.ok) throw new CoreError('body-data', `the body model (${url.pathname}) did not load: HTTP ${res.status}`);
  return { pack: new Uint8Array(await res.arrayBuffer()), calibration };
}

/** The chair file and, for a .gltf, the buffers it names, all from the page's own origin. */
async function fetchChair(attr: string): Promise<{ url: string; fileName: string; bytes: Uint8Array; externals: Record<string, Uint8Array> }> {
  let url: URL;
  try {
    url = new URL(attr, document.baseURI);
  } catch {
    throw new Error(`The chair attribute "${attr}" is not a URL.`);
  }
  const fileName = decodeURIComponent(url.pathname.split('/').pop() || '') || 'chair.glb';
  if (url.origin !== location.origin) {
    throw new Error(`The chair ${url.href} is on another site; chairfit loads chairs only from this page’s own site (${location.origin}).`);
  }
  const get = async (u: URL, what: string): Promise<Uint8Array> => {
    let res: Response;
    try {
      res = await fetch(u, { credentials: 'same-origin' });
    } catch (err) {
      throw new Error(`${what} did not load (${err instanceof Error ? err.message : String(err)}).`);
    }
    if (!res.ok) throw new Error(`${what} did not load: the server answered ${res.status}${res.status === 404 ? ' (not found)' : ''}.`);
    // Servers that send their start page for any unknown path (single-page-app hosting) answer 200.
    if (/text\/html/i.test(res.headers.get('content-type') ?? '')) throw new Error(`${what} was not found: the server answered with a web page instead.`);
    return new Uint8Array(await res.arrayBuffer());
  };
  const bytes = await get(url, `The chair file ${fileName}`);
  const externals: Record<string, Uint8Array> = {};
  const isGlb = bytes.length >= 4 && bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46;
  if (!isGlb && bytes[0] === 0x7b) {
    // A .gltf: fetch the buffers it names beside it (data: URIs are read by the core itself).
    let uris: string[] = [];
    try {
      const json = JSON.parse(new TextDecoder().decode(bytes)) as { buffers?: { uri?: unknown }[] };
      uris = (json.buffers ?? []).map((b) => b.uri).filter((u): u is string => typeof u === 'string' && !u.startsWith('data:'));
    } catch { /* the core says what is wrong with the file */ }
    for (const uri of uris) {
      const u = new URL(uri, url);
      if (u.origin !== location.origin) throw new Error(`${fileName} names a buffer on another site (${u.href}); chairfit loads only from this site.`);
      externals[uri] = await get(u, `${fileName}’s buffer ${uri}`);
    }
  }
  return { url: url.href, fileName, bytes, externals };
}

const copyExternals = (e: Record<string, Uint8Array>): Record<string, Uint8Array> =>
  Object.fromEntries(Object.entries(e).map(([k, v]) => [k, v.slice()]));

export class ChairFitElement extends HTMLElement {
  static readonly observedAttributes = ['chair', 'body', 'units'];

  private readonly shadow: ShadowRoot;
  private readonly ui: {
    title: HTMLElement; view: HTMLElement; viewNote: HTMLElement; chairLine: HTMLElement; bodyLine: HTMLElement;
    form: HTMLFieldSetElement; tryButton: HTMLButtonElement; status: HTMLElement; error: HTMLElement;
    summary: HTMLElement;
  };
  private viewer: EmbedViewer | null = null;
  private shown: Shown | null = null;
  private store: BodyStore | null = null;
  private formUnits: UnitSystem = 'metric';
  private formErrors: Partial<Record<FieldKey, string>> = {};
  private chair: LoadedChair | null = null;
  private chairLoading: Promise<void> | null = null;
  private fitReport: { report: FitResultReport; params: BodyParams } | null = null;
  /** the shopper asked for a fit: a new chair or body runs it again */
  private wantFit = false;
  private chairSeq = 0;
  private fitSeq = 0;
  private started = false;
  private _state: ChairFitState = 'idle';
  private _error: string | null = null;
  /** the last `score` detail, for pages that attach their listener late */
  lastScore: ScoreDetail | null = null;

  constructor() {
    super();
    this.shadow = this.attachShadow({ mode: 'open' });
    const style = h('style');
    style.textContent = css;
    const view = h('div', { class: 'view' });
    const viewNote = h('p', { class: 'view-note', hidden: true });
    view.append(viewNote);
    const tryButton = h('button', { class: 'try', type: 'button', textContent: 'Try it' });
    tryButton.addEventListener('click', () => { void this.tryIt(); });
    const status = h('p', { class: 'status' });
    status.setAttribute('role', 'status');
    const error = h('p', { class: 'error', hidden: true });
    error.setAttribute('role', 'alert');
    const summary = h('section', { class: 'summary', hidden: true });
    summary.setAttribute('aria-live', 'polite');
    const form = h('fieldset', { class: 'body-form', hidden: true });
    this.ui = {
      title: h('p', { class: 'title' }, h('strong', { textContent: 'Try this chair' }), h('span', { class: 'brand', textContent: 'chairfit' })),
      view, viewNote,
      chairLine: h('p', { class: 'chair-line' }),
      bodyLine: h('p', { class: 'body-line', hidden: true }),
      form, tryButton, status, error, summary,
    };
    const root = h('div', { class: 'cf' }, this.ui.title, view, this.ui.chairLine, form, this.ui.bodyLine,
      h('div', { class: 'actions' }, tryButton, status), error, summary);
    root.setAttribute('part', 'root');
    this.shadow.append(style, root);
  }

  /** What the element is doing now. */
  get state(): ChairFitState { return this._state; }
  /** The message shown for the latest failure, or null. */
  get error(): string | null { return this._error; }

  connectedCallback(): void {
    this.ensureViewer();
    if (this.started) return;
    this.started = true;
    this.renderBody();
    void this.loadChair();
  }

  disconnectedCallback(): void {
    // WebGL contexts are scarce: give this one back; connectedCallback makes a new one and redraws.
    this.viewer?.dispose();
    this.viewer = null;
  }

  attributeChangedCallback(name: string, oldValue: string | null, newValue: string | null): void {
    if (!this.started || oldValue === newValue) return;
    if (name === 'chair') void this.loadChair();
    else if (name === 'body') {
      this.renderBody();
      this.fitSeq++;
      if (this.wantFit) void this.tryIt();
    } else if (name === 'units') {
      this.renderBody();
      this.renderSummary();
      if (this.chair) this.renderChairLine(this.chair.report);
    }
  }

  // ---- the chair ------------------------------------------------------------------------------------

  private loadChair(): Promise<void> {
    const mine = ++this.chairSeq;
    this.fitSeq++;  // a fit of the previous chair no longer counts
    this.chair = null;
    this.fitReport = null;
    this.renderSummary();
    this.clearError();
    const attr = (this.getAttribute('chair') ?? '').trim();
    if (!attr) {
      this.fail('No chair given: set the chair attribute to the address of a .glb or .gltf file on this site.');
      this.chairLoading = null;
      return Promise.resolve();
    }
    this.setState('loading');
    this.setStatus('Loading the chair…');
    this.setTryEnabled(false);
    this.ui.tryButton.textContent = 'Try it';  // a fit of the previous chair may have been running
    const run = async (): Promise<void> => {
      try {
        const file = await fetchChair(attr);
        if (mine !== this.chairSeq) return;
        const analysed = await EmbedCore.shared().analyseChair(file.bytes.slice(), file.fileName, copyExternals(file.externals), (m) => {
          if (mine === this.chairSeq) this.setStatus(m);
        });
        if (mine !== this.chairSeq) return;
        this.chair = { ...file, report: analysed.report };
        this.show({ kind: 'chair', mesh: analysed.mesh, forward: analysed.report.forward, name: `the chair ${file.fileName}` });
        this.renderChairLine(analysed.report);
        this.setStatus('');
        this.setState('ready');
        this.setTryEnabled(true);
        if (this.wantFit) void this.tryIt();
      } catch (err) {
        if (mine !== this.chairSeq) return;
        this.setTryEnabled(true);
        this.fail(this.chairProblem(err, attr));
      }
    };
    this.chairLoading = run();
    return this.chairLoading;
  }

  private chairProblem(err: unknown, attr: string): string {
    if (!(err instanceof CoreError)) return err instanceof Error ? err.message : String(err);
    const name = decodeURIComponent(attr.split(/[?#]/)[0].split('/').pop() || attr);
    if (err.code === 'worker-failed' || err.code === 'core-load-failed') return `The chair analyser did not start: ${readableMessage(err, name)}`;
    return `${name} could not be used as a chair: ${readableMessage(err, name)}`;
  }

  private renderChairLine(report: ChairReport): void {
    const p = report.seats[0]?.designParameters;
    const units = this.units();
    const seats = report.seatCount > 1 ? ` · ${report.seatCount} seats` : '';
    this.ui.chairLine.textContent = p
      ? `Seat ${formatLength(p.seatHeight_m, units)} high, ${formatLength(p.seatDepth_m, units)} deep, ${formatLength(p.seatWidth_m, units)} wide${seats}.`
      : '';
  }

  // ---- the body -------------------------------------------------------------------------------------

  private units(): UnitSystem {
    const u = this.getAttribute('units');
    if (u === 'metric' || u === 'imperial') return u;
    return this.bodyStore().units;
  }

  private bodyStore(): BodyStore {
    this.store ??= new BodyStore(undefined, localUnits());
    return this.store;
  }

  /** The body attribute's line, or the form (with the stored body) when there is no attribute. */
  private renderBody(): void {
    const attr = this.getAttribute('body');
    if (attr !== null) {
      this.ui.form.hidden = true;
      this.ui.bodyLine.hidden = false;
      const parsed = parseBodyAttribute(attr);
      this.ui.bodyLine.textContent = parsed.ok ? `For ${describeBody(parsed.params, this.units())}.` : parsed.message;
      this.ui.bodyLine.classList.toggle('field-error', !parsed.ok);
      return;
    }
    this.ui.bodyLine.hidden = true;
    this.ui.form.hidden = false;
    const units = this.units();
    const store = this.bodyStore();
    this.formUnits = units;
    this.formErrors = {};
    this.buildForm(bodyFormOf(store.selected, units), units);
  }

  private buildForm(values: BodyForm, units: UnitSystem): void {
    const form = this.ui.form;
    form.replaceChildren();
    const legend = h('legend', { textContent: 'Your body' });
    const sex = h('div', { class: 'field' });
    const sexLabel = h('span', { class: 'label', id: 'sex-label', textContent: 'Sex' });
    const seg = h('div', { class: 'segmented' });
    seg.setAttribute('role', 'radiogroup');
    seg.setAttribute('aria-labelledby', 'sex-label');
    for (const [value, text] of [['female', 'Female'], ['male', 'Male']] as [Sex, string][]) {
      const input = h('input', { type: 'radio', name: 'sex', value, checked: values.sex === value });
      input.addEventListener('change', () => this.formChanged());
      seg.append(h('label', {}, input, text));
    }
    sex.append(sexLabel, seg);

    const heightField = h('div', { class: 'field' });
    if ('cm' in values.height) {
      const input = this.numberInput('height-cm', values.height.cm, 'Height in centimetres');
      heightField.append(h('label', { class: 'label', htmlFor: 'height-cm', textContent: 'Height' }), h('div', { class: 'pair' }, input, h('span', { class: 'unit', textContent: 'cm' })));
    } else {
      const ft = this.numberInput('height-ft', values.height.ft, 'Height, feet', 'short');
      const inches = this.numberInput('height-in', values.height.in, 'Height, inches', 'short');
      heightField.append(h('label', { class: 'label', htmlFor: 'height-ft', textContent: 'Height' }),
        h('div', { class: 'pair' }, ft, h('span', { class: 'unit', textContent: 'ft' }), inches, h('span', { class: 'unit', textContent: 'in' })));
    }
    const weightUnit = units === 'metric' ? 'kg' : 'lb';
    const weight = this.numberInput('weight', values.weight, `Weight in ${units === 'metric' ? 'kilograms' : 'pounds'}`);
    const weightField = h('div', { class: 'field' }, h('label', { class: 'label', htmlFor: 'weight', textContent: 'Weight' }),
      h('div', { class: 'pair' }, weight, h('span', { class: 'unit', textContent: weightUnit })));
    const row = h('div', { class: 'row' }, sex, heightField, weightField);
    const errors = h('div', { class: 'errors' });
    errors.setAttribute('aria-live', 'polite');
    form.append(legend, row, errors);
    if (this.getAttribute('units') === null) {
      const other: UnitSystem = units === 'metric' ? 'imperial' : 'metric';
      const toggle = h('button', { type: 'button', class: 'link', textContent: other === 'imperial' ? 'Use ft, in and lb' : 'Use cm and kg' });
      toggle.addEventListener('click', () => {
        this.bodyStore().units = other;
        this.renderBody();
        this.renderSummary();
        if (this.chair) this.renderChairLine(this.chair.report);
        (this.shadow.querySelector('.body-form .link') as HTMLElement | null)?.focus();
      });
      form.append(toggle);
    }
  }

  private numberInput(id: string, value: string, label: string, size = ''): HTMLInputElement {
    const input = h('input', { id, value, inputMode: 'decimal', autocomplete: 'off', class: size });
    input.setAttribute('aria-label', label);
    input.addEventListener('input', () => this.formChanged(false));
    input.addEventListener('change', () => this.formChanged());
    input.addEventListener('keydown', (e) => { if (e.key === 'Enter') { e.preventDefault(); void this.tryIt(); } });
    return input;
  }

  /** The form's text as the app's BodyForm (age from the stored body: the embed does not ask for it). */
  private readForm(): BodyForm {
    const q = (id: string): string => (this.shadow.getElementById(id) as HTMLInputElement | null)?.value ?? '';
    const sex = (this.shadow.querySelector('input[name="sex"]:checked') as HTMLInputElement | null)?.value === 'male' ? 'male' : 'female';
    const height = this.formUnits === 'metric' ? { cm: q('height-cm') } : { ft: q('height-ft'), in: q('height-in') };
    return { sex, height, weight: q('weight'), age: String(this.bodyStore().selected.age_years), measurements: {} };
  }

  /** Checks the form; valid numbers are saved at once. `showErrors` false while typing (only clears fixed ones). */
  private formChanged(showErrors = true): void {
    const reading = readBodyForm(this.readForm(), this.formUnits);
    if (reading.values) {
      const store = this.bodyStore();
      // The stored measurements stay with the body: the embed only changes what it shows.
      store.update(store.selected.id, { ...reading.values, measurements: { ...store.selected.measurements } });
    }
    const errors = showErrors ? reading.errors : Object.fromEntries(Object.entries(this.formErrors).filter(([k]) => k in reading.errors));
    this.showFormErrors(errors);
  }

  private showFormErrors(errors: Partial<Record<FieldKey, string>>): void {
    this.formErrors = errors;
    const box = this.ui.form.querySelector('.errors');
    if (!box) return;
    box.replaceChildren(...Object.values(errors).map((m) => h('p', { class: 'field-error', textContent: m })));
    const mark = (ids: string[], bad: boolean): void => ids.forEach((id) => this.shadow.getElementById(id)?.setAttribute('aria-invalid', String(bad)));
    mark(['height-cm', 'height-ft', 'height-in'], !!errors.height);
    mark(['weight'], !!errors.weight);
  }

  /** The body to fit, or a message saying what to fix. */
  private bodyParams(): { ok: true; params: BodyParams } | { ok: false; message: string } {
    const attr = this.getAttribute('body');
    if (attr !== null) return parseBodyAttribute(attr);
    const reading = readBodyForm(this.readForm(), this.formUnits);
    this.showFormErrors(reading.errors);
    if (!reading.values) return { ok: false, message: 'Check your height and weight above.' };
    const stored = this.bodyStore().selected;
    return { ok: true, params: bodyParamsOf({ ...reading.values, measurements: { ...stored.measurements } }) };
  }

  // ---- the fit --------------------------------------------------------------------------------------

  /** Runs the fit of the current body on the current chair (what "Try it" does). */
  async tryIt(): Promise<void> {
    const body = this.bodyParams();
    if (!body.ok) {
      // The problem is already shown where it is (the body line, or the fields): point there.
      this.clearError();
      if (this.getAttribute('body') === null) (this.ui.form.querySelector('[aria-invalid="true"]') as HTMLElement | null)?.focus();
      else this.setStatus('Nothing to try: the page gave chairfit an unusable body (see above).');
      return;
    }
    this.wantFit = true;
    if (!this.chair) {
      // Still loading: the fit starts once the chair is in. Failed: try loading it again.
      if (this._state !== 'loading') void this.loadChair();
      return;
    }
    const chair = this.chair;
    const mine = ++this.fitSeq;
    this.clearError();
    this.setState('fitting');
    this.setTryEnabled(false);
    this.ui.tryButton.textContent = 'Trying…';
    this.setStatus('Loading the body model…');
    const core = EmbedCore.shared();
    try {
      await core.ensureBodyData(loadBodyData);
      if (mine !== this.fitSeq) return;
      this.setStatus('Seating the body…');
      const result = await core.fitChair(chair.bytes.slice(), chair.fileName, body.params, copyExternals(chair.externals), (m) => {
        if (mine === this.fitSeq) this.setStatus(m);
      });
      if (mine !== this.fitSeq) return;
      this.fitReport = { report: result.report, params: body.params };
      const summary = describeFit(result.report, this.units());
      this.renderSummary();
      this.show({ kind: 'fit', mesh: result.chairMesh, forward: result.report.chair.forward, glb: result.glb,
        name: `${describeBody(body.params, this.units())} seated on the chair ${chair.fileName}` });
      this.setStatus('');
      this.setState('fitted');
      const detail = scoreDetail(result.report, chair.url, body.params, summary, result.elapsed_ms);
      this.lastScore = detail;
      this.dispatchEvent(new CustomEvent<ScoreDetail>('score', { detail, bubbles: true, composed: true }));
    } catch (err) {
      if (mine !== this.fitSeq) return;
      const message = err instanceof CoreError && err.code === 'body-data'
        ? `The body model did not load, so the fit cannot run: ${err.message}.`
        : err instanceof CoreError && err.code === 'no-seat'
          ? `There is nothing to sit on in ${chair.fileName}: ${readableMessage(err, chair.fileName)}`
          : `The fit did not work: ${readableMessage(err, chair.fileName)}`;
      this.fail(message);
    } finally {
      if (mine === this.fitSeq) {
        this.setTryEnabled(true);
        this.ui.tryButton.textContent = 'Try it';
      }
    }
  }

  private renderSummary(): void {
    const box = this.ui.summary;
    if (!this.fitReport) { box.hidden = true; box.replaceChildren(); return; }
    const units = this.units();
    const lines = describeFit(this.fitReport.report, units);
    box.replaceChildren(h('h3', { textContent: `How it fits ${describeBody(this.fitReport.params, units)}` }),
      h('ul', {}, ...lines.map((l) => h('li', { textContent: l }))));
    box.hidden = false;
  }

  // ---- the view and the messages --------------------------------------------------------------------

  private ensureViewer(): void {
    if (this.viewer) return;
    try {
      this.viewer = new EmbedViewer(this.ui.view);
      this.ui.view.classList.remove('no-webgl');
    } catch (err) {
      this.ui.view.classList.add('no-webgl');
      this.ui.viewNote.hidden = false;
      this.ui.viewNote.textContent = `The 3D view needs WebGL, which this browser did not provide (${err instanceof Error ? err.message : String(err)}). The fit still works.`;
      return;
    }
    if (this.shown) this.redraw(this.shown);
  }

  private show(s: Shown): void {
    this.shown = s;
    if (this.viewer) this.ui.viewNote.hidden = true;
    this.redraw(s);
  }

  private redraw(s: Shown): void {
    if (!this.viewer) return;
    if (s.kind === 'chair') this.viewer.showChair(s.mesh, s.forward, s.name);
    else this.viewer.showFit(s.mesh, s.forward, s.glb, s.name).catch((err: unknown) => {
      this.ui.viewNote.hidden = false;
      this.ui.viewNote.textContent = `The seated body could not be drawn (${err instanceof Error ? err.message : String(err)}).`;
    });
  }

  private setState(s: ChairFitState): void {
    this._state = s;
    this.ui.view.dataset.state = s;
  }

  private setStatus(text: string): void {
    this.ui.status.textContent = text;
  }

  private setTryEnabled(on: boolean): void {
    this.ui.tryButton.disabled = !on;
  }

  /** Shows a readable message inside the element and goes to the error state. */
  private fail(message: string): void {
    this._error = message;
    this.ui.error.textContent = message;
    this.ui.error.hidden = false;
    this.setStatus('');
    this.setState('error');
    if (!this.chair && !this.shown) {
      this.ui.viewNote.hidden = false;
      this.ui.viewNote.textContent = 'No chair to show.';
    }
  }

  private clearError(): void {
    this._error = null;
    this.ui.error.hidden = true;
    this.ui.error.textContent = '';
  }
}
