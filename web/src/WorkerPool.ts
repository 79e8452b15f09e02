// The app's pool of core workers for the long jobs (the catalogue ranked, the saved bodies compared, a
// design suggested): the page's own worker (CoreClient.shared(), already warm) and up to `size - 1` more,
// started on the first job, each sent the body data once; the jobs' fits are spread over them (runPooled:
// each worker takes the next fit when it is free). One signal cancels the whole job: every worker with a
// request in flight is restarted (a running wasm call cannot be stopped otherwise). The extra workers are
// stopped after a while without a job, so their memory (each holds its own wasm heap) is given back.
import { runPooled, type BatchResult, type PooledOptions } from './batch';
import type { BodyData, CoreClient } from './CoreClient';

/** At most this many workers: past four the gain is small and each holds its own wasm heap (100+ MB after a big chair). */
export const MAX_POOL_WORKERS = 4;
/** The extra workers are stopped this long after the last job ends. */
export const POOL_IDLE_MS = 120_000;

declare global {
  /** the pool's size, for measuring (bench/browser.mjs sets it before the page loads) */
  interface Window { __chairfitPoolSize?: number }
}

/** The pool size for this device: its logical processors, capped (at least one). */
export function poolSize(processors = typeof navigator !== 'undefined' ? navigator.hardwareConcurrency : 1,
  forced = typeof window !== 'undefined' ? window.__chairfitPoolSize : undefined): number {
  const n = Number.isInteger(forced) && (forced as number) >= 1 ? (forced as number) : processors || 1;
  return Math.max(1, Math.min(MAX_POOL_WORKERS, Math.floor(n)));
}

export interface PoolJobOptions<T> extends PooledOptions<T> {
  /** the jobs' fits build bodies from numbers: every worker gets the body data first (once) */
  bodyData?: () => Promise<BodyData>;
}

export class WorkerPool {
  private readonly extra: CoreClient[] = [];
  private idleTimer: ReturnType<typeof setTimeout> | null = null;
  private jobs = 0;

  /** `main` is the page's worker; `spawn` starts another (CoreClient.create). */
  constructor(private readonly main: CoreClient, private readonly spawn: () => CoreClient, readonly size = poolSize(),
    private readonly idleMs = POOL_IDLE_MS) {}

  /** How many workers are started now (the page's own included). */
  get started(): number {
    return 1 + this.extra.length;
  }

  /**
   * Runs `task` on every item, spread over the pool's workers (`client` is the worker's); the outcomes
   * in the items' order, as runPooled gives them. Never rejects: a worker that cannot take the body data
   * fails the items it would have run, with that error.
   */
  async run<T, R>(items: readonly T[], task: (client: CoreClient, item: T, index: number) => Promise<R>,
    options: PoolJobOptions<T> = {}): Promise<BatchResult<T, R> & { workers: number }> {
    this.jobs++;
    this.stopIdleTimer();
    try {
      const clients = this.clients(Math.min(this.size, Math.max(1, items.length)));
      const ready = clients.map((c) => (options.bodyData ? c.ensureBodyData(options.bodyData) : Promise.resolve()));
      const result = await runPooled(items, clients.length, async (item, index, lane) => {
        await ready[lane];
        return task(clients[lane], item, index);
      }, options);
      return { ...result, workers: clients.length };
    } finally {
      this.jobs--;
      if (this.jobs === 0) this.startIdleTimer();
    }
  }

  /** The first `n` workers: the page's own, then extra ones (started now when missing). */
  private clients(n: number): CoreClient[] {
    while (1 + this.extra.length < n) this.extra.push(this.spawn());
    return [this.main, ...this.extra].slice(0, n);
  }

  private startIdleTimer(): void {
    if (this.extra.length === 0 || this.idleMs <= 0 || !Number.isFinite(this.idleMs)) return;
    this.idleTimer = setTimeout(() => this.stopExtra(), this.idleMs);
  }

  private stopIdleTimer(): void {
    if (this.idleTimer !== null) clearTimeout(this.idleTimer);
    this.idleTimer = null;
  }

  /** Stops the extra workers (the page's own stays). */
  stopExtra(): void {
    this.stopIdleTimer();
    for (const c of this.extra.splice(0)) c.dispose();
  }
}
