// The long jobs beside "Try it": every saved body seated on the chair shown (BodyComparison) and the
// catalogue ranked for the body (CatalogueRanking). One job at a time (JobLock), each many fits spread
// over the pool of workers (WorkerPool); Cancel stops them, and every fit made is kept for the comparison
// and Try it.
import type { AppState } from '../AppState';
import { BodyComparison, type BodyRow } from '../BodyComparison';
import { bodyKeyOf, bodyParamsOf } from '../bodyProfile';
import type { Catalogue } from '../Catalogue';
import { CatalogueRanking, type RankedChair } from '../CatalogueRanking';
import type { WorkerPool } from '../WorkerPool';
import { fitFacts, mainIssue, rankFits, scoresOf, type FitResultReport } from '../fitReport';
import type { JobLock, JobKind } from '../JobLock';
import { fitProblemText, readableMessage } from '../messages';
import { copyModelFile } from '../modelFiles';
import type { BodyController } from './BodyController';
import type { ChairController, ChairSource } from './ChairController';
import type { FitController } from './FitController';

export interface JobsHosts {
  family: HTMLElement;
  ranking: HTMLElement;
}


export class JobsController {
  private readonly family: BodyComparison;
  private readonly ranking: CatalogueRanking;

  constructor(hosts: JobsHosts, private readonly pool: WorkerPool, private readonly app: AppState,
    private readonly chair: ChairController, private readonly body: BodyController, private readonly fit: FitController,
    private readonly jobs: JobLock, private readonly catalogue: Catalogue) {
    this.family = new BodyComparison(hosts.family, {
      onCompare: () => { void this.compareBodies(); },
      onCancel: () => this.jobs.cancel('family'),
      onShow: (id) => this.body.select(id),
    });
    this.ranking = new CatalogueRanking(hosts.ranking, {
      onRank: () => { void this.rankCatalogue(); },
      onCancel: () => this.jobs.cancel('ranking'),
      onPick: (id) => this.pickRanked(id),
    });
  }

  /** Each job's button says what it would do, or why it cannot start now. */
  updateTargets(): void {
    const blocked = (mine: JobKind): string | null => this.jobs.blocking(mine) ?? (this.fit.busy ? 'Wait for the fit to finish.' : null);
    this.family.setTarget(this.chair.current?.title ?? null, this.body.store.bodies.length, blocked('family') ?? (this.chair.busy ? 'Reading the chair…' : this.chair.waitingFor));
    this.ranking.setTarget(this.body.current().name, this.catalogue.entries.length, blocked('ranking') ?? (this.body.readingFile ? 'Reading your avatar…' : null));
  }

  /** Marks the ranking's row of the chair shown (null: none of them). */
  markRanked(id: string | null): void {
    this.ranking.setCurrent(id);
  }

  /** Seats every saved body on the chair shown, one after the other; a table of what each fit found. */
  private async compareBodies(): Promise<void> {
    const chair = this.chair.current;
    if (!chair || this.jobs.kind || this.fit.busy || this.chair.waitingFor) return;
    const store = this.body.store;
    const bodies = store.bodies.map((b) => ({ id: b.id, name: b.name, key: bodyKeyOf(bodyParamsOf(b)), params: bodyParamsOf(b) }));
    const controller = this.jobs.start('family');
    const seat = Math.min(this.fit.seat, Math.max(0, chair.report.seats.length - 1));
    const t0 = performance.now();
    let ended = 0;
    this.app.family = { state: 'running', chair: chair.title, rows: [], seconds: null, workers: null };
    this.family.setProgress(0, bodies.length, [], 0);
    try {
      const { outcomes, cancelled, workers } = await this.pool.run(bodies, async (client, b) => {
        const result = await client.fitChair(copyModelFile(chair), { params: b.params }, { seat, scale: chair.scale, signal: controller.signal });
        this.fit.remember(chair, b.key, b.name, result, seat);
        return result;
      }, {
        signal: controller.signal, bodyData: this.body.fetchedBodyData,
        onStart: (i, n, _b, running) => this.family.setProgress(ended, n, running.map((r) => r.name), i + 1),
        onEnd: (done, n, running) => { ended = done; this.family.setProgress(done, n, running.map((r) => r.name), null); },
      });
      this.app.family.workers = workers;
      const rows: BodyRow[] = outcomes.map((o) => o.ok
        ? { bodyId: o.item.id, name: o.item.name, report: o.value.report, error: null }
        : { bodyId: o.item.id, name: o.item.name, report: null, error: fitProblemText(o.error, chair) });
      this.family.show(chair.title, rows, cancelled, store.selected.id);
      this.app.family = { state: cancelled ? 'cancelled' : 'done', chair: chair.title, seconds: (performance.now() - t0) / 1000, rows: rows.map(familyRow), workers };
    } catch (err) {
      this.family.showMessage(`The bodies could not be compared: ${readableMessage(err, '')}`);
      this.app.family.state = 'failed';
    } finally {
      this.jobs.end(controller);
      void this.fit.chairOrBodyChanged();  // the selected body's fit on this chair is among them: show it
    }
  }

