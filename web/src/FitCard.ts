// The result of "Try it" in words: who sat on what, where the body rests (feet, back, forearms), the
// knee, hip, elbow and trunk angles, the contact areas in cm², what the fit took; and, when the report has
// them, the score card (E, its three terms, the verdict, the checklist with each item's sentence) and the
// pressure legend. Without them nothing stands in their place. Also the fit's error box (the result shown
// before stays below it) and the note that the result is for another body or chair than those chosen now.
import { PRESSURE_RAMP, pressureScaleTop } from './pressureColours';
import {
  checklistGrade,
  describeFit,
  pressureOf,
  scoresOf,
  verdictLabel,
  type FitPressure,
  type FitResultReport,
  type FitScores,
} from './fitReport';
import { el, headerCell } from './dom';
import type { UnitSystem } from './units';

/** A contact area for the card: "312 cm²" or "48.4 in²" (1 in² = 6.4516 cm²). */
function areaText(cm2: number, units: UnitSystem): string {
  return units === 'imperial' ? `${(cm2 / 6.4516).toFixed(1)} in²` : `${Math.round(cm2)} cm²`;
}

/** A fit as the card shows it. */
export interface FitView {
  report: FitResultReport;
  bodyName: string;
  chairTitle: string;
  /** from the click on Try it to the seated body drawn, ms (null for a result shown again) */
  roundTrip_ms: number | null;
  /** the form's units for the card's own lengths and areas (the core's sentences come in the units of the request); default metric */
  units?: UnitSystem;
}

/** A button the error box offers ("Use the body from my numbers", "Try it again"). */
export interface FitAction {
  label: string;
  run: () => void;
}

/** The pressure legend's colours, low to high (a perceptually even blue-to-yellow ramp, cividis-like). */
export const PRESSURE_COLOURS = PRESSURE_RAMP;

export class FitCard {
  private readonly root: HTMLElement;
  private readonly errorBox: HTMLElement;
  private readonly staleBox: HTMLElement;
  private readonly staleText: HTMLElement;
  private readonly result: HTMLElement;
  readonly comparisonHost: HTMLElement;
  private hasResult = false;

  constructor(root: HTMLElement, onTryAgain: () => void) {
    this.root = root;
    root.classList.add('fit-card');
    root.hidden = true;
    const heading = el('h2', 'section-heading', 'Your fit');
    heading.id = 'fit-heading';
    root.setAttribute('aria-labelledby', heading.id);
    this.errorBox = el('div', 'error-box');
    this.errorBox.setAttribute('role', 'alert');
    this.errorBox.dataset.testid = 'fit-error';
    this.errorBox.hidden = true;
    this.staleBox = el('div', 'stale-note');
    this.staleBox.dataset.testid = 'fit-stale';
    this.staleBox.hidden = true;
    this.staleText = el('p');
    const again = el('button', 'button small-button primary', 'Try it again');
    again.type = 'button';
    again.id = 'fit-again';
    again.addEventListener('click', onTryAgain);
    this.staleBox.append(this.staleText, again);
    this.result = el('div', 'fit-result');
    this.result.dataset.testid = 'fit-result';
    this.result.setAttribute('aria-live', 'polite');
    this.comparisonHost = el('section', 'fit-compare');
    this.comparisonHost.hidden = true;
    root.append(heading, this.errorBox, this.staleBox, this.result, this.comparisonHost);
  }

