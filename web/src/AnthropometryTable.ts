// The body's seated anthropometry as the core measured it (the avatar report), in the chosen units.
import type { AvatarReport } from '../../wasm/js/chairfit.js';
import { formatLength, formatMass, type UnitSystem } from './units';
import { headerCell } from './dom';

/** The rows, in display order: the report's anthropometry key, a plain label and what it measures. */
export const ANTHROPOMETRY_ROWS: readonly { key: string; label: string; hint: string; kind: 'length' | 'mass' }[] = [
  { key: 'stature_m', label: 'Height', hint: 'standing, floor to the top of the head', kind: 'length' },
  { key: 'mass_kg', label: 'Weight', hint: '', kind: 'mass' },
  { key: 'sittingHeight_m', label: 'Sitting height', hint: 'seat to the top of the head', kind: 'length' },
  { key: 'poplitealHeight_m', label: 'Popliteal height', hint: 'floor to the back of the knee', kind: 'length' },
  { key: 'buttockPoplitealLength_m', label: 'Buttock to back of knee', hint: 'how deep a seat can be', kind: 'length' },
  { key: 'kneeHeight_m', label: 'Knee height', hint: 'floor to the top of the knee', kind: 'length' },
  { key: 'hipBreadthSitting_m', label: 'Hip breadth, seated', hint: 'how wide a seat must be', kind: 'length' },
  { key: 'shoulderBreadth_m', label: 'Shoulder breadth', hint: '', kind: 'length' },
  { key: 'sittingElbowHeight_m', label: 'Elbow rest height', hint: 'seat to the underside of the elbow', kind: 'length' },
  { key: 'thighThickness_m', label: 'Thigh thickness', hint: 'seat to the top of the thigh', kind: 'length' },
  { key: 'lumbarHeight_m', label: 'Lumbar height', hint: 'seat to the small of the back', kind: 'length' },
];

export class AnthropometryTable {
  private readonly caption: HTMLElement;
  private readonly table: HTMLTableElement;
  private readonly notes: HTMLUListElement;

  constructor(root: HTMLElement) {
    root.classList.add('anthropometry');
    // Collapsible: open on a desktop, closed at first on a phone (the chair comes below it there).
    const details = document.createElement('details');
    details.className = 'anthro-details';
    details.open = !window.matchMedia('(max-width: 900px)').matches;
    const h = document.createElement('summary');
    h.id = 'anthropometry-heading';
    h.className = 'subheading';
    h.textContent = 'Measured on this body';
    this.caption = document.createElement('p');
    this.caption.className = 'muted small';
    this.table = document.createElement('table');
    this.table.className = 'anthro-table';
    this.table.setAttribute('aria-labelledby', h.id);
    this.table.dataset.testid = 'anthropometry';
    this.notes = document.createElement('ul');
    this.notes.className = 'body-warnings';
    details.append(h, this.caption, this.table);
    root.append(details, this.notes);
    this.clear();
  }

  clear(): void {
    this.caption.textContent = 'The measurements appear once the body is made.';
    this.table.replaceChildren();
    this.notes.replaceChildren();
  }

  /**
   * Lists the report's measurements; `given` are the report keys the user typed in (marked as theirs).
   * Warnings of the core (e.g. an extrapolated body shape) are listed under the table.
   */
  show(report: AvatarReport, units: UnitSystem, given: ReadonlySet<string> = new Set()): void {
    const a = report.anthropometry;
    const from = report.source === 'parametric'
      ? 'Seated measurements of the body made from your numbers (ANSUR II definitions).'
      : `Seated measurements of your ${report.source === 'rigged' ? 'rigged avatar' : 'scan'} (ANSUR II definitions).`;
    this.caption.textContent = from;
    const tbody = document.createElement('tbody');
    for (const row of ANTHROPOMETRY_ROWS) {
      const raw = a[row.key];
      if (typeof raw !== 'number') continue;
      const tr = document.createElement('tr');
      tr.dataset.anthro = row.key;
      const th = headerCell('row');
      const label = document.createElement('span');
      label.className = 'param-label';
      label.textContent = row.label;
      th.appendChild(label);
      let hint = row.hint;
      if (row.key === 'mass_kg' && a.massFrom === 'volume') hint = 'estimated from the body’s volume';
      if (hint) {
        const span = document.createElement('span');
        span.className = 'param-hint';
        span.textContent = hint;
        th.appendChild(span);
      }
      const td = document.createElement('td');
      td.className = 'value';
      td.textContent = row.kind === 'mass' ? formatMass(raw, units) : formatLength(raw, units);
      if (given.has(row.key)) {
        const mark = document.createElement('span');
        mark.className = 'given';
        mark.textContent = 'yours';
        mark.title = 'You gave this measurement; the body was fitted to it.';
        td.append(' ', mark);
      }
      tr.append(th, td);
      tbody.appendChild(tr);
    }
    this.table.replaceChildren(tbody);
    this.notes.replaceChildren();
    for (const w of report.warnings) {
      const li = document.createElement('li');
      const t = String(w).trim();
      li.textContent = /[.!?]$/.test(t) ? t.charAt(0).toUpperCase() + t.slice(1) : `${t.charAt(0).toUpperCase()}${t.slice(1)}.`;
      this.notes.appendChild(li);
    }
  }
}
