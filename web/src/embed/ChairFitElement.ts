// <chair-fit chair="catalogue/office.glb">: a product page's "try this chair on" card, to the conventions of
// <model-viewer>. Shadow DOM (the page's styles stay out, its own stay in; ::parts and --chairfit-* custom
// properties let the page style it): the product drawn in 3D as the shop made it, the shopper's body (the
// `body` attribute, or the page's one body: a <chair-fit-body> bar or the card's own form), "Try it", and
// the fit in plain words in the page's language. Many cards share the page's one WebGL renderer, one
// core worker and one analysis queue; a lazy card (the default) fetches, analyses and draws its chair
// only when it comes near the viewport, and gives its view and file back when it goes far.
// Events: load, error, progress (not bubbling) and score (bubbles, composed). Attributes, properties,
// events, parts and custom properties: elementSpec.ts.
import type { BodyParams, ChairReport } from '../../../wasm/js/chairfit.js';
import { CoreClient, CoreError, resendWhenCancelled, type FitResult } from '../CoreClient';
import { bodyParamsOf } from '../bodyProfile';
import { Debounce } from '../Debounce';
import { pressureOf, scoresOf } from '../fitReport';
import { LatestOnly, type Ticket } from '../LatestOnly';
import { readableMessage } from '../messages';
import { copyModelFile } from '../modelFiles';
import type { ChairMeshData } from '../protocol';
import { pressureScaleTop } from '../pressureColours';
import { appliedScaleOf, scaleChoiceFromAttributes, scaleFactorOf, scaleQuestion, type ScaleChoice } from '../ScaleChoice';
import { ScalePrompt } from '../ScalePrompt';
import { saveBlob, snapshotFileName } from '../snapshot';
import type { UnitSystem } from '../units';
import { Measures } from '../words/Measures';
import { langTagFor, wordsFor, type Words } from '../words/Words';
import '../words/de';
import '../words/en';
import css from './embed.css?inline';
import { CardUi } from './CardUi';
import { CHAIR_FIT, reflectAttributes } from './elementSpec';
import { EmbedBodyForm } from './EmbedBodyForm';
import { parseBodyAttribute } from './embedBody';
import { describeFit, scoreDetail, type ScoreDetail } from './fitSummary';
import { PageBody } from './PageBody';
import { describeFileProblem, fetchBodyData, fetchChair, PageFileError, type CrossOrigin, type PageChair } from './pageFiles';
import { PageViewport } from './PageViewport';
import { ProductModel, variantIndex } from './productModel';
import { ProductView } from './ProductView';
import { fitPicture, fitReportHtml, printHtml, type ResultContext } from './results';
import { TaskQueue } from './TaskQueue';

/** What the element is doing; also reflected for tests and for the page's own styling hooks. */
export type ChairFitState = 'idle' | 'loading' | 'ready' | 'fitting' | 'fitted' | 'error';

/** Where the site's files are (the directory of chairfit-embed.js): the body pack is under it. */
const assets = { base: new URL('./', document.baseURI) };
export function setAssetBase(url: URL): void { assets.base = url; }

/** A body change refits a fitted card this long after the last keystroke (the bar saves as it is typed). */
const REFIT_DEBOUNCE_MS = 400;

/** `load` event detail. */
export interface LoadDetail { url: string; report: ChairReport }
/** `error` event detail. */
export interface ErrorDetail { message: string; code: string }
/** `progress` event detail. */
export interface ProgressDetail { stage: string; message: string }

/** The chair of the current attribute: what is kept of it (the file is given back when the card goes far). */
interface CardChair {
  attr: string;
  file: PageChair | null;
  report: ChairReport | null;
  /** the analysed mesh, kept only while the part colours are shown */
  mesh: ChairMeshData | null;
  loadEventSent: boolean;
}

/** A finished fit, kept to draw it again and for the picture and the report. */
interface CardFit {
  params: BodyParams;
  result: FitResult;
  chairName: string;
}

