// The measured design parameters of each seat, in cm and degrees with plain labels, plus where the part
// labels came from, the number of seats and any warnings; and one error box for a file that failed.
import type { ChairReport, DesignParameters } from '../../wasm/js/chairfit.js';
import { LABEL_SOURCES, PARAMETER_ROWS, formatCm, formatDeg } from './constants';
import { el, headerCell } from './dom';

export class ParameterPanel {
  private readonly status: HTMLElement;
  private readonly errorBox: HTMLElement;
  private readonly body: HTMLElement;

  constructor(root: HTMLElement) {
    root.classList.add('parameter-panel');
    this.status = el('p', 'status');
    this.status.setAttribute('role', 'status');
    this.status.setAttribute('aria-live', 'polite');
    this.errorBox = el('div', 'error-box');
    this.errorBox.setAttribute('role', 'alert');
    this.errorBox.hidden = true;
    this.body = el('div', 'panel-body');
    this.body.dataset.testid = 'parameters';
    root.append(this.status, this.errorBox, this.body);
  }

  /** A short line such as "Analysing office.glb…"; empty to hide. */
  setStatus(text: string): void {
    this.status.textContent = text;
    this.status.hidden = text === '';
  }

  /** Shows an error above the parameters; the parameters of the previous chair stay. */
  showError(title: string, detail: string): void {
    this.errorBox.replaceChildren();
    const head = el('p', 'error-title', title);
    const msg = el('p', 'error-detail', detail);
    const close = el('button', 'error-close', 'Dismiss');
    close.type = 'button';
    close.addEventListener('click', () => this.clearError());
    this.errorBox.append(head, msg, close);
    this.errorBox.hidden = false;
    // On a narrow screen the panel is below the 3D view: bring the message into sight.
    const r = this.errorBox.getBoundingClientRect();
    if (r.top < 0 || r.bottom > window.innerHeight) this.errorBox.scrollIntoView({ block: 'nearest' });
  }

  clearError(): void {
    this.errorBox.hidden = true;
    this.errorBox.replaceChildren();
  }

  /** Lists a chair's report; `title` is the catalogue name or the file name. */
  showReport(report: ChairReport, title: string, elapsedMs?: number): void {
    const frag = document.createDocumentFragment();
    const h = el('h2', 'chair-title', title);
    h.dataset.testid = 'chair-title';
    frag.appendChild(h);

    const summary = el('dl', 'summary');
    const n = report.seats.length;
    const add = (term: string, value: string, key?: string): void => {
      const dt = el('dt', undefined, term);
      const dd = el('dd', undefined, value);
      if (key) dd.dataset.summary = key;
      summary.append(dt, dd);
    };
    add('Seats', n === 0 ? 'none found' : String(n), 'seats');
    add('Parts recognised from', LABEL_SOURCES[report.labelsFrom] ?? String(report.labelsFrom), 'labelsFrom');
    const fmt = (x: number): string => x.toLocaleString('en-GB');
    const partList = (['seat', 'back', 'arm', 'other'] as const)
      .map((k) => `${k} ${fmt(Number(report.parts?.[k] ?? 0))}`).join(', ');
    add('Triangles by part', partList, 'parts');
    frag.appendChild(summary);

    if (n > 0) {
      const section = el('section', 'seats');
      const caption = n > 1 ? `Measurements of the ${n} seats` : 'Measurements';
      section.appendChild(el('h3', undefined, caption));
      const scroll = el('div', 'table-scroll');
      scroll.appendChild(this.parameterTable(report.seats.map((seat) => seat.designParameters), caption));
      section.appendChild(scroll);
      frag.appendChild(section);
    }

    const warnings = el('section', 'warnings');
    warnings.appendChild(el('h3', undefined, 'Warnings'));
    if (report.warnings.length === 0) {
      warnings.appendChild(el('p', 'muted', 'None.'));
    } else {
      const ul = el('ul');
      for (const w of report.warnings) {
        const text = (w.message || w.code).trim();
        const sentence = text.charAt(0).toUpperCase() + text.slice(1);
        const li = el('li', undefined, /[.!?]$/.test(sentence) ? sentence : `${sentence}.`);
        li.dataset.code = w.code;
        ul.appendChild(li);
      }
      warnings.appendChild(ul);
    }
    frag.appendChild(warnings);

    // The core's own timings (load, segment, measure); the worker's round trip only when there are none.
    const t = report.timings_ms ?? {};
    const coreMs = typeof t.total === 'number' ? t.total : Object.values(t).reduce((a, b) => a + (Number(b) || 0), 0);
    const total = coreMs > 0 ? coreMs : (elapsedMs ?? 0);
    if (total > 0) frag.appendChild(el('p', 'muted small', `Analysed on this device in ${total < 1 ? 'under 1' : Math.round(total)} ms.`));

    this.body.replaceChildren(frag);
  }

  /** One row per parameter, one value column per seat (with a "Seat N" header when there are several). */
  private parameterTable(seats: DesignParameters[], caption: string): HTMLTableElement {
    const table = el('table', seats.length > 2 ? 'params multi many' : seats.length > 1 ? 'params multi' : 'params');
    table.appendChild(el('caption', 'visually-hidden', caption));
    if (seats.length > 1) {
      const head = el('thead');
      const tr = el('tr');
      const corner = headerCell('col', undefined, '');
      corner.appendChild(el('span', 'visually-hidden', 'Parameter'));
      tr.appendChild(corner);
      seats.forEach((_, i) => {
        tr.appendChild(headerCell('col', 'seat-col', `Seat ${i + 1}`));
      });
      head.appendChild(tr);
      table.appendChild(head);
    }
    const tbody = el('tbody');
    for (const row of PARAMETER_ROWS) {
      const tr = el('tr');
      tr.dataset.param = row.key;
      const th = headerCell('row');
      th.title = `${row.label}: ${row.hint}`;
      th.append(el('span', 'param-label', row.label), el('span', 'param-hint', row.hint));
      tr.appendChild(th);
      seats.forEach((p, i) => {
        const raw = p?.[row.key];
        const value = row.unit === 'cm' ? formatCm(raw) : formatDeg(raw);
        const td = el('td', value === 'none' ? 'value none' : 'value', value);
        td.dataset.seat = String(i);
        tr.appendChild(td);
      });
      tbody.appendChild(tr);
    }
    table.appendChild(tbody);
    return table;
  }
}