  /** Seats the current body on every catalogue chair (seat 1 of each), one after the other; the best first. */
  private async rankCatalogue(): Promise<void> {
    const entries = this.catalogue.entries.slice();
    if (entries.length === 0 || this.jobs.kind || this.fit.busy) return;
    const body = this.body.current();
    const controller = this.jobs.start('ranking');
    const t0 = performance.now();
    let ended = 0;
    this.app.ranking = { state: 'running', body: body.name, rows: [], by: null, seconds: null, workers: null };
    this.ranking.setProgress(0, entries.length, [], 0);
    try {
      const { outcomes, cancelled, workers } = await this.pool.run(entries, async (client, entry) => {
        const fileName = this.catalogue.fileName(entry);
        const bytes = await this.catalogue.bytes(entry);
        const result = await client.fitChair({ bytes: bytes.slice(), fileName }, body.input(), { seat: 0, signal: controller.signal });
        const source: ChairSource = { key: `catalogue:${entry.id}`, title: entry.name, fileName, bytes, externals: {}, catalogueId: entry.id, report: result.report.chair, scale: null };
        this.fit.remember(source, body.key, body.name, result, 0);
        return result;
      }, {
        signal: controller.signal, bodyData: 'params' in body.input() ? this.body.fetchedBodyData : undefined,
        onStart: (i, n, _e, running) => this.ranking.setProgress(ended, n, running.map((r) => r.name), i + 1),
        onEnd: (done, n, running) => { ended = done; this.ranking.setProgress(done, n, running.map((r) => r.name), null); },
      });
      const rows: RankedChair[] = outcomes.map((o) => o.ok
        ? { id: o.item.id, name: o.item.name, report: o.value.report, error: null }
        : { id: o.item.id, name: o.item.name, report: null, error: fitProblemText(o.error, { fileName: this.catalogue.fileName(o.item), title: o.item.name }) });
      this.ranking.show(body.name, rows, cancelled, entries.length, this.chair.current?.catalogueId ?? null);
      const { ranked, by } = rankFits(rows.filter((r) => r.report !== null) as (RankedChair & { report: FitResultReport })[]);
      this.app.ranking = {
        state: cancelled ? 'cancelled' : 'done', body: body.name, by, seconds: (performance.now() - t0) / 1000, workers,
        rows: [...ranked, ...rows.filter((r) => r.report === null)].map((r) => ({ id: r.id, name: r.name, score: r.report ? scoresOf(r.report)?.total ?? null : null, error: r.error })),
      };
    } catch (err) {
      this.ranking.showMessage(`The catalogue could not be ranked: ${readableMessage(err, '')}`);
      this.app.ranking.state = 'failed';
    } finally {
      this.jobs.end(controller);
      this.fit.refreshStale();
    }
  }

  /** A row of the ranking: that chair, with the body's fit on it (from memory once the chair is read). */
  private pickRanked(id: string): void {
    const entry = this.catalogue.byId(id);
    if (!entry) return;
    this.fit.preferSeat(0);
    this.ranking.setCurrent(id);
    if (this.chair.current?.key === `catalogue:${id}`) { void this.fit.chairOrBodyChanged(); return; }
    void this.chair.openCatalogue(entry);
  }
}

/** A row of the family table as the e2e tests read it. */
function familyRow(r: BodyRow): AppState['family']['rows'][number] {
  const f = r.report ? fitFacts(r.report) : null;
  const s = r.report ? scoresOf(r.report) : null;
  return {
    name: r.name, feetOnFloor: f ? f.feet !== 'off' : null, backSupported: f ? f.backSupported : null, knees: f ? f.knees : null,
    score: s ? s.total : null, issue: r.report ? mainIssue(r.report) : null, error: r.error,
  };
}
