// "Only the latest request may change what is shown": the page's one mechanism for it, in two parts.
// - Latest hands out tickets: each take() makes the tickets taken before it stale, and supersede() makes
//   them all stale (something else now decides what is shown). A slow answer checks its ticket before it
//   changes anything.
// - LatestOnly runs an async task for the latest value only: while one run is in flight, newer values
//   wait, and each newer value replaces the one waiting (its run() settles as "superseded" without
//   running). So a live preview fed by every keystroke does at most one run at a time and always ends on
//   the latest value. With `dropStale`, a run that finishes after a newer value came (or after
//   supersede()) settles as "superseded" too, result or error: only the latest answer is ever shown.

export type LatestOutcome<R> = { status: 'done'; result: R } | { status: 'superseded' };

/** True while the request it was taken for is still the latest one. */
export type Ticket = () => boolean;

export class Latest {
  private generation = 0;

  /** A ticket for a new request; every ticket taken before turns stale. */
  take(): Ticket {
    const mine = ++this.generation;
    return () => mine === this.generation;
  }

  /** A ticket that stays current until the next take() or supersede(), without making others stale. */
  peek(): Ticket {
    const now = this.generation;
    return () => now === this.generation;
  }

  /** Makes every ticket stale. */
  supersede(): void {
    this.generation++;
  }
}

interface Waiting<T, R> {
  value: T;
  ticket: Ticket;
  resolve: (o: LatestOutcome<R>) => void;
  reject: (err: unknown) => void;
}

export interface LatestOnlyOptions {
  /** a run that finishes when it is no longer the latest settles as superseded (default false: as done) */
  dropStale?: boolean;
}

export class LatestOnly<T, R> {
  private running = false;
  private waiting: Waiting<T, R> | null = null;
  private readonly latest = new Latest();
  private readonly dropStale: boolean;

  /** `task` gets the value and its ticket (for progress lines: shown only while the ticket is current). */
  constructor(private readonly task: (value: T, ticket: Ticket) => Promise<R>, options: LatestOnlyOptions = {}) {
    this.dropStale = options.dropStale ?? false;
  }

  /** True while a run is in flight or waiting. */
  get busy(): boolean {
    return this.running || this.waiting !== null;
  }

  /** Runs `task(value)` now, or after the run in flight; rejects when the task rejects. */
  run(value: T): Promise<LatestOutcome<R>> {
    const ticket = this.latest.take();
    return new Promise<LatestOutcome<R>>((resolve, reject) => {
      if (this.waiting) this.waiting.resolve({ status: 'superseded' });
      this.waiting = { value, ticket, resolve, reject };
      if (!this.running) this.next();
    });
  }

  /** Drops the value waiting (its run() settles as superseded); the run in flight goes on. */
  clear(): void {
    this.waiting?.resolve({ status: 'superseded' });
    this.waiting = null;
  }

  /**
   * Something else now decides what is shown: the value waiting is dropped and, with `dropStale`, the run
   * in flight settles as superseded.
   */
  supersede(): void {
    this.latest.supersede();
    this.clear();
  }

  /** A ticket that turns stale at the next run() or supersede(): "nothing newer was asked for since". */
  mark(): Ticket {
    return this.latest.peek();
  }

  private next(): void {
    const w = this.waiting;
    if (!w) return;
    this.waiting = null;
    this.running = true;
    let p: Promise<R>;
    try {
      p = this.task(w.value, w.ticket);
    } catch (err) {
      p = Promise.reject(err);
    }
    // `busy` is up to date (and the next run started) before the caller hears of this one.
    const settle = (deliver: () => void): void => {
      this.running = false;
      this.next();
      if (this.dropStale && !w.ticket()) w.resolve({ status: 'superseded' });
      else deliver();
    };
    p.then((result) => settle(() => w.resolve({ status: 'done', result })), (err: unknown) => settle(() => w.reject(err)));
  }
}
