// "Try it": the body seated on the chair in the worker (cancellable), drawn in the 3D view with the pressure
// overlay on request, and told in words on the result card (FitBar, FitCard); the chairs tried for a body are
// kept (TriedFits), compared (FitComparison) and shown again when their chair and body are chosen again.
import type { AppState } from '../AppState';
import { isCancelled, type CoreClient, type FitResult } from '../CoreClient';
import { FitBar } from '../FitBar';
import { FitCard } from '../FitCard';
import { FitComparison } from '../FitComparison';
import type { JobLock } from '../JobLock';
import { fitProblem, readableMessage } from '../messages';
import { copyModelFile } from '../modelFiles';
import type { ProgressResponse } from '../protocol';
import { Signal } from '../Signal';
import { TriedFits, type TriedFit } from '../TriedFits';
import type { BodyController } from './BodyController';
import type { ChairController, ChairSource } from './ChairController';

export interface FitHosts {
  bar: HTMLElement;
  card: HTMLElement;
  pressureToggle: HTMLButtonElement;
}

/** The progress line for each stage the worker reports. */
const STAGES: Partial<Record<ProgressResponse['stage'], string>> = {
  'loading-core': 'Starting the fitting engine…',
  'loading-body-data': 'Loading the body model…',
  decompressing: 'Decompressing the file…',
  fitting: 'Seating the body on the chair…',
};

export class FitController {
  /** dispatched when a fit starts or ends */
  readonly activity = new Signal();
  /** dispatched when another fit is shown, or the one shown goes stale or fresh */
  readonly shownChanged = new Signal();
  readonly tried = new TriedFits();
  private readonly bar: FitBar;
  private readonly card: FitCard;
  private readonly comparison: FitComparison;
  private shownFit: TriedFit | null = null;
  private fitting = false;
  /** the seat to prefer when a chair is shown again from a list */
  private preferredSeat: number | null = null;
  private pressureWanted = false;

  constructor(private readonly hosts: FitHosts, private readonly client: CoreClient, private readonly app: AppState,
    private readonly chair: ChairController, private readonly body: BodyController, private readonly jobs: JobLock) {
    this.bar = new FitBar(hosts.bar, { onTry: (seat) => { void this.run(seat); }, onCancel: () => this.cancel() });
    this.card = new FitCard(hosts.card, () => { void this.run(this.bar.seat); });
    this.comparison = new FitComparison(this.card.comparisonHost, (key) => this.pickTried(key));
    hosts.pressureToggle.addEventListener('click', () => {
      this.pressureWanted = !this.pressureWanted;
      this.chair.viewer?.showPressure(this.pressureWanted);
      this.updatePressureToggle(true);
    });
  }

  /** True while a fit runs. */
  get busy(): boolean {
    return this.fitting;
  }

  /** The fit on the card and in the 3D view, or null before the first. */
  get shown(): TriedFit | null {
    return this.shownFit;
  }

  /** The seat chosen in the bar (0-based). */
  get seat(): number {
    return this.bar.seat;
  }

  /** The next time the chair is shown with a fit from memory, the fit on this seat is preferred. */
  preferSeat(seat: number | null): void {
    this.preferredSeat = seat;
  }

  /** The fit bar says what Try it would seat on what, or why it cannot now. */
  updateTarget(): void {
    const chair = this.chair.current;
    const reading = this.chair.busy ? 'Reading the chair…' : this.chair.waitingFor;
    const blocked = this.jobs.blocking() ?? (!chair ? (reading ?? 'Choose a chair first.') : reading ?? (this.body.readingFile ? 'Reading your avatar…' : null));
    this.bar.setTarget(this.body.current().name, chair?.title ?? null, chair?.report.seats.length ?? 0, blocked);
  }

  /** Seats the current body on seat `seat` of the chair shown. */
  async run(seat: number): Promise<void> {
    const chair = this.chair.current;
    if (!chair || this.fitting || this.jobs.kind || this.chair.waitingFor) return;
    const body = this.body.current();
    const t0 = performance.now();
    this.setFitting(true);
    this.app.fit.state = 'running';
    this.app.fit.error = null;
    const stage = (text: string): void => { this.bar.setStage(text); this.app.fit.stage = text; };
    this.bar.setRunning('Preparing the fit…');
    this.app.fit.stage = 'Preparing the fit…';
    this.card.clearError();
    try {
      const input = body.input();
      if ('params' in input) {
        stage('Waiting for the body model…');
        await this.body.bodyData();
      }
      stage('Seating the body on the chair…');
      const result = await this.client.fitChair(copyModelFile(chair), input, { seat, scale: chair.scale, onProgress: (p) => stage(STAGES[p.stage] ?? p.message) });
      stage('Drawing the result…');
      await this.show(this.remember(chair, body.key, body.name, result, seat), t0);
      this.app.fit.state = 'done';
      this.revealResult();
    } catch (err) {
      this.failed(err, chair, body.fileName, seat);
    } finally {
      this.app.fit.stage = '';
      this.bar.setIdle();
      this.setFitting(false);
    }
  }

  /** Keeps a fit made for a body on a chair (Try it, the family table, the ranking, the designer). */
  remember(chair: ChairSource, bodyKey: string, bodyName: string, result: FitResult, seat: number): TriedFit {
    return this.tried.remember(chair, bodyKey, bodyName, result, seat);
  }