export interface ChairFitElement {
  chair: string | null;
  body: string | null;
  units: 'metric' | 'imperial' | null;
  loading: 'lazy' | 'eager';
  poster: string | null;
  alt: string | null;
  productName: string | null;
  variant: string | null;
  parts: boolean;
  scale: string | null;
  realSeatHeightCm: number | null;
  crossOrigin: 'anonymous' | 'use-credentials' | null;
}

export class ChairFitElement extends HTMLElement {
  static readonly observedAttributes = CHAIR_FIT.attributes.map((a) => a.name);

  private readonly ui: CardUi;
  private readonly form: EmbedBodyForm;
  private readonly scalePrompt: ScalePrompt;
  /** the shopper's answer to the size question for this chair (the attributes, when given, decide instead) */
  private shopperScale: ScaleChoice | null = null;
  private view: ProductView | null = null;
  private chairData: CardChair | null = null;
  private fitShown: CardFit | null = null;
  private pressureOn = false;
  /** the shopper asked for a fit: a new chair or body runs it again */
  private wantFit = false;
  /** the fit shown is for another body than the page's now (refit when near) */
  private fitStale = false;
  private started = false;
  private near = false;
  private _state: ChairFitState = 'idle';
  private _error: string | null = null;
  private words: Words = wordsFor('en');
  private measures = new Measures('en', 'metric');
  private unsubscribeBody: (() => void) | null = null;
  private readonly refit = new Debounce<void>(REFIT_DEBOUNCE_MS, () => this.refitIfWanted());
  /** the chair's file fetched, analysed and drawn: only the latest attribute's counts */
  private readonly chairLoads = new LatestOnly((attr: string, ticket: Ticket) => this.loadChair(attr, ticket), { dropStale: true });
  /** the fits asked for: only the latest (for the chair and body shown now) is shown */
  private readonly fits = new LatestOnly((job: { chair: CardChair; file: PageChair; params: BodyParams }, ticket: Ticket) =>
    this.fit(job.file, job.params, ticket), { dropStale: true });
  /** product parses: only the latest is shown */
  private readonly draws = new LatestOnly((file: PageChair, ticket: Ticket) => this.drawProduct(file, ticket), { dropStale: true });
  /** the last `score` detail, for pages that attach their listener late */
  lastScore: ScoreDetail | null = null;

  constructor() {
    super();
    const shadow = this.attachShadow({ mode: 'open' });
    this.form = new EmbedBodyForm(shadow, { submit: () => { void this.tryIt(); } });
    this.ui = new CardUi(this.form.fieldset);
    this.scalePrompt = new ScalePrompt(this.ui.scaleBox);
    const style = document.createElement('style');
    style.textContent = css;
    shadow.append(style, this.ui.root);
    this.ui.tryButton.addEventListener('click', () => { void this.tryIt(); });
    this.ui.changeBody.addEventListener('click', () => this.focusBodyBar());
    this.ui.pressureButton.addEventListener('click', () => this.togglePressure());
    this.ui.saveButton.addEventListener('click', () => { void this.savePicture(); });
    this.ui.printButton.addEventListener('click', () => { void this.printReport(); });
    this.ui.poster.addEventListener('error', () => { this.ui.poster.hidden = true; });
  }

  /** What the element is doing now. */
  get state(): ChairFitState { return this._state; }
  /** The message shown for the latest failure, or null. */
  get error(): string | null { return this._error; }
  /** chairfit's analysis of the chair, once loaded. */
  get report(): ChairReport | null { return this.chairData?.report ?? null; }
  /** The file's KHR_materials_variants names. */
  get variants(): readonly string[] { return this.productVariants; }
  private productVariants: readonly string[] = [];

  // ---- lifecycle --------------------------------------------------------------------------------------

  connectedCallback(): void {
    if (!this.started) {
      this.started = true;
      this.chairData = this.newChair();
    }
    this.unsubscribeBody = PageBody.shared().subscribe((why) => this.bodyChanged(why));
    this.renderWords();
    PageViewport.shared().watch(this, {
      near: (on) => { this.near = on; if (on) this.wake(); },
      resident: (on) => { if (!on) this.sleep(); },
    });
    if (this.eager) this.wake();
    if (this._state === 'idle' && !this.getAttribute('chair')?.trim()) this.load();
  }

