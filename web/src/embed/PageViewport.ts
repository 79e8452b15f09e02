// Where each card is against the viewport, for the whole page with two IntersectionObservers (one of
// each, whatever the number of cards): `near` (within one screen height above or below: time to fetch,
// analyse and draw its chair, so that it is drawn when it scrolls in), and `resident`
// (within two screen heights: outside it a card gives its 3D view and its file back, so that memory
// stays bounded however long the page). Without IntersectionObserver every card counts as both.

export interface ViewportWatcher {
  near(on: boolean): void;
  resident(on: boolean): void;
}

/** How far ahead of the screen a card counts as near, and how far it stays resident (screen heights). */
export const NEAR_MARGIN = '100% 0px';
export const RESIDENT_MARGIN = '200% 0px';

const PAGE_VIEWPORT = Symbol.for('chairfit.PageViewport');

type Kind = keyof ViewportWatcher;

export class PageViewport {
  private readonly watchers = new Map<Element, ViewportWatcher>();
  private readonly observers: Partial<Record<Kind, IntersectionObserver>> = {};

  private constructor() {
    if (typeof IntersectionObserver === 'undefined') return;
    const make = (kind: Kind, rootMargin: string): IntersectionObserver => new IntersectionObserver((entries) => {
      for (const e of entries) this.watchers.get(e.target)?.[kind](e.isIntersecting);
    }, { rootMargin, threshold: 0 });
    this.observers.near = make('near', NEAR_MARGIN);
    this.observers.resident = make('resident', RESIDENT_MARGIN);
  }

  /** The page's one viewport tracker. */
  static shared(): PageViewport {
    const page = globalThis as { [PAGE_VIEWPORT]?: PageViewport };
    page[PAGE_VIEWPORT] ??= new PageViewport();
    return page[PAGE_VIEWPORT];
  }

  /** Tells `watcher` about `el` from now on (each observer reports the current state first). */
  watch(el: Element, watcher: ViewportWatcher): void {
    this.watchers.set(el, watcher);
    if (!this.observers.near) {
      watcher.resident(true);
      watcher.near(true);
      return;
    }
    for (const o of Object.values(this.observers)) o.observe(el);
  }

  unwatch(el: Element): void {
    this.watchers.delete(el);
    for (const o of Object.values(this.observers)) o.unobserve(el);
  }

  /** How far `el` is from the screen, in pixels (0 when any of it is on screen): the queue's priority. */
  static distance(el: Element): number {
    const r = el.getBoundingClientRect();
    const h = window.innerHeight || document.documentElement.clientHeight;
    if (r.bottom < 0) return -r.bottom;
    if (r.top > h) return r.top - h;
    return 0;
  }
}
