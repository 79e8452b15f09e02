// Designer mode ("Design one"): the generator's parameters as sliders (DesignerPanel); each pause remakes the
// chair in the worker and seats the body on it again, and "Suggest" searches the design for a better score
// for the selected body or every saved body (paper Sec 6.3). Only the latest design moved to is shown.
import type { ChairDesign } from '../../../wasm/js/chairfit.js';
import type { AppState } from '../AppState';
import type { Catalogue } from '../Catalogue';
import { DESIGN_DEBOUNCE_MS, SUGGEST_EVALUATIONS, SUGGEST_MAX_BODIES } from '../constants';
import { CoreError, isCancelled, resendWhenCancelled, type CoreClient, type FitResult, type GeneratedChair } from '../CoreClient';
import { Debounce } from '../Debounce';
import { combineSuggestions, designKey, designProblem, otherStarts, summariseSuggestion } from '../design';
import { DesignerPanel } from '../DesignerPanel';
import { bodyParamsOf } from '../bodyProfile';
import { JOB_WAIT, type JobLock } from '../JobLock';
import { LatestOnly, type Ticket } from '../LatestOnly';
import { fitProblemText, readableMessage } from '../messages';
import { Signal } from '../Signal';
import { Tabs } from '../Tabs';
import type { WorkerPool } from '../WorkerPool';
import type { BodyController } from './BodyController';
import type { ChairController, ChairSource } from './ChairController';
import type { FitController } from './FitController';

export interface DesignerHosts {
  panel: HTMLElement;
  tabs: HTMLElement;
  /** the chair picker, marked "designing" while the designer tab is open */
  picker: HTMLElement | null;
}

/** A design to make and fit; `chairStill` turns false once another chair is chosen (that choice then stands). */
interface DesignRequest { design: ChairDesign; chairStill: Ticket }
interface DesignRun { made: GeneratedChair; fit: FitResult; bodyKey: string; bodyName: string; started: number }

/** A list of names: "Me", "Me and Partner", "Me, Partner and Kid". */
function names(list: readonly string[]): string {
  return list.length <= 1 ? (list[0] ?? '') : `${list.slice(0, -1).join(', ')} and ${list[list.length - 1]}`;
}

export class DesignerController {
  /** dispatched when a designed chair is shown (it is in no list) */
  readonly shown = new Signal();
  private readonly panel: DesignerPanel;
  private readonly debounce = new Debounce<DesignRequest>(DESIGN_DEBOUNCE_MS, (r) => { void this.refit(r); });
  /** at most one design is made and fitted at a time; a newer one waits and replaces any waiting before it */
  private readonly runs: LatestOnly<DesignRequest, DesignRun>;
  private readonly tabs: Tabs;
  /** true while openDesign switches to the designer tab (the design it opens replaces the one the tab would load) */
  private opening = false;

  constructor(private readonly hosts: DesignerHosts, private readonly client: CoreClient, private readonly pool: WorkerPool, private readonly app: AppState,
    private readonly chair: ChairController, private readonly body: BodyController, private readonly fit: FitController,
    private readonly jobs: JobLock, private readonly catalogue: Catalogue) {
    this.panel = new DesignerPanel(hosts.panel, {
      onKind: (kind) => { void this.startDesign(kind, true); },
      onChange: (design, immediate) => this.designChanged(design, immediate),
      onSuggest: (forAll) => { void this.suggest(forAll); },
      onCancelSuggest: () => this.jobs.cancel('suggest'),
    });
    this.tabs = new Tabs(hosts.tabs, (id) => { void this.toggled(id === 'tab-designer'); });
    this.runs = new LatestOnly((r: DesignRequest, ticket: Ticket) => resendWhenCancelled(() => this.makeAndFit(r.design), ticket), { dropStale: true });
    catalogue.loaded.add(() => this.panel.setKinds(catalogue.kinds(), 'office'));
  }

  /** "Suggest" says whom it would search for, or why it cannot start now. */
  updateSuggestTarget(): void {
    // The design search takes bodies from numbers: the saved body's, also while an avatar file is in use.
    const store = this.body.store;
    this.panel.setSuggestTarget(store.selected.name, store.bodies.length, this.jobs.blocking('suggest') ?? (this.fit.busy ? 'Wait for the fit to finish.' : null));
  }

  /** Opens `design` (a shared link's) in designer mode and makes and fits it with the body in use. */
  async openDesign(design: ChairDesign): Promise<void> {
    this.opening = true;
    try { this.tabs.select('tab-designer'); } finally { this.opening = false; }
    this.app.designer.active = true;
    this.hosts.picker?.classList.add('designing');
    this.panel.setKinds(this.catalogue.kinds(), design.kind);
    this.panel.setDesign(design);
    this.panel.clearSuggestion();
    this.panel.clearError();
    this.app.designer = { ...this.app.designer, kind: design.kind, design, state: 'waiting', error: null, suggestion: null };
    this.debounce.cancel();
    this.runs.supersede();
    await this.refit({ design, chairStill: this.chair.mark() });
  }