  disconnectedCallback(): void {
    PageViewport.shared().unwatch(this);
    this.unsubscribeBody?.();
    this.unsubscribeBody = null;
    this.refit.cancel();
    this.releaseView();
  }

  attributeChangedCallback(name: string, oldValue: string | null, newValue: string | null): void {
    if (!this.started || oldValue === newValue) return;
    switch (name) {
      case 'chair': case 'crossorigin': case 'scale': case 'real-seat-height-cm':
        this.chairData = this.newChair();
        this.load();
        return;
      case 'body':
        this.renderBody();
        this.fits.supersede();  // a fit of the previous body no longer counts
        if (this.wantFit) void this.tryIt();
        return;
      case 'units': case 'lang':
        this.renderWords();
        return;
      case 'variant':
        void this.view?.showVariant(this.variantWanted()).then(() => this.describeView());
        this.renderChairLine();
        return;
      case 'parts':
        this.showParts();
        return;
      case 'poster':
        this.showPoster(this.view === null || !this.view.hasProduct);
        return;
      case 'alt': case 'product-name':
        this.describeView();
        return;
      case 'loading':
        if (this.eager) this.wake();
        return;
    }
  }

  private get eager(): boolean {
    return this.getAttribute('loading') === 'eager';
  }

  /** Near the viewport (or eager): the view, the chair's file, its analysis and drawing. */
  private wake(): void {
    if (!this.isConnected) return;
    this.ensureView();
    this.load();
  }

  /** Far from the viewport: the view and the file are given back (the analysis and a fit are kept). */
  private sleep(): void {
    if (this.eager || this.near) return;
    this.chairLoads.supersede();
    this.draws.supersede();
    this.releaseView();
    if (this.chairData) { this.chairData.file = null; this.chairData.mesh = null; }
    if (this._state === 'loading') this.setState(this.chairData?.report ? 'ready' : 'idle');
  }

  private newChair(): CardChair {
    this.fits.supersede();  // a fit of the previous chair no longer counts
    if (this.getAttribute('chair')?.trim() !== this.chairData?.attr) this.shopperScale = null;
    this.scalePrompt.hide();
    this.fitShown = null;
    this.view?.clearFit();
    this.renderSummary();
    return { attr: (this.getAttribute('chair') ?? '').trim(), file: null, report: null, mesh: null, loadEventSent: false };
  }

  // ---- the chair ------------------------------------------------------------------------------------

  /** Loads what the card lacks of its chair (once near or eager); a failure is said in the card. */
  private load(force = false): void {
    const c = this.chairData;
    if (!c) return;
    if (!c.attr) {
      this.chairLoads.supersede();
      this.fail(this.words.noChairGiven, 'no-chair');
      return;
    }
    if (!this.near && !this.eager && !force) return;
    if (c.file && c.report && (this.view === null || this.view.hasProduct) && (!this.parts || c.mesh)) return;
    if (!c.report) {
      this.setState('loading');
      this.setStatus(this.words.loadingChair);
      this.setTryEnabled(false);
      this.ui.tryButton.textContent = this.words.tryIt;
    }
    this.clearError();
    this.chairLoads.run(c.attr).then((outcome) => {
      if (outcome.status === 'superseded') return;
      this.chairReady(c);
    }, (err: unknown) => {
      if (this.chairData !== c) return;
      this.setTryEnabled(true);
      this.fail(this.chairProblem(err, c.attr), err instanceof CoreError ? err.code : err instanceof PageFileError ? err.problem.kind : 'chair');
    });
  }

  /**
   * The chair attribute's file from its site, drawn as soon as it is in, and analysed in the page's
   * worker when its turn in the page's queue comes (the card nearest the viewport first).
   */
  private async loadChair(attr: string, ticket: Ticket): Promise<void> {
    const c = this.chairData;
    if (!c || c.attr !== attr) return;
    if (!c.file) {
      this.progress('fetching', this.words.loadingChair);
      c.file = await fetchChair(attr, this.crossOriginMode());
      if (!ticket()) return;
    }
    const file = c.file;
    const drawn = this.view && !this.view.hasProduct ? this.draws.run(file).catch(() => null) : Promise.resolve(null);
    if (!c.report || (this.parts && !c.mesh)) {
      const queued = TaskQueue.analyses().add(() => this.analyse(file, ticket), { priority: () => PageViewport.distance(this), stillWanted: ticket });
      if (TaskQueue.analyses().runningCount > 0) this.setStatus(this.words.waitingForAnalyser);
      const outcome = await queued;
      if (!outcome.ran || !ticket()) return;
      c.report = outcome.value.report;
      c.mesh = this.parts ? outcome.value.mesh : null;
    }
    await drawn;  // a drawing failure is said over the view; the chair still counts
  }

