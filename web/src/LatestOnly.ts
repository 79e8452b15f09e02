// Runs an async task for the latest value only: while one run is in flight, newer values wait, and each
// newer value replaces the one waiting (its run() settles as "superseded" without running). So a live
// preview fed by every keystroke does at most one run at a time and always ends on the latest value.

export type LatestOutcome<R> = { status: 'done'; result: R } | { status: 'superseded' };

interface Waiting<T, R> {
  value: T;
  resolve: (o: LatestOutcome<R>) => void;
  reject: (err: unknown) => void;
}

export class LatestOnly<T, R> {
  private running = false;
  private waiting: Waiting<T, R> | null = null;

  constructor(private readonly task: (value: T) => Promise<R>) {}

  /** True while a run is in flight or waiting. */
  get busy(): boolean {
    return this.running || this.waiting !== null;
  }

  /** Runs `task(value)` now, or after the run in flight; rejects when the task rejects. */
  run(value: T): Promise<LatestOutcome<R>> {
    return new Promise<LatestOutcome<R>>((resolve, reject) => {
      if (this.waiting) this.waiting.resolve({ status: 'superseded' });
      this.waiting = { value, resolve, reject };
      if (!this.running) this.next();
    });
  }

  /** Drops the value waiting (its run() settles as superseded); the run in flight goes on. */
  clear(): void {
    this.waiting?.resolve({ status: 'superseded' });
    this.waiting = null;
  }

  private next(): void {
    const w = this.waiting;
    if (!w) return;
    this.waiting = null;
    this.running = true;
    let p: Promise<R>;
    try {
      p = this.task(w.value);
    } catch (err) {
      p = Promise.reject(err);
    }
    p.then((result) => w.resolve({ status: 'done', result }), (err: unknown) => w.reject(err))
      .finally(() => {
        this.running = false;
        this.next();
      });
  }
}
