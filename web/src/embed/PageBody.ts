// The page's one body: the shopper's stored body (BodyStore, localStorage under the app's key, so the app on
// the same site shows it too) shared by every <chair-fit> and <chair-fit-body> of the page. A change made in
// one of them reaches the others at once (listeners), and the page's other tabs through the `storage`
// event (the browser fires it in every other document of the origin when the key is written).
import { BodyStore, STORAGE_KEY } from '../BodyStore';
import type { BodyValues } from '../bodyProfile';
import { localUnits, type UnitSystem } from '../units';

/** Why the body changed: here (a form of this page) or in another tab. */
export type BodyChange = 'here' | 'other-tab';

const PAGE_BODY = Symbol.for('chairfit.PageBody');

export class PageBody {
  private storeInstance: BodyStore | null = null;
  private readonly listeners = new Set<(why: BodyChange) => void>();
  private readonly bars = new Set<Element>();

  private constructor() {
    if (typeof window === 'undefined') return;
    window.addEventListener('storage', (e) => {
      // e.key null: the whole storage was cleared
      if (e.key !== null && e.key !== STORAGE_KEY) return;
      this.storeInstance = null;  // read again on next use
      this.notify('other-tab');
    });
  }

  /** The page's one body. */
  static shared(): PageBody {
    const page = globalThis as { [PAGE_BODY]?: PageBody };
    page[PAGE_BODY] ??= new PageBody();
    return page[PAGE_BODY];
  }

  /** The stored bodies (read on first use, and again after another tab wrote them). */
  get store(): BodyStore {
    this.storeInstance ??= new BodyStore(undefined, localUnits());
    return this.storeInstance;
  }

  /** The body every card without a body attribute fits. */
  get values(): BodyValues {
    return this.store.selected;
  }

  get units(): UnitSystem {
    return this.store.units;
  }

  /** Saves new numbers for the body (the stored measurements stay) and tells every card. */
  update(values: BodyValues): void {
    const s = this.store;
    s.update(s.selected.id, { ...values, measurements: { ...s.selected.measurements } });
    this.notify('here');
  }

  /** Saves the unit system and tells every card. */
  setUnits(units: UnitSystem): void {
    this.store.units = units;
    this.notify('here');
  }

  /** Calls `listener` after each change; returns the function that stops it. */
  subscribe(listener: (why: BodyChange) => void): () => void {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  }

  /** A <chair-fit-body> bar joins or leaves the page: while there is one, the cards show no form of their own. */
  addBar(bar: Element): void {
    this.bars.add(bar);
    this.notify('here');
  }

  removeBar(bar: Element): void {
    this.bars.delete(bar);
    this.notify('here');
  }

  /** The page's body bar, if it has one (the first connected). */
  get bar(): Element | null {
    for (const b of this.bars) if (b.isConnected) return b;
    return null;
  }

  private notify(why: BodyChange): void {
    for (const l of [...this.listeners]) l(why);
  }
}