  private async toggled(on: boolean): Promise<void> {
    this.app.designer.active = on;
    this.hosts.picker?.classList.toggle('designing', on);
    if (!on || this.opening) return;
    const current = this.chair.current;
    const chairKind = this.catalogue.entries.find((e) => e.id === current?.catalogueId)?.kind ?? null;
    const showingDesign = current?.key.startsWith('design:') ?? false;
    if (this.panel.design && (showingDesign || !chairKind)) return;  // go on with the design shown
    await this.startDesign(chairKind ?? 'office', false);
  }

  /** Loads a kind's design into the sliders (the catalogue's, else the generator's default); `show` picks its demo chair. */
  private async startDesign(kind: string, show: boolean): Promise<void> {
    this.panel.setKinds(this.catalogue.kinds(), kind);
    const entry = this.catalogue.byKind(kind);
    let design = entry?.design && typeof entry.design.kind === 'string' ? entry.design as ChairDesign : null;
    this.debounce.cancel();
    this.runs.supersede();  // a design of the kind before is not shown
    this.panel.clearError();
    try {
      design ??= await this.client.defaultChairDesign(kind);
    } catch (err) {
      this.panel.showError(`The ${kind} design did not load`, readableMessage(err, ''));
      return;
    }
    this.panel.setDesign(design);
    this.panel.clearSuggestion();
    this.app.designer = { ...this.app.designer, kind, design, state: 'idle', error: null, suggestion: null };
    this.panel.setStatus(`Move a slider to make this ${entry?.name.toLowerCase() ?? kind} again and seat ${this.body.current().name} on it.`);
    if (show && entry && this.chair.current?.key !== `catalogue:${entry.id}`) await this.chair.openCatalogue(entry);
  }

  private designChanged(design: ChairDesign, immediate: boolean): void {
    this.app.designer.design = design;
    this.app.designer.state = 'waiting';
    this.runs.supersede();  // a design made before this one is dropped, not drawn
    const request = { design, chairStill: this.chair.mark() };
    if (immediate) { this.debounce.cancel(); void this.refit(request); } else this.debounce.push(request);
  }

  /** The chair made from the design and the body seated on it (one worker request after the other). */
  private async makeAndFit(design: ChairDesign): Promise<DesignRun> {
    const started = performance.now();
    const body = this.body.current();
    const made = await this.client.generateChair(design);
    const glb = made.glb.slice();  // the fit transfers its copy
    const input = body.input();
    if ('params' in input) await this.body.bodyData();
    const fit = await this.client.fitChair({ bytes: made.glb, fileName: `${design.kind}-design.glb` }, input, { seat: 0 });
    return { made: { ...made, glb }, fit, bodyKey: body.key, bodyName: body.name, started };
  }

  private async refit(request: DesignRequest): Promise<void> {
    const { design } = request;
    this.app.designer.state = 'running';
    const job = this.jobs.kind;
    this.panel.setStatus(job ? `${JOB_WAIT[job].replace(/\.$/, '')}: then the chair is made and fitted…` : `Making the chair and seating ${this.body.current().name} on it…`, true);
    let outcome;
    try {
      outcome = await this.runs.run(request);
    } catch (err) {
      this.failed(design, err);
      return;
    }
    // A newer design waits (or is still being moved): this one is dropped, not drawn.
    if (outcome.status === 'superseded') return;
    if (!request.chairStill()) {
      // Another chair was chosen while this design was being made: that choice stands.
      this.panel.setStatus('Not shown: another chair was chosen meanwhile. Move a slider to show your design again.');
      this.app.designer.state = 'idle';
      return;
    }
    await this.show(design, outcome.result);
  }

  private failed(design: ChairDesign, err: unknown): void {
    const generator = err instanceof Error && /^chairfit generator: /.test(err.message);
    const title = generator ? 'This design cannot be made' : 'The designed chair could not be fitted';
    const detail = generator ? `${designProblem((err as Error).message)} Move the slider back a little; the chair shown is the last one made.` : fitProblemText(err, { fileName: `${design.kind}-design.glb`, title: 'this design' });
    this.panel.showError(title, detail);
    this.panel.setStatus('');
    this.app.designer.state = 'failed';
    this.app.designer.error = `${title}: ${detail}`;
    this.app.lastError = this.app.designer.error;
  }