  /** Shows a fit (replacing the one before) and clears the error and the stale note. */
  show(view: FitView): void {
    this.clearError();
    this.setStale(null);
    const { report } = view;
    const units = view.units ?? 'metric';
    const d = describeFit(report, units);
    const frag = document.createDocumentFragment();
    const seats = report.chair?.seats?.length ?? 1;
    const title = el('p', 'fit-title');
    title.dataset.testid = 'fit-title';
    title.append(el('strong', undefined, view.bodyName), ' on ', el('strong', undefined, view.chairTitle));
    if (seats > 1) title.append(` (seat ${d.seat + 1} of ${seats})`);
    frag.appendChild(title);

    const scores = scoresOf(report);
    if (scores) frag.appendChild(this.scoreCard(scores));

    const how = el('section', 'fit-section');
    how.appendChild(el('h3', undefined, 'How you sit'));
    const list = el('ul', 'support-list');
    list.dataset.testid = 'fit-support';
    for (const s of d.support) {
      const li = el('li', s.ok ? 'yes' : 'no');
      li.dataset.support = s.key;
      const mark = el('span', 'mark', s.ok ? '✓' : '✗');
      mark.setAttribute('aria-hidden', 'true');
      li.append(mark, el('span', undefined, s.text));
      list.appendChild(li);
    }
    how.appendChild(list);
    const angles = el('table', 'fit-table');
    angles.dataset.testid = 'fit-angles';
    angles.appendChild(el('caption', 'visually-hidden', 'Joint angles'));
    for (const a of d.angles) {
      const tr = el('tr');
      tr.dataset.angle = a.key;
      const th = headerCell('row');
      th.append(el('span', 'param-label', a.label), el('span', 'param-hint', a.hint));
      tr.append(th, el('td', 'value', a.value));
      angles.appendChild(tr);
    }
    how.appendChild(angles);
    frag.appendChild(how);

    const contact = el('section', 'fit-section');
    contact.appendChild(el('h3', undefined, 'Contact areas'));
    const ct = el('table', 'fit-table');
    ct.dataset.testid = 'fit-contacts';
    ct.appendChild(el('caption', 'visually-hidden', `Contact areas in square ${units === 'imperial' ? 'inches' : 'centimetres'}`));
    for (const c of d.contacts) {
      const tr = el('tr');
      tr.dataset.contact = c.key;
      tr.append(headerCell('row', undefined, c.label), el('td', c.cm2 > 0 ? 'value' : 'value none', c.cm2 > 0 ? areaText(c.cm2, units) : 'none'));
      ct.appendChild(tr);
    }
    contact.appendChild(ct);
    frag.appendChild(contact);

    const pressure = pressureOf(report);
    if (pressure) frag.appendChild(this.pressureLegend(pressure));

    if (d.notes.length > 0) {
      const notes = el('ul', 'fit-notes');
      for (const n of d.notes) notes.appendChild(el('li', undefined, n));
      frag.appendChild(notes);
    }
    const parts: string[] = [];
    if (d.coreMs !== null) parts.push(`Fitted on this device in ${seconds(d.coreMs)}`);
    if (view.roundTrip_ms !== null) parts.push(`${seconds(view.roundTrip_ms)} from Try it to the picture`);
    if (parts.length > 0) {
      const t = el('p', 'muted small', `${parts.join('; ')}.`);
      t.dataset.testid = 'fit-time';
      frag.appendChild(t);
    }
    this.result.replaceChildren(frag);
    this.hasResult = true;
    this.root.hidden = false;
  }

  /** Marks the result as made for another body or chair (`why`, a sentence), or clears the mark (null). */
  setStale(why: string | null): void {
    this.staleBox.hidden = why === null || !this.hasResult;
    this.staleText.textContent = why ?? '';
    this.result.classList.toggle('stale', why !== null);
  }

  /** Shows why a fit failed and what to do; the result shown before stays below. */
  showError(title: string, detail: string, actions: FitAction[] = []): void {
    this.errorBox.replaceChildren();
    const head = el('p', 'error-title', title);
    const msg = el('p', 'error-detail', detail);
    const row = el('div', 'error-actions');
    for (const a of actions) {
      const b = el('button', 'button small-button', a.label);
      b.type = 'button';
      b.addEventListener('click', () => { this.clearError(); a.run(); });
      row.appendChild(b);
    }
    const close = el('button', 'error-close', 'Dismiss');
    close.type = 'button';
    close.addEventListener('click', () => this.clearError());
    row.appendChild(close);
    const kept = this.hasResult ? el('p', 'small', 'The result below is from the fit before.') : null;
    this.errorBox.append(head, msg, ...(kept ? [kept] : []), row);
    this.errorBox.hidden = false;
    this.root.hidden = false;
    this.reveal(this.errorBox);
  }

  clearError(): void {
    this.errorBox.hidden = true;
    this.errorBox.replaceChildren();
    this.root.hidden = !this.hasResult;
  }

  /** Scrolls the card into sight (a narrow screen has it below the 3D view). */
  reveal(target: HTMLElement = this.root): void {
    const r = target.getBoundingClientRect();
    if (r.top < 0 || r.top > window.innerHeight - 40) target.scrollIntoView({ block: 'nearest' });
  }

