// The page's queue for the cards' chair analyses: the core's worker answers one request at a time, so
// sixty cards asking at once would wait behind each other in the order they asked, and a card scrolled
// past would still hold up the one the shopper is looking at. The queue sends one task at a time (a fit
// the shopper asked for goes to the worker directly and waits for at most the one analysis running), picks
// the most urgent task when one finishes (the lowest priority number: the card nearest the viewport), and
// drops tasks nobody wants any more (a card that left before its turn) without running them.

interface Entry {
  run: () => Promise<unknown>;
  priority: () => number;
  stillWanted: () => boolean;
  order: number;
  resolve: (value: { ran: true; value: unknown } | { ran: false }) => void;
  reject: (err: unknown) => void;
}

export type QueueOutcome<T> = { ran: true; value: T } | { ran: false };

/** Where the page's one analysis queue is kept (on globalThis: two copies of the script share it). */
const PAGE_QUEUE = Symbol.for('chairfit.AnalysisQueue');

export class TaskQueue {
  private readonly waiting: Entry[] = [];
  private running = 0;
  private added = 0;

  constructor(private readonly concurrency = 1) {}

  /** The page's queue for chair analyses. */
  static analyses(): TaskQueue {
    const page = globalThis as { [PAGE_QUEUE]?: TaskQueue };
    page[PAGE_QUEUE] ??= new TaskQueue(1);
    return page[PAGE_QUEUE];
  }

  /** Tasks waiting (not running). */
  get waitingCount(): number {
    return this.waiting.length;
  }

  /** Tasks running now. */
  get runningCount(): number {
    return this.running;
  }

  /**
   * Runs `run` when its turn comes: `priority` is asked at each pick (lower first; ties in the order
   * added); a task whose `stillWanted` is false by then settles as `{ran: false}` without running.
   */
  add<T>(run: () => Promise<T>, options: { priority?: () => number; stillWanted?: () => boolean } = {}): Promise<QueueOutcome<T>> {
    return new Promise<QueueOutcome<T>>((resolve, reject) => {
      this.waiting.push({
        run, priority: options.priority ?? (() => 0), stillWanted: options.stillWanted ?? (() => true), order: this.added++,
        resolve: resolve as Entry['resolve'], reject,
      });
      this.pump();
    });
  }

  private pump(): void {
    while (this.running < this.concurrency) {
      const next = this.pick();
      if (!next) return;
      this.running++;
      let p: Promise<unknown>;
      try {
        p = next.run();
      } catch (err) {
        p = Promise.reject(err);
      }
      p.then((value) => next.resolve({ ran: true, value }), (err: unknown) => next.reject(err)).finally(() => {
        this.running--;
        this.pump();
      });
    }
  }

  /** The most urgent task still wanted (those no longer wanted are settled on the way). */
  private pick(): Entry | null {
    for (let i = this.waiting.length - 1; i >= 0; i--) {
      const e = this.waiting[i];
      if (!e.stillWanted()) {
        this.waiting.splice(i, 1);
        e.resolve({ ran: false });
      }
    }
    if (this.waiting.length === 0) return null;
    let best = 0, bestPriority = Infinity;
    this.waiting.forEach((e, i) => {
      const p = e.priority();
      if (p < bestPriority || (p === bestPriority && e.order < this.waiting[best].order)) { best = i; bestPriority = p; }
    });
    return this.waiting.splice(best, 1)[0];
  }
}
