// Designer mode: a demo chair's generator design as sliders (seat height, depth, width, tilt, seat-to-back
// angle, backrest top, lumbar height, armrest height; cm and degrees) and the seat material, each change
// reported so the page makes the chair again and seats the body on it; and "Suggest", the design search
// (paper Sec 6.3) for the current body or all saved bodies, whose change can be applied to the sliders.
import type { ChairDesign } from '../../wasm/js/chairfit.js';
import { MISSING_TEXT, formatDesignValue, materialOptions, slidersFor, type DesignKey, type SuggestionSummary } from './design';
import { SUGGEST_EVALUATIONS } from './constants';
import { ProgressRow } from './ProgressRow';
import { el } from './dom';

export interface DesignerHandlers {
  /** start again from this catalogue kind's design */
  onKind(kind: string): void;
  /** a slider moved or the material changed; `immediate` for a change that should not wait for the debounce */
  onChange(design: ChairDesign, immediate: boolean): void;
  onSuggest(forAll: boolean): void;
  onCancelSuggest(): void;
}

export class DesignerPanel {
  private readonly kindSelect = el('select', 'select');
  private readonly sliderHost = el('div', 'designer-sliders');
  private readonly materialWrap = el('div', 'designer-field');
  private readonly materialSelect = el('select', 'select');
  private readonly missing = el('p', 'muted small');
  private readonly status = el('p', 'designer-status');
  private readonly errorBox = el('div', 'error-box');
  private readonly suggestButton = el('button', 'button primary', 'Suggest');
  private readonly suggestIntro = el('p', 'muted small');
  private readonly forAll = el('input');
  private readonly forAllLabel = el('label', undefined, 'For all my saved bodies');
  private readonly suggestProgress: ProgressRow;
  private readonly suggestNote = el('p', 'fit-note');
  private readonly suggestion = el('div', 'suggestion');
  private readonly inputs = new Map<DesignKey, { input: HTMLInputElement; value: HTMLElement }>();
  private current: ChairDesign | null = null;
  private target: [string | null, number, string | null] = [null, 0, null];

  constructor(root: HTMLElement, private readonly handlers: DesignerHandlers) {
    root.classList.add('designer');
    const heading = el('h2', 'section-heading', 'Design a chair');
    heading.id = 'designer-heading';
    const intro = el('p', 'muted small', 'Move a slider: when you stop, the chair is made again and your body seated on it.');
    this.sliderHost.setAttribute('role', 'group');
    this.sliderHost.setAttribute('aria-label', 'Chair parameters');
    this.status.setAttribute('role', 'status');
    this.status.setAttribute('aria-live', 'polite');
    this.status.dataset.testid = 'designer-status';
    this.errorBox.setAttribute('role', 'alert');
    this.errorBox.dataset.testid = 'designer-error';
    this.errorBox.hidden = true;
    this.suggestProgress = new ProgressRow('suggest', 'the design search', () => this.handlers.onCancelSuggest());
    root.append(heading, intro, this.buildKindRow(), this.sliderHost, this.buildMaterialRow(), this.missing, this.status, this.errorBox,
      this.buildSuggestSection());
  }

  /** "Start from": the kind of chair whose design the sliders show. */
  private buildKindRow(): HTMLElement {
    const row = el('div', 'designer-field');
    const label = el('label', 'field-label', 'Start from');
    label.htmlFor = 'design-kind';
    this.kindSelect.id = 'design-kind';
    this.kindSelect.addEventListener('change', () => this.handlers.onKind(this.kindSelect.value));
    row.append(label, this.kindSelect);
    return row;
  }

  /** The seat material, for the kinds that have one. */
  private buildMaterialRow(): HTMLElement {
    const label = el('label', 'field-label', 'Seat material');
    label.htmlFor = 'design-material';
    this.materialSelect.id = 'design-material';
    this.materialSelect.addEventListener('change', () => {
      if (!this.current) return;
      this.current = { ...this.current, material: this.materialSelect.value };
      this.handlers.onChange(this.design!, true);
    });
    this.materialWrap.append(label, this.materialSelect);
    this.materialWrap.hidden = true;
    return this.materialWrap;
  }