  /**
   * Draws a fit on the chair shown (when it is that chair) and shows it on the card; `t0` is when Try it
   * was pressed (null for a fit shown again).
   */
  async show(entry: TriedFit, t0: number | null, keepView = false): Promise<void> {
    const viewer = this.chair.viewer;
    let drawError: unknown = null;
    if (viewer && this.chair.current?.key === entry.chair.key) {
      await viewer.showSeatedBody(entry.glb, entry.bodyName, { keepView }).catch((err: unknown) => { drawError = err; });
      viewer.setPressureOverlay(entry.overlay, this.pressureWanted && entry.overlay !== null);
    }
    this.updatePressureToggle(entry.overlay !== null);
    const roundTrip_ms = t0 !== null ? performance.now() - t0 : null;
    if (roundTrip_ms !== null) this.app.fit.roundTrip_ms = roundTrip_ms;
    this.card.show({ report: entry.report, bodyName: entry.bodyName, chairTitle: entry.chairTitle, roundTrip_ms });
    if (drawError) this.card.showError('The seated body could not be drawn', `${readableMessage(drawError, '')} The numbers below are still right.`);
    this.shownFit = entry;
    this.bar.selectSeat(entry.seat);
    this.app.fit.shown = { chair: entry.chairTitle, body: entry.bodyName, seat: entry.seat };
    this.app.fit.report = entry.report;
    this.app.fit.results++;
    this.refreshStale();
  }

  /** After the chair or the body changed: show a fit already made for both, or mark the one shown as stale. */
  async chairOrBodyChanged(): Promise<void> {
    const body = this.body.current();
    const chair = this.chair.current;
    if (chair && !this.fitting) {
      const best = this.tried.best(body.key, chair.key, this.preferredSeat);
      this.preferredSeat = null;
      if (best && !(this.shownFit === best && this.chair.viewer?.hasBody)) {
        best.bodyName = body.name;
        await this.show(best, null);
        return;
      }
    }
    this.refreshStale();
  }

  /** Marks the fit shown as stale when it is for another body or chair than those chosen now; lists the chairs tried. */
  refreshStale(): void {
    const f = this.shownFit;
    if (!f) { this.app.fit.stale = false; return; }
    const current = this.chair.current;
    const sameBody = f.bodyKey === this.body.current().key;
    const sameChair = current?.key === f.chair.key;
    let why: string | null = null;
    if (!sameBody && !sameChair) why = `This fit is for ${f.bodyName} on ${f.chairTitle}; you have chosen another body and chair since.`;
    else if (!sameBody) why = `This fit is for ${f.bodyName} as it was; you have changed the body since.`;
    else if (!sameChair) why = `This fit is for ${f.chairTitle}; the chair shown now is ${current?.title ?? 'another'}.`;
    this.card.setStale(why);
    this.chair.viewer?.setBodyStale(why !== null);
    this.app.fit.stale = why !== null;
    const entries = this.tried.forBody(f.bodyKey);
    this.comparison.show(f.bodyName, entries, f.chairKey);
    this.app.fit.compared = entries.length;
    this.shownChanged.dispatch();
  }

  private failed(err: unknown, chair: ChairSource, avatarFile: string | null, seat: number): void {
    if (isCancelled(err)) {
      this.app.fit.state = 'cancelled';
      this.bar.setNote(this.shownFit ? 'Fit cancelled. The result shown before stays.' : 'Fit cancelled.');
      return;
    }
    const problem = fitProblem(err, chair.fileName, chair.title, avatarFile);
    const actions = problem.kind === 'avatar' ? [{ label: 'Use the body from my numbers', run: () => this.body.useNumbers() }]
      : problem.kind === 'stopped' || problem.kind === 'other' ? [{ label: 'Try it again', run: () => { void this.run(seat); } }] : [];
    this.card.showError(problem.title, problem.detail, actions);
    this.app.fit.state = 'failed';
    this.app.fit.error = `${problem.title}: ${problem.detail}`;
    this.app.lastError = this.app.fit.error;
  }

  /**
   * Brings the result into sight: on a wide screen the page is scrolled so that the card starts under the
   * header (the 3D view stays beside it); on a narrow one the card is scrolled to when it is out of sight.
   */
  private revealResult(): void {
    const card = this.hosts.card;
    if (!window.matchMedia('(min-width: 901px)').matches) { this.card.reveal(); return; }
    const header = document.querySelector('.top')?.getBoundingClientRect().height ?? 0;
    const top = card.getBoundingClientRect().top;
    if (top <= header + 1) return;
    const smooth = !window.matchMedia('(prefers-reduced-motion: reduce)').matches;
    window.scrollBy({ top: top - header, behavior: smooth ? 'smooth' : 'auto' });
  }

  private cancel(): void {
    if (!this.fitting) return;
    this.client.cancel();  // the worker is restarted; the chair, avatar or body it was also working on are sent again
  }

  private setFitting(on: boolean): void {
    this.fitting = on;
    this.activity.dispatch();
  }

  private updatePressureToggle(available: boolean): void {
    const toggle = this.hosts.pressureToggle;
    toggle.hidden = !available;
    toggle.setAttribute('aria-pressed', String(available && this.pressureWanted));
    toggle.textContent = available && this.pressureWanted ? 'Hide pressure' : 'Show pressure';
    this.app.fit.pressureShown = Boolean(this.chair.viewer?.pressureVisible);
  }

  /** A row of the comparison list: that chair again (its fit for the body shows once it is read). */
  private pickTried(key: string): void {
    const entry = this.shownFit ? this.tried.get(this.shownFit.bodyKey, key) : undefined;
    if (!entry) return;
    this.preferredSeat = entry.seat;
    if (this.chair.current?.key === entry.chair.key) { void this.chairOrBodyChanged(); return; }
    const c = entry.chair;
    void this.chair.open(c, c.title, c.catalogueId);
  }
}
