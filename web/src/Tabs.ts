// Two or more tabs over panels (the WAI-ARIA tabs pattern): the buttons in a tablist, the arrow keys,
// Home and End move between them, Tab goes into the panel shown. The page's markup holds the elements.

export class Tabs {
  private readonly tabs: HTMLButtonElement[];

  /** `tablist` holds buttons with role="tab" and aria-controls naming their panels. */
  constructor(tablist: HTMLElement, private readonly onSelect: (tabId: string) => void) {
    this.tabs = [...tablist.querySelectorAll<HTMLButtonElement>('[role="tab"]')];
    for (const tab of this.tabs) {
      tab.addEventListener('click', () => this.select(tab.id));
      tab.addEventListener('keydown', (e) => {
        const i = this.tabs.indexOf(tab);
        const n = this.tabs.length;
        const to = e.key === 'ArrowRight' || e.key === 'ArrowDown' ? (i + 1) % n
          : e.key === 'ArrowLeft' || e.key === 'ArrowUp' ? (i - 1 + n) % n
            : e.key === 'Home' ? 0 : e.key === 'End' ? n - 1 : -1;
        if (to < 0) return;
        e.preventDefault();
        this.select(this.tabs[to].id);
        this.tabs[to].focus();
      });
    }
  }

  get selected(): string {
    return this.tabs.find((t) => t.getAttribute('aria-selected') === 'true')?.id ?? '';
  }

  /** Shows the panel of tab `id` (and tells the page when it changed). */
  select(id: string): void {
    const was = this.selected;
    for (const tab of this.tabs) {
      const on = tab.id === id;
      tab.setAttribute('aria-selected', String(on));
      tab.tabIndex = on ? 0 : -1;
      const panel = document.getElementById(tab.getAttribute('aria-controls') ?? '');
      if (panel) panel.hidden = !on;
    }
    if (was !== id) this.onSelect(id);
  }
}
