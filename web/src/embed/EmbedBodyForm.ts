// The compact body form (sex, height, weight) of a card without a body bar on the page, and of the
// <chair-fit-body> bar itself: it holds the page's one body (PageBody: localStorage under the app's key, so
// the app on the same site shows the same body), saves valid numbers as they are typed (every card of the
// page hears of it at once), and says what to fix beside the fields, in the card's language.
import { LIMITS, bodyFormOf, readBodyForm, type BodyForm, type BodyValues, type FieldKey, type Sex } from '../bodyProfile';
import { h } from '../dom';
import { feetInchesToMetres, kgToPounds, parseNumber, rangeIn, type UnitSystem } from '../units';
import type { Measures } from '../words/Measures';
import type { Words } from '../words/Words';
import { PageBody } from './PageBody';

export interface EmbedBodyFormEvents {
  /** Enter in a field: try the chair on */
  submit: () => void;
}

export class EmbedBodyForm {
  readonly fieldset: HTMLFieldSetElement = h('fieldset', { class: 'body-form', hidden: true });
  private units: UnitSystem = 'metric';
  private words!: Words;
  private measures!: Measures;
  private errors: Partial<Record<FieldKey, string>> = {};

  /** `root` is the element's shadow root (the fields are looked up by id there). */
  constructor(private readonly root: ShadowRoot, private readonly on: EmbedBodyFormEvents) {
    this.fieldset.setAttribute('part', 'form');
  }

  /** The page's body. */
  get body(): PageBody {
    return PageBody.shared();
  }

  /** Builds the form again with the page's body in `measures`' units; `unitsLink` offers the other units. */
  render(words: Words, measures: Measures, unitsLink: boolean): void {
    this.words = words;
    this.measures = measures;
    this.units = measures.units;
    this.errors = {};
    const values = bodyFormOf(this.body.values, this.units);
    const form = this.fieldset;
    form.replaceChildren();
    const row = h('div', { class: 'row' }, this.sexField(values.sex), this.heightField(values), this.weightField(values));
    const errors = h('div', { class: 'errors' });
    errors.setAttribute('aria-live', 'polite');
    form.append(h('legend', { textContent: words.yourBody }), row, errors);
    if (unitsLink) form.append(this.unitsLink());
  }

  /**
   * Shows the page's body as it is now (another form or tab changed it) without building the form again:
   * the field being typed in keeps what is typed; the units stay (a change of units renders the form).
   */
  refresh(): void {
    if (!this.words) return;
    const values = bodyFormOf(this.body.values, this.units);
    const active = this.root.activeElement;
    const set = (id: string, value: string): void => {
      const input = this.root.getElementById(id) as HTMLInputElement | null;
      if (input && input !== active && input.value !== value) input.value = value;
    };
    if ('cm' in values.height) set('height-cm', values.height.cm);
    else { set('height-ft', values.height.ft); set('height-in', values.height.in); }
    set('weight', values.weight);
    for (const radio of this.fieldset.querySelectorAll<HTMLInputElement>('input[name="sex"]')) radio.checked = radio.value === values.sex;
  }

  /** The units the form is in now. */
  get unitsShown(): UnitSystem {
    return this.units;
  }

  /** True while one of the form's fields has the focus (a change from elsewhere then waits). */
  get editing(): boolean {
    const active = this.root.activeElement;
    return active !== null && this.fieldset.contains(active);
  }

  /**
   * The body typed, checked (the errors shown beside the fields), with the stored body's measurements and
   * age (the form does not ask for them); null when a field needs fixing.
   */
  read(): BodyValues | null {
    const reading = this.check();
    this.showErrors(reading.errors);
    return reading.values;
  }

  /** Moves the focus to the first field marked invalid. */
  focusInvalid(): void {
    (this.fieldset.querySelector('[aria-invalid="true"]') as HTMLElement | null)?.focus();
  }

  /** Moves the focus to the first field. */
  focus(): void {
    (this.fieldset.querySelector('input:checked, input') as HTMLElement | null)?.focus();
  }

  private sexField(sex: Sex): HTMLElement {
    const field = h('div', { class: 'field' });
    const label = h('span', { class: 'label', id: 'sex-label', textContent: this.words.sex });
    const seg = h('div', { class: 'segmented' });
    seg.setAttribute('role', 'radiogroup');
    seg.setAttribute('aria-labelledby', 'sex-label');
    for (const [value, text] of [['female', this.words.female], ['male', this.words.male]] as [Sex, string][]) {
      const input = h('input', { type: 'radio', name: 'sex', value, checked: sex === value });
      input.addEventListener('change', () => this.changed());
      seg.append(h('label', {}, input, text));
    }
    field.append(label, seg);
    return field;
  }

  private heightField(values: BodyForm): HTMLElement {
    const field = h('div', { class: 'field' });
    const unit = (text: string): HTMLElement => h('span', { class: 'unit', textContent: text });
    const w = this.words;
    if ('cm' in values.height) {
      field.append(h('label', { class: 'label', htmlFor: 'height-cm', textContent: w.height }),
        h('div', { class: 'pair' }, this.numberInput('height-cm', values.height.cm, w.heightInCentimetres), unit('cm')));
    } else {
      const ft = this.numberInput('height-ft', values.height.ft, w.heightFeet, 'short');
      const inches = this.numberInput('height-in', values.height.in, w.heightInches, 'short');
      field.append(h('label', { class: 'label', htmlFor: 'height-ft', textContent: w.height }), h('div', { class: 'pair' }, ft, unit('ft'), inches, unit('in')));
    }
    return field;
  }

