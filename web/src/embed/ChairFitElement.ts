// <chair-fit chair="catalogue/office.glb" body='{"sex":"female","stature_m":1.65,"mass_kg":62}' units="metric">:
// a product page's "try this chair on" box. Shadow DOM (the page's styles stay out, its own stay in): a small
// 3D view of the chair, the shopper's body (the `body` attribute, or a compact form remembered in
// localStorage under the app's key), "Try it", and the fit in plain words. The fit runs in the page's one
// core worker (CoreClient.shared(), the app's client, protocol and handlers); when it finishes the element
// dispatches `score` (bubbles, composed) with a ScoreDetail.
// Attributes: chair (URL on the page's own origin), body (JSON, optional), units (metric | imperial, optional).
import type { BodyParams, ChairReport } from '../../../wasm/js/chairfit.js';
import { CoreClient, CoreError, resendWhenCancelled, type AnalysedChair, type FitResult } from '../CoreClient';
import { bodyParamsOf } from '../bodyProfile';
import { h } from '../dom';
import type { FitResultReport } from '../fitReport';
import { LatestOnly, type Ticket } from '../LatestOnly';
import { readableMessage } from '../messages';
import { copyModelFile } from '../modelFiles';
import type { ChairMeshData } from '../protocol';
import { formatLength, type UnitSystem } from '../units';
import css from './embed.css?inline';
import { EmbedBodyForm } from './EmbedBodyForm';
import { EmbedViewer } from './EmbedViewer';
import { parseBodyAttribute } from './embedBody';
import { describeBody, describeFit, scoreDetail, type ScoreDetail } from './fitSummary';
import { fetchBodyData, fetchChair, type PageChair } from './pageFiles';

/** What the element is doing; also reflected for tests and for the page's own styling hooks. */
export type ChairFitState = 'idle' | 'loading' | 'ready' | 'fitting' | 'fitted' | 'error';

/** Where the site's files are (the directory of chairfit-embed.js): the body pack is under it. */
const assets = { base: new URL('./', document.baseURI) };
export function setAssetBase(url: URL): void { assets.base = url; }

interface LoadedChair extends PageChair {
  report: ChairReport;
}

/** What the view shows, kept so the element can draw it again after being moved in the page. */
type Shown = { kind: 'chair'; mesh: ChairMeshData; forward: number[]; name: string }
  | { kind: 'fit'; mesh: ChairMeshData; forward: number[]; glb: Uint8Array; name: string };

export class ChairFitElement extends HTMLElement {
  static readonly observedAttributes = ['chair', 'body', 'units'];

  private readonly shadow: ShadowRoot;
  private readonly ui: {
    title: HTMLElement; view: HTMLElement; viewNote: HTMLElement; chairLine: HTMLElement; bodyLine: HTMLElement;
    tryButton: HTMLButtonElement; status: HTMLElement; error: HTMLElement; summary: HTMLElement;
  };
  private readonly form: EmbedBodyForm;
  private viewer: EmbedViewer | null = null;
  private shown: Shown | null = null;
  private chair: LoadedChair | null = null;
  private fitReport: { report: FitResultReport; params: BodyParams } | null = null;
  /** the shopper asked for a fit: a new chair or body runs it again */
  private wantFit = false;
  private started = false;
  private _state: ChairFitState = 'idle';
  private _error: string | null = null;
  /** the chair attribute's file, fetched and analysed: only the latest attribute's is shown */
  private readonly chairLoads = new LatestOnly((attr: string, ticket: Ticket) => this.fetchAndAnalyse(attr, ticket), { dropStale: true });
  /** the fits asked for: only the latest (for the chair and body shown now) is shown */
  private readonly fits = new LatestOnly((job: { chair: LoadedChair; params: BodyParams }, ticket: Ticket) => this.fit(job.chair, job.params, ticket), { dropStale: true });
  /** the last `score` detail, for pages that attach their listener late */
  lastScore: ScoreDetail | null = null;

  constructor() {
    super();
    this.shadow = this.attachShadow({ mode: 'open' });
    this.form = new EmbedBodyForm(this.shadow, {
      submit: () => { void this.tryIt(); },
      unitsChanged: () => this.unitsChanged(),
    });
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
    this.ui = {
      title: h('p', { class: 'title' }, h('strong', { textContent: 'Try this chair' }), h('span', { class: 'brand', textContent: 'chairfit' })),
      view, viewNote,
      chairLine: h('p', { class: 'chair-line' }),
      bodyLine: h('p', { class: 'body-line', hidden: true }),
      tryButton, status, error, summary,
    };
    const root = h('div', { class: 'cf' }, this.ui.title, view, this.ui.chairLine, this.form.fieldset, this.ui.bodyLine,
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
      this.fits.supersede();  // a fit of the previous body no longer counts
      if (this.wantFit) void this.tryIt();
    } else if (name === 'units') {
      this.unitsChanged();
    }
  }

  // ---- the chair ------------------------------------------------------------------------------------