  /** The analysis in the worker (sent again when a cancel restarted the worker meanwhile). */
  private analyse(file: PageChair, ticket: Ticket): Promise<{ report: ChairReport; mesh: ChairMeshData }> {
    const client = CoreClient.shared();
    return resendWhenCancelled(() => {
      const copy = copyModelFile(file);
      return client.analyseChair(copy.bytes, copy.fileName, copy.externals, {
        scale: this.scaleChoice(),
        onProgress: (p) => { if (ticket()) this.progress(p.stage, this.words.progress(p.stage, file.fileName)); },
      });
    }, ticket);
  }

  /** The analysis is in: the words, the view's direction and scale, the `load` event, and a fit asked for. */
  private chairReady(c: CardChair): void {
    if (this.chairData !== c || !c.report) return;
    this.renderChairLine();
    this.view?.setScale(scaleFactorOf(c.report));
    this.view?.setForward(c.report.forward);
    this.showParts();
    this.setStatus('');
    if (this._state === 'loading' || this._state === 'idle' || this._state === 'error') this.setState(this.fitShown ? 'fitted' : 'ready');
    this.setTryEnabled(true);
    if (!c.loadEventSent && c.file) {
      c.loadEventSent = true;
      this.dispatchEvent(new CustomEvent<LoadDetail>('load', { detail: { url: c.file.url, report: c.report } }));
    }
    if (this.askScale()) return;
    if ((this.wantFit && !this.fitShown) || this.fitStale) void this.tryIt();
  }

  /** The scale the worker is told: the store's attributes, else the shopper's answer, else none (as drawn). */
  private scaleChoice(): ScaleChoice | null {
    return scaleChoiceFromAttributes(this.getAttribute('scale'), this.getAttribute('real-seat-height-cm')) ?? this.shopperScale;
  }

  /** A model that does not look drawn in metres, with no choice made: the question (true while it is open). */
  private askScale(): boolean {
    const report = this.chairData?.report;
    const question = report && !this.scaleChoice() ? scaleQuestion(report) : null;
    if (!question) { this.scalePrompt.hide(); return false; }
    if (!this.scalePrompt.shown) {
      this.scalePrompt.show(question, this.words, this.measures, (choice) => {
        this.shopperScale = choice;
        const c = this.chairData;
        if (!c) return;
        c.report = null;  // analysed again at the chosen size; the file and the drawing stay
        this.fitShown = null;
        this.view?.clearFit();
        this.renderSummary();
        this.load(true);
      });
    }
    return true;
  }

  private crossOriginMode(): CrossOrigin {
    const v = this.getAttribute('crossorigin');
    if (v === null) return null;
    return v === 'use-credentials' ? 'use-credentials' : 'anonymous';
  }

