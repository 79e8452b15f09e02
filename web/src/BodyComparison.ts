// "Compare my saved bodies": every saved body seated on the chair shown, one after the other in the
// worker (with progress and Cancel), then a small table, one row per body: the score, verdict and main
// issue when the fit is rated, otherwise what the fit found (feet on the floor, back supported, the knee
// angle); nothing is made up. A body's name opens its fit.
import { fitFacts, mainIssue, scoresOf, verdictLabel, type FitResultReport } from './fitReport';
import { PooledProgressText, type ProgressRow } from './ProgressRow';
import { buildToolSection } from './ToolSection';
import { el, headerCell } from './dom';

/** One saved body's fit on the chair, or why it failed. */
export interface BodyRow {
  bodyId: string;
  name: string;
  report: FitResultReport | null;
  /** a readable sentence when the fit failed */
  error: string | null;
}

export interface BodyComparisonHandlers {
  onCompare(): void;
  onCancel(): void;
  /** show this body's fit (select the body) */
  onShow(bodyId: string): void;
}

export class BodyComparison {
  readonly button: HTMLButtonElement;
  private readonly intro: HTMLElement;
  private readonly progress: ProgressRow;
  private readonly note: HTMLElement;
  private readonly result: HTMLElement;

  constructor(root: HTMLElement, private readonly handlers: BodyComparisonHandlers) {
    ({ intro: this.intro, button: this.button, progress: this.progress, note: this.note, result: this.result } = buildToolSection(root, {
      key: 'family', heading: 'Your saved bodies on this chair', buttonId: 'compare', buttonText: 'Compare my saved bodies', working: 'comparing your bodies',
      onRun: () => this.handlers.onCompare(), onCancel: () => this.handlers.onCancel(),
    }));
  }

  /** What the button would do: the chair's name and the number of saved bodies, or why it cannot run now. */
  setTarget(chair: string | null, bodies: number, blocked: string | null): void {
    const running = this.progress.running;
    this.button.disabled = running || blocked !== null || !chair;
    this.intro.textContent = blocked ?? (chair
      ? `Seats each of your ${bodies} saved ${bodies === 1 ? 'body' : 'bodies'} on ${chair}.`
      : 'Choose a chair first.');
  }

  /**
   * Shows the comparison running: `done` of `total` bodies seated, the bodies being seated now (one per
   * worker) and how many have started (null: as said before).
   */
  setProgress(done: number, total: number, running: readonly string[], started: number | null): void {
    this.note.textContent = '';
    this.button.disabled = true;
    this.progress.step(done, total, this.line.text(running, total, started));
  }
  private readonly line = new PooledProgressText('Seating');

  /** The table, one row per body; `cancelled` notes the bodies that did not run. */
  show(chair: string, rows: readonly BodyRow[], cancelled: boolean, selectedId: string | null): void {
    this.progress.stop(this.button);
    this.note.textContent = cancelled ? (rows.length ? `Cancelled: ${rows.length} ${rows.length === 1 ? 'body' : 'bodies'} seated before.` : 'Cancelled.') : '';
    if (rows.length === 0) { this.result.replaceChildren(); return; }
    const rated = rows.some((r) => r.report && scoresOf(r.report));
    const table = el('table', 'fit-table family-table');
    table.dataset.testid = 'family-table';
    table.appendChild(el('caption', 'table-caption', `${chair}: ${rows.length} ${rows.length === 1 ? 'body' : 'bodies'}`));
    const head = el('tr');
    const cols = rated ? ['Body', 'Score', 'Main issue'] : ['Body', 'Feet on the floor', 'Back supported', 'Knees'];
    for (const c of cols) {
      head.appendChild(headerCell('col', undefined, c));
    }
    const thead = el('thead');
    thead.appendChild(head);
    const tbody = el('tbody');
    for (const r of rows) {
      const tr = el('tr');
      tr.dataset.body = r.bodyId;
      const th = headerCell('row');
      const b = el('button', 'link-button', r.name);
      b.type = 'button';
      b.setAttribute('aria-label', `Show the fit of ${r.name}`);
      if (r.bodyId === selectedId) b.setAttribute('aria-current', 'true');
      b.disabled = r.report === null;
      b.addEventListener('click', () => this.handlers.onShow(r.bodyId));
      th.appendChild(b);
      tr.appendChild(th);
      if (!r.report) {
        const td = el('td', 'value none', r.error ?? 'The fit failed.');
        td.colSpan = cols.length - 1;
        tr.appendChild(td);
      } else if (rated) {
        const s = scoresOf(r.report);
        tr.append(el('td', 'value', s ? `${Math.round(s.total)} · ${verdictLabel(s.verdict)}` : 'not rated'),
          el('td', undefined, mainIssue(r.report) ?? (s ? 'None: every checklist item is good.' : '')));
      } else {
        const f = fitFacts(r.report);
        const yesNo = (ok: boolean, yes: string, no: string): HTMLElement => {
          const td = el('td', ok ? 'yes' : 'no');
          const mark = el('span', 'mark', ok ? '✓' : '✗');
          mark.setAttribute('aria-hidden', 'true');
          td.append(mark, ` ${ok ? yes : no}`);
          return td;
        };
        tr.append(yesNo(f.feet !== 'off', f.feet === 'footrest' ? 'on the footrest' : 'yes', 'no'), yesNo(f.backSupported, 'yes', 'no'),
          el('td', 'value', f.knees));
      }
      tbody.appendChild(tr);
    }
    table.append(thead, tbody);
    const foot = el('p', 'muted small', rated ? 'Score E out of 100; the main issue is the checklist item that scored lowest.'
      : 'The fits carry no scores yet: this is what each fit found. Knees: bent from straight, 90° is a right angle. Pick a name to see that fit.');
    const scroll = el('div', 'table-scroll');
    scroll.appendChild(table);
    this.result.replaceChildren(scroll, foot);
  }

  /** A message instead of the table (e.g. the body model did not load). */
  showMessage(text: string): void {
    this.progress.stop(this.button);
    this.note.textContent = text;
  }
}