  private async show(design: ChairDesign, run: DesignRun): Promise<void> {
    const { made, fit } = run;
    const kindName = this.catalogue.byKind(design.kind)?.name ?? design.kind;
    const title = `Your design (${kindName.toLowerCase()})`;
    const chair: ChairSource = {
      key: designKey(made.design), title, fileName: `${design.kind}-design.glb`, bytes: made.glb, externals: {}, catalogueId: null, report: fit.report.chair, scale: null, design: made.design,
    };
    this.chair.showMade(chair, fit.chairMesh);  // a chair still being read from the catalogue must not replace the design
    this.shown.dispatch();
    const entry = this.fit.remember(chair, run.bodyKey, run.bodyName, fit, 0);
    await this.fit.show(entry, null, true);
    this.panel.clearError();
    const ms = performance.now() - run.started;
    const measured = fit.report.chair.seats[0]?.designParameters.seatHeight_m ?? null;
    this.panel.setStatus(`Made and fitted in ${(ms / 1000).toFixed(1)} s: ${run.bodyName} on a seat measured ${measured !== null ? `${(measured * 100).toFixed(1)} cm` : '–'} high.`);
    this.app.designer = { ...this.app.designer, state: 'done', refits: this.app.designer.refits + 1, lastRefit_ms: ms, measuredSeatHeight_m: measured, error: null };
  }

  /** "Suggest": the design search for the selected body, or every saved body (at most 8). */
  private async suggest(forAll: boolean): Promise<void> {
    const design = this.panel.design;
    if (!design || this.jobs.kind || this.fit.busy) return;
    const store = this.body.store;
    const bodies = (forAll ? store.bodies.slice(0, SUGGEST_MAX_BODIES) : [store.selected]).map((b) => ({ name: b.name, params: bodyParamsOf(b) }));
    const who = forAll && bodies.length > 1 ? `your ${bodies.length} bodies (${names(bodies.map((b) => b.name))})` : bodies[0].name;
    const controller = this.jobs.start('suggest');
    this.app.designer.suggestion = { state: 'running', bodies: bodies.map((b) => b.name), changed: [], before: null, after: null, seconds: null, error: null };
    this.panel.setSuggesting(`Trying up to ${SUGGEST_EVALUATIONS} designs for ${who}, each made and fitted…`);
    const t0 = performance.now();
    try {
      // The search is one chain of moves (each from the best so far): it runs in one worker. The pool's
      // other workers search from the kind's standard design at the same time, when the sliders have moved
      // from it; the best design found wins, said as a change from the sliders.
      const starts = [design, ...otherStarts(design, [this.catalogue.byKind(design.kind)?.design as ChairDesign | undefined,
        await this.client.defaultChairDesign(design.kind).catch(() => null)])].slice(0, this.pool.size);
      if (starts.length > 1) this.panel.setSuggesting(`Trying up to ${SUGGEST_EVALUATIONS} designs for ${who} from your design, and as many from the standard ${design.kind} design at the same time…`);
      const params = bodies.map((b) => b.params);
      const { outcomes, cancelled } = await this.pool.run(starts, (client, start) => client.suggestDesign(start, params,
        { maxEvaluations: SUGGEST_EVALUATIONS, signal: controller.signal }), { signal: controller.signal, bodyData: this.body.fetchedBodyData });
      if (cancelled) throw new CoreError('cancelled', 'chairfit: cancelled');
      const first = outcomes.find((o) => o.item === design);
      if (!first || !first.ok) throw first && !first.ok ? first.error : new Error('the search gave no answer');
      const s = combineSuggestions(starts.map((st) => { const o = outcomes.find((x) => x.item === st); return o && o.ok ? o.value : null; }));
      if (!s) throw new Error('the search gave no answer');
      const seconds = (performance.now() - t0) / 1000;
      const summary = summariseSuggestion(s);
      this.panel.showSuggestion(summary, who, seconds, () => this.apply(s.best.design));
      this.app.designer.suggestion = { state: 'done', bodies: bodies.map((b) => b.name), changed: s.changed, before: summary.before, after: summary.after, seconds, error: null,
        starts: starts.length, from: s.from };
    } catch (err) {
      const cancelled = isCancelled(err) || controller.signal.aborted;
      const text = cancelled ? 'Suggestion cancelled: the sliders are as they were.' : `The search did not work: ${readableMessage(err, '')}`;
      this.panel.suggestStopped(text);
      if (this.app.designer.suggestion) Object.assign(this.app.designer.suggestion, { state: cancelled ? 'cancelled' : 'failed', error: cancelled ? null : text });
    } finally {
      this.jobs.end(controller);
    }
  }

  /** Puts a suggested design on the sliders and makes and fits it straight away. */
  private apply(design: ChairDesign): void {
    this.panel.setDesign(design);
    this.app.designer.applied++;
    this.designChanged(design, true);
  }
}