  private chairProblem(err: unknown, attr: string): string {
    if (err instanceof PageFileError) return describeFileProblem(err.problem, this.words);
    if (!(err instanceof CoreError)) return err instanceof Error ? err.message : String(err);
    const name = decodeURIComponent(attr.split(/[?#]/)[0].split('/').pop() || attr);
    if (err.code === 'worker-failed' || err.code === 'core-load-failed') return this.words.analyserDidNotStart(readableMessage(err, name));
    return this.words.couldNotUse(name, readableMessage(err, name));
  }

  private renderChairLine(): void {
    const p = this.chairData?.report?.seats[0]?.designParameters;
    const m = this.measures;
    const seats = this.chairData?.report?.seatCount ?? 1;
    const variant = this.variantWanted();
    const applied = this.chairData?.report ? appliedScaleOf(this.chairData.report) : null;
    const scaled = applied && (applied.from !== 'as-drawn' || this.scaleChoice()) ? ` ${this.words.scaleApplied(applied.from as 'as-drawn', m.number(applied.factor, 2, 2))}` : '';
    const line = p ? `${this.words.seatLine(m.length(p.seatHeight_m), m.length(p.seatDepth_m), m.length(p.seatWidth_m), seats)}${scaled}` : '';
    this.ui.chairLine.textContent = variant >= 0 && this.productVariants[variant] ? `${line} ${this.words.variantLine(this.productVariants[variant])}` : line;
  }

  /** The product's name in the words: the product-name attribute, else the file's name. */
  private nameOfProduct(): string {
    const given = this.getAttribute('product-name')?.trim();
    if (given) return given;
    const attr = this.chairData?.attr ?? '';
    try {
      return decodeURIComponent(attr.split(/[?#]/)[0].split('/').pop() || '') || 'the chair';
    } catch {
      return attr || 'the chair';
    }
  }

  // ---- the view ---------------------------------------------------------------------------------------

  private ensureView(): void {
    if (this.view) return;
    try {
      this.view = new ProductView(this.ui.view);
    } catch (err) {
      this.ui.view.classList.add('no-webgl');
      this.ui.note(this.words.noWebgl(err instanceof Error ? err.message : String(err)));
      return;
    }
    this.ui.view.classList.remove('no-webgl');
    this.view.onDrawn = () => this.showPoster(false);
    this.applyViewStyle();
    this.describeView();
    this.showPoster(true);
  }

  private releaseView(): void {
    this.draws.supersede();
    this.view?.dispose();
    this.view = null;
    this.showPoster(true);
  }

  /** Parses and shows the product (latest only); the fit shown goes on top once the product is in. */
  private async drawProduct(file: PageChair, ticket: Ticket): Promise<void> {
    let product: ProductModel;
    try {
      product = await ProductModel.load(file);
    } catch (err) {
      if (ticket()) this.ui.note(this.words.chairNotDrawn(err instanceof Error ? err.message : String(err)));
      throw err;
    }
    if (!ticket() || !this.view) { product.dispose(); return; }
    this.productVariants = product.variants;
    const wanted = this.variantWanted();
    if (wanted >= 0) await product.applyVariant(wanted);
    if (!ticket() || !this.view) { product.dispose(); return; }
    const report = this.chairData?.report;
    this.view.showProduct(product, report ? scaleFactorOf(report) : this.attributeFactor(), report?.forward);
    this.ui.note(null);
    this.showParts();
    this.describeView();
    this.renderChairLine();
    if (this.fitShown) await this.drawFit(this.fitShown);
  }

  /** The numeric scale attribute (drawn before the analysis); 1 otherwise. */
  private attributeFactor(): number {
    const s = Number(this.getAttribute('scale'));
    return Number.isFinite(s) && s > 0 ? s : 1;
  }

  private variantWanted(): number {
    const i = variantIndex(this.productVariants, this.getAttribute('variant'));
    return i >= 0 ? i : -1;
  }

  private showParts(): void {
    const c = this.chairData;
    if (!this.view) return;
    if (!this.parts) { this.view.setParts(null); if (c) c.mesh = null; return; }
    if (c?.mesh) this.view.setParts(c.mesh);
    else this.load();  // the analysed mesh was not kept: analyse again
  }

  private showPoster(on: boolean): void {
    const src = this.getAttribute('poster');
    const show = on && !!src;
    if (show && this.ui.poster.getAttribute('src') !== src) this.ui.poster.src = src as string;
    this.ui.poster.hidden = !show;
  }

  /** The canvas's accessible text: the alt attribute, or the product (and the body seated on it). */
  private describeView(): void {
    const alt = this.getAttribute('alt')?.trim();
    const name = this.nameOfProduct();
    const fit = this.fitShown;
    const text = alt || (fit ? this.words.seatedOn(this.describeBody(fit.params), name) : this.words.viewOf(name));
    this.view?.describe(`${text}. ${this.words.viewHelp}`);
  }

  /** The page's --chairfit-view-background, drawn by WebGL (so any CSS colour). */
  private applyViewStyle(): void {
    const bg = getComputedStyle(this).getPropertyValue('--chairfit-view-background').trim();
    if (bg) this.view?.setBackground(bg);
  }

  // ---- the body -------------------------------------------------------------------------------------

  private unitsNow(): UnitSystem {
    const u = this.getAttribute('units');
    if (u === 'metric' || u === 'imperial') return u;
    return PageBody.shared().units;
  }

  /** The language and units changed (or first connected): every word again, nothing refitted. */
  private renderWords(): void {
    const tag = langTagFor(this);
    this.words = wordsFor(tag);
    this.measures = new Measures(tag, this.unitsNow());
    this.ui.setWords(this.words);
    if (this._state !== 'fitting') this.ui.tryButton.textContent = this.words.tryIt;
    this.renderBody();
    this.renderChairLine();
    this.renderSummary();
    this.describeView();
  }

  private describeBody(p: Pick<BodyParams, 'sex' | 'stature_m' | 'mass_kg'>): string {
    return this.words.bodyDescription(p.sex, this.measures.length(p.stature_m), this.measures.mass(p.mass_kg));
  }

  /** The body attribute's line, the page bar's line, or the card's own form. */
  private renderBody(): void {
    const attr = this.getAttribute('body');
    const bar = PageBody.shared().bar;
    const line = (text: string, bad: boolean, change: boolean): void => {
      this.form.fieldset.hidden = true;
      this.ui.bodyLine.hidden = false;
      this.ui.bodyText.textContent = text;
      this.ui.bodyLine.classList.toggle('field-error', bad);
      this.ui.changeBody.hidden = !change;
    };
    if (attr !== null) {
      const parsed = parseBodyAttribute(attr);
      line(parsed.ok ? this.words.forBody(this.describeBody(parsed.params)) : parsed.message, !parsed.ok, false);
    } else if (bar) {
      line(this.words.forBody(this.describeBody(PageBody.shared().values)), false, true);
    } else {
      this.ui.bodyLine.hidden = true;
      this.form.fieldset.hidden = false;
      this.form.render(this.words, this.measures, this.getAttribute('units') === null);
    }
  }

  /** The page's body changed (here or in another tab): the words at once, a fit shown again soon. */
  private bodyChanged(why: 'here' | 'other-tab'): void {
    const units = this.unitsNow();
    if (units !== this.measures.units) {
      this.renderWords();  // the units changed: every word, and the form in the new units
    } else if (this.form.fieldset.hidden || this.getAttribute('body') !== null || PageBody.shared().bar) {
      this.renderBody();
    } else {
      this.form.refresh();
    }
    if (this.getAttribute('body') !== null || !this.fitShown) return;
    if (why === 'here' && sameParams(this.fitShown.params, bodyParamsOf(PageBody.shared().values))) return;
    if (!sameParams(this.fitShown.params, bodyParamsOf(PageBody.shared().values))) {
      this.fitStale = true;
      this.fits.supersede();
      this.refit.push();
    }
  }

  private refitIfWanted(): void {
    if (this.fitStale && (this.near || this.eager)) void this.tryIt();
  }

  private focusBodyBar(): void {
    const bar = PageBody.shared().bar as (HTMLElement & { focusFirst?: () => void }) | null;
    if (!bar) return;
    bar.scrollIntoView({ block: 'nearest' });
    bar.focusFirst?.();
  }

  /** The body to fit, or a message saying what to fix. */
  private bodyParams(): { ok: true; params: BodyParams } | { ok: false; message: string } {
    const attr = this.getAttribute('body');
    if (attr !== null) return parseBodyAttribute(attr);
    if (PageBody.shared().bar || this.form.fieldset.hidden) return { ok: true, params: bodyParamsOf(PageBody.shared().values) };
    const values = this.form.read();
    return values ? { ok: true, params: bodyParamsOf(values) } : { ok: false, message: this.words.checkYourBody };
  }

  // ---- the fit --------------------------------------------------------------------------------------

  /** Runs the fit of the current body on the current chair (what "Try it" does). */
  async tryIt(): Promise<void> {
    const body = this.bodyParams();
    if (!body.ok) {
      this.clearError();
      if (this.getAttribute('body') === null) this.form.focusInvalid();
      else this.setStatus(this.words.nothingToTry);
      return;
    }
    this.wantFit = true;
    if (this.scalePrompt.shown) {
      this.setStatus(this.words.scaleFirst);
      (this.ui.scaleBox.querySelector('input:checked') as HTMLElement | null)?.focus();
      return;
    }
    const c = this.chairData;
    if (!c || !c.report || !c.file) {
      // Not loaded (far, still loading, or failed): the fit starts once the chair is in.
      if (c && this._state !== 'loading') this.load(true);
      return;
    }
    this.clearError();
    this.setState('fitting');
    this.setTryEnabled(false);
    this.ui.tryButton.textContent = this.words.trying;
    this.setStatus(this.words.loadingBodyModel);
    let outcome;
    try {
      outcome = await this.fits.run({ chair: c, file: c.file, params: body.params });
    } catch (err) {
      this.fail(this.fitProblem(err, c.file?.fileName ?? this.nameOfProduct()), err instanceof CoreError ? err.code : 'fit');
      this.fitIdle();
      return;
    }
    if (outcome.status === 'superseded' || !outcome.result) return;
    this.fitStale = false;
    this.showFit({ params: body.params, result: outcome.result, chairName: this.nameOfProduct() });
    this.fitIdle();
  }

  /** The fit in the worker, once the page's body data is there (null once something newer was asked for). */
  private async fit(file: PageChair, params: BodyParams, ticket: Ticket): Promise<FitResult | null> {
    const client = CoreClient.shared();
    this.progress('loading-body-data', this.words.loadingBodyModel);
    await client.ensureBodyData(() => fetchBodyData(assets.base));
    if (!ticket()) return null;
    this.progress('fitting', this.words.seatingBody);
    const scale = this.scaleChoice();
    return resendWhenCancelled(() => client.fitChair(copyModelFile(file), { params }, {
      scale,
      onProgress: (p) => { if (ticket()) this.progress(p.stage, this.words.progress(p.stage, file.fileName)); },
    }), ticket);
  }

  private showFit(fit: CardFit): void {
    this.fitShown = fit;
    this.renderSummary();
    this.setStatus('');
    this.setState('fitted');
    void this.drawFit(fit);
    const detail = scoreDetail(fit.result.report, this.chairData?.file?.url ?? this.chairData?.attr ?? '', fit.params,
      describeFit(fit.result.report, this.measures.units), fit.result.elapsed_ms);
    this.lastScore = detail;
    this.dispatchEvent(new CustomEvent<ScoreDetail>('score', { detail, bubbles: true, composed: true }));
  }

  private async drawFit(fit: CardFit): Promise<void> {
    if (!this.view || !this.view.hasProduct) return;
    const p = pressureOf(fit.result.report);
    try {
      const shown = await this.view.showFit({ glb: fit.result.glb, chairMesh: fit.result.chairMesh, pressure: fit.result.pressure,
        pressureTop: p ? pressureScaleTop(p) : 10 }, '');
      if (!shown) return;
      this.view.showPressure(this.pressureOn);
      this.describeView();
    } catch (err) {
      this.ui.note(this.words.bodyNotDrawn(err instanceof Error ? err.message : String(err)));
    }
  }

  private fitProblem(err: unknown, fileName: string): string {
    const w = this.words;
    if (err instanceof CoreError && err.code === 'body-data') return w.bodyModelDidNotLoad(err.message);
    if (err instanceof CoreError && err.code === 'no-seat') return w.nothingToSitOn(fileName, readableMessage(err, fileName));
    return w.fitDidNotWork(readableMessage(err, fileName));
  }

  /** "Try it" again after the latest fit finished or failed. */
  private fitIdle(): void {
    this.setTryEnabled(true);
    this.ui.tryButton.textContent = this.words.tryIt;
  }

  private renderSummary(): void {
    const ui = this.ui;
    const fit = this.fitShown;
    if (!fit) { ui.summary.hidden = true; ui.summaryList.replaceChildren(); return; }
    const report = fit.result.report;
    ui.summaryHeading.textContent = this.words.howItFits(this.describeBody(fit.params));
    const scores = scoresOf(report);
    ui.scoreLine.hidden = scores === null;
    ui.scoreLine.textContent = scores ? this.words.ratedLine(this.words.verdict(scores.verdict), scores.total) : '';
    ui.summaryList.replaceChildren(...describeFit(report, this.measures.units).map((l) => {
      const li = document.createElement('li');
      li.textContent = l;
      return li;
    }));
    const pressure = pressureOf(report);
    ui.pressureButton.hidden = !fit.result.pressure;
    ui.pressureButton.textContent = this.pressureOn ? this.words.hidePressure : this.words.showPressure;
    ui.pressureButton.setAttribute('aria-pressed', String(this.pressureOn));
    ui.pressureLegend.hidden = !(this.pressureOn && pressure);
    ui.pressureLegend.textContent = pressure ? this.words.pressureLegend(this.measures.pressure(pressureScaleTop(pressure))) : '';
    ui.summary.hidden = false;
  }

  private togglePressure(): void {
    this.pressureOn = !this.pressureOn;
    this.view?.showPressure(this.pressureOn);
    this.renderSummary();
  }

  // ---- results that travel ----------------------------------------------------------------------------

  /** A PNG of the view with the score and who sat on what. */
  async toBlob(): Promise<Blob> {
    return fitPicture(this.view?.canvas ?? null, this.resultContext());
  }

  /** Offers the PNG as a download. */
  async savePicture(): Promise<void> {
    saveBlob(await this.toBlob(), snapshotFileName(this.resultContext().title));
  }

  /** The printable one-page report of the last fit (an HTML document). */
  async reportHtml(): Promise<string> {
    return fitReportHtml(this.view?.canvas ?? null, this.resultContext());
  }

  /** Prints the report (in a frame of its own: the shop's page is not printed). */
  async printReport(): Promise<void> {
    printHtml(await this.reportHtml());
  }

  private resultContext(): ResultContext {
    const fit = this.fitShown;
    return {
      words: this.words, measures: this.measures, productName: this.nameOfProduct(),
      title: fit ? this.words.seatedOn(this.describeBody(fit.params), this.nameOfProduct()) : this.nameOfProduct(),
      chair: this.chairData?.report ?? null,
      fit: fit ? { params: fit.params, report: fit.result.report, pressure: fit.result.pressure, chairMesh: fit.result.chairMesh } : null,
      summary: fit ? describeFit(fit.result.report, this.measures.units) : [],
    };
  }

  // ---- state and messages -----------------------------------------------------------------------------

  private setState(s: ChairFitState): void {
    this._state = s;
    this.ui.view.dataset.state = s;
  }

  private setStatus(text: string): void {
    this.ui.status.textContent = text;
  }

  private progress(stage: string, message: string): void {
    this.setStatus(message);
    this.dispatchEvent(new CustomEvent<ProgressDetail>('progress', { detail: { stage, message } }));
  }

  private setTryEnabled(on: boolean): void {
    this.ui.tryButton.disabled = !on;
  }

  /** Shows a readable message inside the element, goes to the error state and dispatches `error`. */
  private fail(message: string, code: string): void {
    this._error = message;
    this.ui.error.textContent = message;
    this.ui.error.hidden = false;
    this.setStatus('');
    this.setState('error');
    if (!this.chairData?.report && !this.view?.hasProduct) this.ui.note(this.words.noChairToShow);
    this.dispatchEvent(new CustomEvent<ErrorDetail>('error', { detail: { message, code } }));
  }

  private clearError(): void {
    this._error = null;
    this.ui.error.hidden = true;
    this.ui.error.textContent = '';
  }
}

reflectAttributes(ChairFitElement.prototype, CHAIR_FIT);

function sameParams(a: BodyParams, b: BodyParams): boolean {
  return a.sex === b.sex && Math.abs(a.stature_m - b.stature_m) < 1e-4 && Math.abs(a.mass_kg - b.mass_kg) < 1e-3;
}
