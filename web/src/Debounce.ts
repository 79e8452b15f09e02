// A debounce: the live body preview builds once typing pauses.

/** Calls `fn` once `delayMs` after the last push (the live preview's debounce). */
export class Debounce<T> {
  private timer: ReturnType<typeof setTimeout> | null = null;
  private value: T | undefined;

  constructor(private readonly delayMs: number, private readonly fn: (value: T) => void) {}

  push(value: T): void {
    this.value = value;
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = setTimeout(() => this.flush(), this.delayMs);
  }

  /** Calls now with the value pushed last, if any is waiting. */
  flush(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    const pending = this.timer !== null;
    this.timer = null;
    if (pending) this.fn(this.value as T);
  }

  cancel(): void {
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
  }

  get pending(): boolean {
    return this.timer !== null;
  }
}
