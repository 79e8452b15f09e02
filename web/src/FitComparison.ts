// The chairs tried for one body, ranked: by the overall score where the fits have one, otherwise newest
// first with each fit's summary (no score is made up). Each row opens that chair again; its fit for this
// body is then shown straight away.
import { fitSummary, rankTried, scoresOf, verdictLabel, type TriedChair } from './fitReport';

export interface ComparisonEntry extends TriedChair {
  chairTitle: string;
}

export class FitComparison {
  private readonly heading: HTMLElement;
  private readonly note: HTMLElement;
  private readonly list: HTMLOListElement;

  constructor(private readonly root: HTMLElement, private readonly onPick: (chairKey: string) => void) {
    root.classList.add('fit-compare');
    root.dataset.testid = 'fit-compare';
    this.heading = document.createElement('h3');
    this.heading.id = 'fit-compare-heading';
    this.note = document.createElement('p');
    this.note.className = 'muted small';
    this.list = document.createElement('ol');
    this.list.className = 'compare-list';
    this.list.setAttribute('aria-labelledby', this.heading.id);
    root.append(this.heading, this.note, this.list);
    root.hidden = true;
  }

  /** Lists `entries` (the chairs tried for `bodyName`); hidden with fewer than two. `current` is marked. */
  show(bodyName: string, entries: readonly ComparisonEntry[], current: string | null): void {
    if (entries.length < 2) { this.root.hidden = true; this.list.replaceChildren(); return; }
    const ranked = rankTried(entries);
    const anyScores = ranked.some((e) => scoresOf(e.report) !== null);
    this.heading.textContent = `Chairs tried for ${bodyName}`;
    this.note.textContent = anyScores ? 'Best score first.' : 'Newest first. Pick one to see its fit again.';
    this.list.replaceChildren(...ranked.map((e) => {
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.type = 'button';
      b.className = 'compare-row';
      b.dataset.chair = e.chairKey;
      if (e.chairKey === current) b.setAttribute('aria-current', 'true');
      const name = document.createElement('span');
      name.className = 'compare-name';
      name.textContent = e.chairTitle;
      b.appendChild(name);
      const s = scoresOf(e.report);
      if (s) {
        const score = document.createElement('span');
        score.className = 'compare-score';
        score.textContent = `${Math.round(s.total)} · ${verdictLabel(s.verdict)}`;
        b.appendChild(score);
      }
      const summary = document.createElement('span');
      summary.className = 'compare-summary';
      summary.textContent = fitSummary(e.report);
      b.appendChild(summary);
      b.addEventListener('click', () => this.onPick(e.chairKey));
      li.appendChild(b);
      return li;
    }));
    this.root.hidden = false;
  }
}