  private weightField(values: BodyForm): HTMLElement {
    const weight = this.numberInput('weight', values.weight, this.words.weightIn(this.units));
    return h('div', { class: 'field' }, h('label', { class: 'label', htmlFor: 'weight', textContent: this.words.weight }),
      h('div', { class: 'pair' }, weight, h('span', { class: 'unit', textContent: this.units === 'metric' ? 'kg' : 'lb' })));
  }

  private unitsLink(): HTMLElement {
    const other: UnitSystem = this.units === 'metric' ? 'imperial' : 'metric';
    const link = h('button', { type: 'button', class: 'link', textContent: other === 'imperial' ? this.words.useImperial : this.words.useMetric });
    link.setAttribute('part', 'button');
    link.addEventListener('click', () => {
      this.body.setUnits(other);
      (this.fieldset.querySelector('.link') as HTMLElement | null)?.focus();
    });
    return link;
  }

  private numberInput(id: string, value: string, label: string, size = ''): HTMLInputElement {
    const input = h('input', { id, value, inputMode: 'decimal', autocomplete: 'off', class: size });
    input.setAttribute('aria-label', label);
    input.setAttribute('part', 'input');
    input.addEventListener('input', () => this.changed(false));
    input.addEventListener('change', () => this.changed());
    input.addEventListener('keydown', (e) => { if (e.key === 'Enter') { e.preventDefault(); this.on.submit(); } });
    return input;
  }

  /** The fields' text as the app's BodyForm (the age from the stored body: the form does not ask for it). */
  private readFields(): BodyForm {
    const q = (id: string): string => (this.root.getElementById(id) as HTMLInputElement | null)?.value ?? '';
    const sex = (this.root.querySelector('input[name="sex"]:checked') as HTMLInputElement | null)?.value === 'male' ? 'male' : 'female';
    const height = this.units === 'metric' ? { cm: q('height-cm') } : { ft: q('height-ft'), in: q('height-in') };
    return { sex, height, weight: q('weight'), age: String(this.body.values.age_years), measurements: {} };
  }

  /** The app's reading of the fields (its ranges and parsing), its sentences in the card's language. */
  private check(): { values: BodyValues | null; errors: Partial<Record<FieldKey, string>> } {
    const form = this.readFields();
    const reading = readBodyForm(form, this.units);
    if (this.words.lang === 'en') return { values: reading.values && this.withMeasurements(reading.values), errors: reading.errors };
    const errors: Partial<Record<FieldKey, string>> = {};
    if (reading.errors.height) errors.height = this.heightProblem(form.height);
    if (reading.errors.weight) errors.weight = this.weightProblem(form);
    return { values: reading.values && this.withMeasurements(reading.values), errors };
  }

  private withMeasurements(values: BodyValues): BodyValues {
    return { ...values, measurements: { ...this.body.values.measurements } };
  }

  private heightProblem(height: BodyForm['height']): string {
    const w = this.words;
    const [lo, hi] = rangeIn(LIMITS.stature_m[0], LIMITS.stature_m[1], this.units, 'length');
    if ('cm' in height) {
      if (height.cm.trim() === '') return w.heightEmpty(this.units);
      if (!Number.isFinite(parseNumber(height.cm))) return w.heightNotNumber(this.units);
    } else {
      if (height.ft.trim() === '' && height.in.trim() === '') return w.heightEmpty(this.units);
      const ft = parseNumber(height.ft), inches = height.in.trim() === '' ? 0 : parseNumber(height.in);
      if (!Number.isInteger(ft) || !Number.isFinite(inches)) return w.heightNotNumber(this.units);
      if (inches < 0 || inches >= 12) return w.inchesRange;
    }
    return w.heightRange(this.measures.lengthLimit(lo), this.measures.lengthLimit(hi));
  }

  private weightProblem(form: BodyForm): string {
    const w = this.words;
    const text = form.weight;
    if (text.trim() === '') return w.weightEmpty(this.units);
    const x = parseNumber(text);
    if (!Number.isFinite(x)) return w.weightNotNumber(this.units);
    const [lo, hi] = rangeIn(LIMITS.mass_kg[0], LIMITS.mass_kg[1], this.units, 'mass');
    const kg = this.units === 'metric' ? x : x / kgToPounds(1);
    if (kg < lo - 1e-9 || kg > hi + 1e-9) return w.weightRange(this.measures.massLimit(lo), this.measures.massLimit(hi));
    // In range, yet refused: the height and weight together are outside the body model's BMI range.
    const h = form.height;
    const stature = 'cm' in h ? parseNumber(h.cm) / 100 : feetInchesToMetres(parseNumber(h.ft), h.in.trim() === '' ? 0 : parseNumber(h.in));
    const bmi = kg / (stature * stature);
    return w.bmiRange(this.measures.mass(kg), this.measures.length(stature), this.measures.number(bmi, 1, 1), LIMITS.bmi[0], LIMITS.bmi[1]);
  }

  /** Checks the form; valid numbers are saved at once. `showErrors` false while typing (only clears fixed ones). */
  private changed(showErrors = true): void {
    const reading = this.check();
    if (reading.values) this.body.update(reading.values);
    const errors = showErrors ? reading.errors : Object.fromEntries(Object.entries(this.errors).filter(([k]) => k in reading.errors));
    this.showErrors(errors);
  }

  private showErrors(errors: Partial<Record<FieldKey, string>>): void {
    this.errors = errors;
    const box = this.fieldset.querySelector('.errors');
    if (!box) return;
    box.replaceChildren(...Object.values(errors).map((m) => h('p', { class: 'field-error', textContent: m })));
    const mark = (ids: string[], bad: boolean): void => ids.forEach((id) => this.root.getElementById(id)?.setAttribute('aria-invalid', String(bad)));
    mark(['height-cm', 'height-ft', 'height-in'], !!errors.height);
    mark(['weight'], !!errors.weight);
  }
}