  /** "Suggest a better design": the button, "for all my saved bodies", the progress and the suggestion. */
  private buildSuggestSection(): HTMLElement {
    const section = el('section', 'designer-suggest');
    const heading = el('h3', 'tool-subheading', 'Suggest a better design');
    heading.id = 'suggest-heading';
    section.setAttribute('aria-labelledby', heading.id);
    this.suggestIntro.id = 'suggest-intro';
    const forAllRow = el('div', 'check-row');
    this.forAll.type = 'checkbox';
    this.forAll.id = 'suggest-all';
    this.forAllLabel.htmlFor = this.forAll.id;
    this.forAll.addEventListener('change', () => this.setSuggestTarget(...this.target));
    forAllRow.append(this.forAll, this.forAllLabel);
    this.suggestButton.type = 'button';
    this.suggestButton.id = 'design-suggest';
    this.suggestButton.setAttribute('aria-describedby', this.suggestIntro.id);
    this.suggestButton.addEventListener('click', () => this.handlers.onSuggest(this.forAll.checked));
    this.suggestNote.setAttribute('role', 'status');
    this.suggestNote.dataset.testid = 'suggest-note';
    this.suggestion.dataset.testid = 'suggestion';
    this.suggestion.hidden = true;
    const suggestRow = el('div', 'suggest-row');
    suggestRow.append(this.suggestButton, forAllRow);
    section.append(heading, this.suggestIntro, suggestRow, this.suggestProgress.root, this.suggestNote, this.suggestion);
    return section;
  }

  /** The design the sliders show (every generator field), or null before the first. */
  get design(): ChairDesign | null {
    return this.current ? { ...this.current } : null;
  }

  get kind(): string {
    return this.kindSelect.value;
  }

  /** The kinds to start from ([kind, name]); `selected` is chosen. */
  setKinds(kinds: readonly [string, string][], selected: string): void {
    this.kindSelect.replaceChildren(...kinds.map(([kind, name]) => {
      const o = el('option', undefined, name);
      o.value = kind;
      return o;
    }));
    this.kindSelect.value = selected;
  }

  selectKind(kind: string): void {
    this.kindSelect.value = kind;
  }

  /** Shows a design: one slider per parameter the kind has, the material, and the parts it lacks. */
  setDesign(design: ChairDesign): void {
    const keepFocus = document.activeElement instanceof HTMLInputElement && this.sliderHost.contains(document.activeElement)
      ? document.activeElement.id : null;
    this.current = { ...design };
    const { sliders, missing } = slidersFor(design);
    this.inputs.clear();
    this.sliderHost.replaceChildren(...sliders.map((s) => {
      const wrap = el('div', 'designer-slider');
      wrap.dataset.design = s.key;
      const id = `design-${s.key}`;
      const top = el('div', 'slider-top');
      const label = el('label', 'param-label', s.label);
      label.htmlFor = id;
      const value = el('output', 'slider-value', formatDesignValue(s.key, s.value));
      value.setAttribute('for', id);
      value.setAttribute('aria-hidden', 'true');
      top.append(label, value);
      const input = el('input', 'slider');
      input.type = 'range';
      input.id = id;
      input.min = String(s.min);
      input.max = String(s.max);
      input.step = String(s.step);
      input.value = String(s.value);
      input.setAttribute('aria-valuetext', formatDesignValue(s.key, s.value));
      const hint = el('span', 'param-hint', s.hint);
      hint.id = `${id}-hint`;
      input.setAttribute('aria-describedby', hint.id);
      input.addEventListener('input', () => {
        const v = Number(input.value);
        const text = formatDesignValue(s.key, v);
        value.textContent = text;
        input.setAttribute('aria-valuetext', text);
        if (!this.current) return;
        this.current = { ...this.current, [s.key]: v };
        this.handlers.onChange(this.design!, false);
      });
      this.inputs.set(s.key, { input, value });
      wrap.append(top, input, hint);
      return wrap;
    }));
    const materials = materialOptions(design);
    this.materialWrap.hidden = materials.length === 0;
    this.materialSelect.replaceChildren(...materials.map((m) => {
      const o = el('option', undefined, m.label);
      o.value = m.value;
      return o;
    }));
    if (typeof design.material === 'string') this.materialSelect.value = design.material;
    this.missing.textContent = missing.length ? `This design has ${missing.map((m) => MISSING_TEXT[m]).join(' and ')}.` : '';
    if (keepFocus) document.getElementById(keepFocus)?.focus();
  }

  /** A line under the sliders: what the page is doing with the design ("Seating Me on it…", "Seated in 1.9 s."). */
  setStatus(text: string, busy = false): void {
    this.status.textContent = text;
    this.status.classList.toggle('busy', busy);
  }

  showError(title: string, detail: string): void {
    this.errorBox.replaceChildren(el('p', 'error-title', title), el('p', 'error-detail', detail));
    this.errorBox.hidden = false;
  }

