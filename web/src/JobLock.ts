// The long jobs beside "Try it" (the saved bodies compared on the chair, the catalogue ranked, a design
// suggested) run one at a time: each is many fits, or one long search, in the page's one worker. Cancel
// aborts the job's signal, which restarts the worker; whatever else it was doing is sent again by its owner.
import { Signal } from './Signal';

export type JobKind = 'family' | 'ranking' | 'suggest';

/** What a control blocked by a running job says. */
export const JOB_WAIT: Record<JobKind, string> = {
  family: 'Wait for the comparison of your bodies to finish.',
  ranking: 'Wait for the catalogue ranking to finish.',
  suggest: 'Wait for the design suggestion to finish.',
};

export class JobLock {
  /** dispatched when a job starts or ends */
  readonly changed = new Signal();
  private job: { kind: JobKind; controller: AbortController } | null = null;

  /** The job running, or null. */
  get kind(): JobKind | null {
    return this.job?.kind ?? null;
  }

  /** Why a control cannot start now (another job runs), or null. */
  blocking(mine?: JobKind): string | null {
    return this.job && this.job.kind !== mine ? JOB_WAIT[this.job.kind] : null;
  }

  /** Starts a job; its controller's signal cancels its requests. */
  start(kind: JobKind): AbortController {
    const controller = new AbortController();
    this.job = { kind, controller };
    this.changed.dispatch();
    return controller;
  }

  end(controller: AbortController): void {
    if (this.job?.controller === controller) this.job = null;
    this.changed.dispatch();
  }

  /** Cancels the job if it is of this kind (the request's signal cancels it: the worker restarts). */
  cancel(kind: JobKind): void {
    if (this.job?.kind === kind) this.job.controller.abort();
  }
}
