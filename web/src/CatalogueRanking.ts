// "Rank the catalogue for me": the current body seated on every demo chair, one after the other in the
// worker (with progress and Cancel), then the best k (3 unless told) with a button for all of them. By
// the score where the fits are rated; otherwise by what the fits found, said so on the page (no score
// made up). Each row shows that chair with its fit.
import { SUPPORT_ORDER_TEXT, fitSummary, mainIssue, rankFits, scoresOf, verdictLabel, type FitResultReport } from './fitReport';
import { PooledProgressText, type ProgressRow } from './ProgressRow';
import { buildToolSection } from './ToolSection';
import { el } from './dom';

/** One catalogue chair's fit for the body, or why it failed. */
export interface RankedChair {
  id: string;
  name: string;
  report: FitResultReport | null;
  error: string | null;
}

export interface CatalogueRankingHandlers {
  onRank(): void;
  onCancel(): void;
  /** show this chair and the body's fit on it */
  onPick(id: string): void;
}

/** Rows shown before "Show all". */
export const RANK_TOP_K = 3;

export class CatalogueRanking {
  readonly button: HTMLButtonElement;
  private readonly intro: HTMLElement;
  private readonly progress: ProgressRow;
  private readonly note: HTMLElement;
  private readonly result: HTMLElement;
  private expanded = false;
  private last: { body: string; rows: RankedChair[]; cancelled: boolean; total: number; current: string | null } | null = null;

  constructor(root: HTMLElement, private readonly handlers: CatalogueRankingHandlers, private readonly k = RANK_TOP_K) {
    ({ intro: this.intro, button: this.button, progress: this.progress, note: this.note, result: this.result } = buildToolSection(root, {
      key: 'rank', heading: 'The catalogue, ranked for you', buttonId: 'catalogue', buttonText: 'Rank the catalogue for me', working: 'ranking the catalogue',
      onRun: () => this.handlers.onRank(), onCancel: () => this.handlers.onCancel(),
    }));
  }

  /** The body it would rank for and the number of chairs, or why it cannot run now. */
  setTarget(body: string | null, chairs: number, blocked: string | null): void {
    this.button.disabled = this.progress.running || blocked !== null || !body || chairs === 0;
    this.intro.textContent = blocked ?? (body && chairs > 0
      ? `Seats ${body} on each of the ${chairs} demo chairs and shows the best ${Math.min(this.k, chairs)}.`
      : 'Waiting for the catalogue and your body…');
  }

  /** `done` of `total` chairs fitted, the chairs being fitted now (one per worker), how many started (null: as before). */
  setProgress(done: number, total: number, running: readonly string[], started: number | null): void {
    this.note.textContent = '';
    this.button.disabled = true;
    this.progress.step(done, total, this.line.text(running, total, started));
  }
  private readonly line = new PooledProgressText('Seating you on');

  /** The ranking of the chairs that ran (best first); `current` marks the chair shown. */
  show(body: string, rows: RankedChair[], cancelled: boolean, total: number, current: string | null): void {
    this.progress.stop(this.button);
    this.expanded = false;
    this.last = { body, rows, cancelled, total, current };
    this.render();
  }

  /** Marks the chair shown (after a row was picked). */
  setCurrent(id: string | null): void {
    if (!this.last || this.last.current === id) return;
    this.last.current = id;
    this.render();
  }

  showMessage(text: string): void {
    this.progress.stop(this.button);
    this.note.textContent = text;
  }

  private render(): void {
    const last = this.last;
    if (!last) return;
    const { body, rows, cancelled, total, current } = last;
    this.note.textContent = cancelled ? `Cancelled after ${rows.length} of ${total} chairs; the ranking below is of those.` : '';
    const fitted = rows.filter((r): r is RankedChair & { report: FitResultReport } => r.report !== null);
    const failed = rows.filter((r) => r.report === null);
    if (rows.length === 0) { this.result.replaceChildren(); return; }
    const { ranked, by } = rankFits(fitted);
    const all = [...ranked, ...failed];
    const shown = this.expanded ? all : all.slice(0, this.k);
    const heading = el('h3', 'tool-subheading', `${this.expanded || all.length <= this.k ? 'All' : `Top ${shown.length} of`} ${all.length} chairs for ${body}`);
    heading.id = 'rank-list-heading';
    const list = el('ol', 'compare-list rank-list');
    list.dataset.testid = 'catalogue-rank';
    list.setAttribute('aria-labelledby', heading.id);
    for (const r of shown) {
      const li = el('li');
      const b = el('button', 'compare-row');
      b.type = 'button';
      b.dataset.chair = r.id;
      if (r.id === current) b.setAttribute('aria-current', 'true');
      b.appendChild(el('span', 'compare-name', r.name));
      if (r.report) {
        const s = scoresOf(r.report);
        if (s) b.appendChild(el('span', 'compare-score', `${Math.round(s.total)} · ${verdictLabel(s.verdict)}`));
        b.appendChild(el('span', 'compare-summary', fitSummary(r.report)));
        const issue = mainIssue(r.report);
        if (issue) b.appendChild(el('span', 'compare-summary', `Main issue: ${issue}`));
        b.addEventListener('click', () => this.handlers.onPick(r.id));
      } else {
        b.disabled = true;
        b.appendChild(el('span', 'compare-summary', r.error ?? 'The fit failed.'));
      }
      li.appendChild(b);
      list.appendChild(li);
    }
    const parts: HTMLElement[] = [heading, list];
    if (all.length > this.k) {
      const more = el('button', 'button small-button', this.expanded ? `Show the top ${this.k} only` : `Show all ${all.length}`);
      more.type = 'button';
      more.id = 'rank-more';
      more.setAttribute('aria-expanded', String(this.expanded));
      more.addEventListener('click', () => {
        this.expanded = !this.expanded;
        this.render();
        document.getElementById('rank-more')?.focus();
      });
      parts.push(more);
    }
    parts.push(el('p', 'muted small', by === 'score' ? 'Best score E first. Pick a chair to see it with your fit.'
      : `${SUPPORT_ORDER_TEXT} Pick a chair to see it with your fit.`));
    this.result.replaceChildren(...parts);
  }
}