  private scoreCard(s: FitScores): HTMLElement {
    const card = el('section', 'score-card');
    card.dataset.testid = 'score-card';
    card.setAttribute('aria-label', 'Ergonomic score');
    const top = el('div', 'score-top');
    const total = el('p', 'score-total');
    total.append(el('span', 'score-number', String(Math.round(s.total))), el('span', 'score-of', ' / 100'));
    const verdict = el('p', `verdict verdict-${s.verdict.toLowerCase()}`, verdictLabel(s.verdict));
    verdict.dataset.testid = 'verdict';
    const label = el('p', 'score-label', 'Overall score E');
    top.append(label, total, verdict);
    card.appendChild(top);
    for (const limit of s.limits) {
      const why = el('p', 'verdict-limit', limit.message);
      why.dataset.limit = limit.id;
      card.appendChild(why);
    }
    const terms = el('dl', 'score-terms');
    const rows: [string, number, string][] = [
      ['Position', s.position, 'the checklist below'], ['Pressure', s.pressure, 'how low the seat\'s peak pressure is'],
      ['Support', s.support, 'how much of your back, buttocks and thighs the chair touches'],
    ];
    for (const [name, v, hint] of rows) {
      const dt = el('dt');
      dt.append(el('span', 'param-label', name), el('span', 'param-hint', hint));
      const dd = el('dd');
      const bar = el('span', 'term-bar');
      bar.setAttribute('aria-hidden', 'true');
      const fill = el('span', 'term-fill');
      fill.style.width = `${Math.max(0, Math.min(100, v))}%`;
      bar.appendChild(fill);
      dd.append(bar, el('span', 'term-value', String(Math.round(v))));
      dd.dataset.term = name.toLowerCase();
      terms.append(dt, dd);
    }
    card.appendChild(terms);
    if (s.checklist.length > 0) {
      card.appendChild(el('h3', undefined, 'Checklist'));
      const ul = el('ul', 'checklist');
      ul.dataset.testid = 'checklist';
      for (const item of s.checklist) {
        const grade = checklistGrade(item.score);
        const li = el('li', grade);
        li.dataset.item = item.id;
        const badge = el('span', `grade grade-${grade}`, grade === 'good' ? 'Good' : grade === 'fair' ? 'Fair' : 'Poor');
        const text = el('span', 'check-text');
        text.appendChild(el('span', undefined, item.message));
        if (item.target) text.appendChild(el('span', 'param-hint', `Target: ${item.target}`));
        li.append(badge, text);
        ul.appendChild(li);
      }
      card.appendChild(ul);
    }
    return card;
  }

  private pressureLegend(p: FitPressure): HTMLElement {
    const section = el('section', 'fit-section pressure-legend');
    section.dataset.testid = 'pressure-legend';
    section.appendChild(el('h3', undefined, 'Pressure on the seat'));
    const ramp = el('div', 'pressure-ramp');
    ramp.style.background = `linear-gradient(to right, ${PRESSURE_COLOURS.join(', ')})`;
    ramp.setAttribute('role', 'img');
    ramp.setAttribute('aria-label', `Colour scale from 0 kPa (dark blue) to ${p.seatPeak_kPa.toFixed(1)} kPa (yellow)`);
    const ticks = el('div', 'pressure-ticks');
    ticks.setAttribute('aria-hidden', 'true');
    const top = pressureScaleTop(p);
    for (const f of [0, 0.5, 1]) ticks.appendChild(el('span', undefined, `${(top * f).toFixed(1)} kPa`));
    const facts: string[] = [`peak ${p.seatPeak_kPa.toFixed(1)} kPa`];
    if (typeof p.seatMean_kPa === 'number' && Number.isFinite(p.seatMean_kPa)) facts.push(`mean ${p.seatMean_kPa.toFixed(1)} kPa`);
    if (typeof p.seatContact_m2 === 'number' && Number.isFinite(p.seatContact_m2)) facts.push(`over ${Math.round(p.seatContact_m2 * 1e4)} cm²`);
    section.append(ramp, ticks, el('p', 'small', `On the seat: ${facts.join(', ')}.`));
    return section;
  }
}

function seconds(ms: number): string {
  return ms < 1000 ? `${Math.round(ms)} ms` : `${(ms / 1000).toFixed(1)} s`;
}
