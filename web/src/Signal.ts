// A typed signal, as the three.js editor's controllers use them: a controller dispatches what happened
// ("the chair changed", "something started or stopped") and the entry file connects the listeners.

export class Signal<T = void> {
  private readonly listeners: ((value: T) => void)[] = [];

  /** Calls `listener` on every dispatch, in the order added. */
  add(listener: (value: T) => void): void {
    this.listeners.push(listener);
  }

  dispatch(value: T): void {
    for (const listener of this.listeners) listener(value);
  }
}