  clearError(): void {
    this.errorBox.hidden = true;
    this.errorBox.replaceChildren();
  }

  /** Who Suggest is for: the selected body's name, the number of saved bodies, or why it cannot run now. */
  setSuggestTarget(body: string | null, saved: number, blocked: string | null): void {
    this.target = [body, saved, blocked];
    const running = this.suggestProgress.running;
    this.suggestButton.disabled = running || blocked !== null || !body || !this.current;
    this.forAll.disabled = running || saved < 2;
    if (saved < 2) this.forAll.checked = false;
    this.forAllLabel.textContent = `For all my saved bodies (${saved})`;
    this.suggestIntro.textContent = blocked ?? (body
      ? `Searches the sliders for a better score for ${this.forAll.checked && saved > 1 ? `your ${saved} saved bodies` : body}: ${SUGGEST_EVALUATIONS} designs, each made and fitted (several seconds for each body).`
      : 'Waiting for your body…');
  }

  /** Suggest is running: an indeterminate bar with the seconds counted. */
  setSuggesting(text: string): void {
    this.suggestNote.textContent = '';
    this.suggestion.hidden = true;
    this.suggestButton.disabled = true;
    this.forAll.disabled = true;
    this.suggestProgress.wait(text);
  }

  /** The search's answer: the scores before and after, the changes, and Apply. */
  showSuggestion(summary: SuggestionSummary, forWhom: string, seconds: number, apply: () => void): void {
    this.suggestProgress.stop(this.suggestButton);
    this.setSuggestTarget(...this.target);
    const fmt = (x: number | null): string => (x === null ? '–' : x.toFixed(1));
    const head = el('p', 'suggestion-score');
    head.dataset.testid = 'suggestion-score';
    head.append(`For ${forWhom}: score `, el('strong', undefined, fmt(summary.before)), ' → ', el('strong', undefined, fmt(summary.after)), ' out of 100');
    const facts = el('p', 'muted small', `Score: E without its pressure term (position and support). ${summary.evaluations} designs tried in ${seconds.toFixed(1)} s.`);
    const parts: HTMLElement[] = [head];
    const same = summary.before !== null && summary.after !== null && Math.abs(summary.after - summary.before) < 0.05;
    if (same && !summary.unchanged) {
      const measure = summary.objectiveBefore !== null && summary.objectiveAfter !== null
        ? ` (the search’s measure, the score less 1 point per 2 cm or 5° outside a target range: ${fmt(summary.objectiveBefore)} → ${fmt(summary.objectiveAfter)})` : '';
      parts.push(el('p', 'small', `The score stays the same: the change brings the chair’s measurements nearer their target ranges${measure}.`));
    }
    if (summary.perBody.length > 1) {
      parts.push(el('p', 'small', `Per body: ${summary.perBody.map(([a, b]) => `${a.toFixed(0)} → ${b.toFixed(0)}`).join(', ')}.`));
    }
    if (summary.unchanged) {
      parts.push(el('p', undefined, 'No change found that scores better: this design is already the best the search reached.'), facts);
    } else {
      const list = el('ul', 'suggestion-changes');
      list.dataset.testid = 'suggestion-changes';
      for (const c of summary.changes) list.appendChild(el('li', undefined, c.text));
      const applyButton = el('button', 'button small-button primary', 'Apply to the sliders');
      applyButton.type = 'button';
      applyButton.id = 'suggest-apply';
      applyButton.addEventListener('click', () => {
        apply();
        applyButton.disabled = true;
        applyButton.textContent = 'Applied';
        this.inputs.values().next().value?.input.focus();
      });
      parts.push(el('p', 'small', 'Suggested changes:'), list, facts, applyButton);
    }
    this.suggestion.replaceChildren(...parts);
    this.suggestion.hidden = false;
    this.suggestion.scrollIntoView({ block: 'nearest' });
  }

  /** Removes a suggestion shown (it was for another design). */
  clearSuggestion(): void {
    this.suggestion.hidden = true;
    this.suggestion.replaceChildren();
    this.suggestNote.textContent = '';
  }

  /** Suggest ended without an answer (cancelled or failed): `text` says so. */
  suggestStopped(text: string): void {
    this.suggestProgress.stop(this.suggestButton);
    this.setSuggestTarget(...this.target);
    this.suggestNote.textContent = text;
  }

  /** The slider of a parameter, for tests and focus. */
  slider(key: DesignKey): HTMLInputElement | null {
    return this.inputs.get(key)?.input ?? null;
  }
}