  private async loadChair(): Promise<void> {
    this.fits.supersede();  // a fit of the previous chair no longer counts
    this.chair = null;
    this.fitReport = null;
    this.renderSummary();
    this.clearError();
    const attr = (this.getAttribute('chair') ?? '').trim();
    if (!attr) {
      this.chairLoads.supersede();
      this.fail('No chair given: set the chair attribute to the address of a .glb or .gltf file on this site.');
      return;
    }
    this.setState('loading');
    this.setStatus('Loading the chair…');
    this.setTryEnabled(false);
    this.ui.tryButton.textContent = 'Try it';  // a fit of the previous chair may have been running
    let outcome;
    try {
      outcome = await this.chairLoads.run(attr);
    } catch (err) {
      this.setTryEnabled(true);
      this.fail(this.chairProblem(err, attr));
      return;
    }
    if (outcome.status === 'superseded' || !outcome.result) return;
    const { file, analysed } = outcome.result;
    this.chair = { ...file, report: analysed.report };
    this.show({ kind: 'chair', mesh: analysed.mesh, forward: analysed.report.forward, name: `the chair ${file.fileName}` });
    this.renderChairLine(analysed.report);
    this.setStatus('');
    this.setState('ready');
    this.setTryEnabled(true);
    if (this.wantFit) void this.tryIt();
  }

  /** The chair attribute's file from the page's site, analysed in the worker (null once a newer attribute came). */
  private async fetchAndAnalyse(attr: string, ticket: Ticket): Promise<{ file: PageChair; analysed: AnalysedChair } | null> {
    const file = await fetchChair(attr);
    if (!ticket()) return null;
    const client = CoreClient.shared();
    const analysed = await resendWhenCancelled(() => {
      const copy = copyModelFile(file);
      return client.analyseChair(copy.bytes, copy.fileName, copy.externals, (p) => { if (ticket()) this.setStatus(p.message); });
    }, ticket);
    return { file, analysed };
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
    return this.form.store.units;
  }

  /** The units attribute or the form's link changed them: the form and the words again, nothing refitted. */
  private unitsChanged(): void {
    this.renderBody();
    this.renderSummary();
    if (this.chair) this.renderChairLine(this.chair.report);
  }

  /** The body attribute's line, or the form (with the stored body) when there is no attribute. */
  private renderBody(): void {
    const attr = this.getAttribute('body');
    if (attr !== null) {
      this.form.fieldset.hidden = true;
      this.ui.bodyLine.hidden = false;
      const parsed = parseBodyAttribute(attr);
      this.ui.bodyLine.textContent = parsed.ok ? `For ${describeBody(parsed.params, this.units())}.` : parsed.message;
      this.ui.bodyLine.classList.toggle('field-error', !parsed.ok);
      return;
    }
    this.ui.bodyLine.hidden = true;
    this.form.fieldset.hidden = false;
    this.form.render(this.units(), this.getAttribute('units') === null);
  }

  /** The body to fit, or a message saying what to fix. */
  private bodyParams(): { ok: true; params: BodyParams } | { ok: false; message: string } {
    const attr = this.getAttribute('body');
    if (attr !== null) return parseBodyAttribute(attr);
    const values = this.form.read();
    return values ? { ok: true, params: bodyParamsOf(values) } : { ok: false, message: 'Check your height and weight above.' };
  }

  // ---- the fit --------------------------------------------------------------------------------------

  /** Runs the fit of the current body on the current chair (what "Try it" does). */
  async tryIt(): Promise<void> {
    const body = this.bodyParams();
    if (!body.ok) {
      // The problem is already shown where it is (the body line, or the fields): point there.
      this.clearError();
      if (this.getAttribute('body') === null) this.form.focusInvalid();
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
    this.clearError();
    this.setState('fitting');
    this.setTryEnabled(false);
    this.ui.tryButton.textContent = 'Trying…';
    this.setStatus('Loading the body model…');
    let outcome;
    try {
      outcome = await this.fits.run({ chair, params: body.params });
    } catch (err) {
      this.fail(this.fitProblem(err, chair.fileName));
      this.fitIdle();
      return;
    }
    if (outcome.status === 'superseded' || !outcome.result) return;
    this.showFit(chair, body.params, outcome.result);
    this.fitIdle();
  }

  /** The fit in the worker, once the page's body data is there (null once something newer was asked for). */
  private async fit(chair: LoadedChair, params: BodyParams, ticket: Ticket): Promise<FitResult | null> {
    const client = CoreClient.shared();
    await client.ensureBodyData(() => fetchBodyData(assets.base));
    if (!ticket()) return null;
    this.setStatus('Seating the body…');
    return resendWhenCancelled(() => client.fitChair(copyModelFile(chair), { params }, {
      onProgress: (p) => { if (ticket()) this.setStatus(p.message); },
    }), ticket);
  }

  private showFit(chair: LoadedChair, params: BodyParams, result: FitResult): void {
    this.fitReport = { report: result.report, params };
    const summary = describeFit(result.report, this.units());
    this.renderSummary();
    this.show({ kind: 'fit', mesh: result.chairMesh, forward: result.report.chair.forward, glb: result.glb,
      name: `${describeBody(params, this.units())} seated on the chair ${chair.fileName}` });
    this.setStatus('');
    this.setState('fitted');
    const detail = scoreDetail(result.report, chair.url, params, summary, result.elapsed_ms);
    this.lastScore = detail;
    this.dispatchEvent(new CustomEvent<ScoreDetail>('score', { detail, bubbles: true, composed: true }));
  }

  private fitProblem(err: unknown, fileName: string): string {
    if (err instanceof CoreError && err.code === 'body-data') return `The body model did not load, so the fit cannot run: ${err.message}.`;
    if (err instanceof CoreError && err.code === 'no-seat') return `There is nothing to sit on in ${fileName}: ${readableMessage(err, fileName)}`;
    return `The fit did not work: ${readableMessage(err, fileName)}`;
  }

  /** "Try it" again after the latest fit finished or failed. */
  private fitIdle(): void {
    this.setTryEnabled(true);
    this.ui.tryButton.textContent = 'Try it';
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
