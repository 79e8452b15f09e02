// The element's compact body form (sex, height, weight), shown when the page gives no `body` attribute: it
// holds the shopper's stored body (BodyStore: localStorage under the app's key, so the app on the same
// site shows the same body), saves valid numbers as they are typed, and says what to fix beside the fields.
import { BodyStore } from '../BodyStore';
import { bodyFormOf, readBodyForm, type BodyForm, type BodyValues, type FieldKey, type Sex } from '../bodyProfile';
import { h } from '../dom';
import { localUnits, type UnitSystem } from '../units';

export interface EmbedBodyFormEvents {
  /** Enter in a field: try the chair on */
  submit: () => void;
  /** the shopper switched units with the form's link (saved in the store) */
  unitsChanged: () => void;
}

export class EmbedBodyForm {
  readonly fieldset: HTMLFieldSetElement = h('fieldset', { class: 'body-form', hidden: true });
  private storeInstance: BodyStore | null = null;
  private units: UnitSystem = 'metric';
  private errors: Partial<Record<FieldKey, string>> = {};

  /** `root` is the element's shadow root (the fields are looked up by id there). */
  constructor(private readonly root: ShadowRoot, private readonly on: EmbedBodyFormEvents) {}

  /** The shopper's stored bodies, read on first use. */
  get store(): BodyStore {
    this.storeInstance ??= new BodyStore(undefined, localUnits());
    return this.storeInstance;
  }

  /** Builds the form again with the stored body in `units`; `unitsLink` offers the other units (no units attribute). */
  render(units: UnitSystem, unitsLink: boolean): void {
    this.units = units;
    this.errors = {};
    const values = bodyFormOf(this.store.selected, units);
    const form = this.fieldset;
    form.replaceChildren();
    const row = h('div', { class: 'row' }, this.sexField(values.sex), this.heightField(values), this.weightField(values, units));
    const errors = h('div', { class: 'errors' });
    errors.setAttribute('aria-live', 'polite');
    form.append(h('legend', { textContent: 'Your body' }), row, errors);
    if (unitsLink) form.append(this.unitsLink(units));
  }

  /**
   * The body typed, checked (the errors shown beside the fields), with the stored body's measurements and
   * age (the form does not ask for them); null when a field needs fixing.
   */
  read(): BodyValues | null {
    const reading = readBodyForm(this.readFields(), this.units);
    this.showErrors(reading.errors);
    if (!reading.values) return null;
    return { ...reading.values, measurements: { ...this.store.selected.measurements } };
  }

  /** Moves the focus to the first field marked invalid. */
  focusInvalid(): void {
    (this.fieldset.querySelector('[aria-invalid="true"]') as HTMLElement | null)?.focus();
  }

  private sexField(sex: Sex): HTMLElement {
    const field = h('div', { class: 'field' });
    const label = h('span', { class: 'label', id: 'sex-label', textContent: 'Sex' });
    const seg = h('div', { class: 'segmented' });
    seg.setAttribute('role', 'radiogroup');
    seg.setAttribute('aria-labelledby', 'sex-label');
    for (const [value, text] of [['female', 'Female'], ['male', 'Male']] as [Sex, string][]) {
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
    if ('cm' in values.height) {
      field.append(h('label', { class: 'label', htmlFor: 'height-cm', textContent: 'Height' }),
        h('div', { class: 'pair' }, this.numberInput('height-cm', values.height.cm, 'Height in centimetres'), unit('cm')));
    } else {
      const ft = this.numberInput('height-ft', values.height.ft, 'Height, feet', 'short');
      const inches = this.numberInput('height-in', values.height.in, 'Height, inches', 'short');
      field.append(h('label', { class: 'label', htmlFor: 'height-ft', textContent: 'Height' }), h('div', { class: 'pair' }, ft, unit('ft'), inches, unit('in')));
    }
    return field;
  }

  private weightField(values: BodyForm, units: UnitSystem): HTMLElement {
    const weight = this.numberInput('weight', values.weight, `Weight in ${units === 'metric' ? 'kilograms' : 'pounds'}`);
    return h('div', { class: 'field' }, h('label', { class: 'label', htmlFor: 'weight', textContent: 'Weight' }),
      h('div', { class: 'pair' }, weight, h('span', { class: 'unit', textContent: units === 'metric' ? 'kg' : 'lb' })));
  }

  private unitsLink(units: UnitSystem): HTMLElement {
    const other: UnitSystem = units === 'metric' ? 'imperial' : 'metric';
    const link = h('button', { type: 'button', class: 'link', textContent: other === 'imperial' ? 'Use ft, in and lb' : 'Use cm and kg' });
    link.addEventListener('click', () => {
      this.store.units = other;
      this.on.unitsChanged();
      (this.fieldset.querySelector('.link') as HTMLElement | null)?.focus();
    });
    return link;
  }

  private numberInput(id: string, value: string, label: string, size = ''): HTMLInputElement {
    const input = h('input', { id, value, inputMode: 'decimal', autocomplete: 'off', class: size });
    input.setAttribute('aria-label', label);
    input.addEventListener('input', () => this.changed(false));
    input.addEventListener('change', () => this.changed());
    input.addEventListener('keydown', (e) => { if (e.key === 'Enter') { e.preventDefault(); this.on.submit(); } });
    return input;
  }

  /** The fields' text as the app's BodyForm (the age from the stored body: the embed does not ask for it). */
  private readFields(): BodyForm {
    const q = (id: string): string => (this.root.getElementById(id) as HTMLInputElement | null)?.value ?? '';
    const sex = (this.root.querySelector('input[name="sex"]:checked') as HTMLInputElement | null)?.value === 'male' ? 'male' : 'female';
    const height = this.units === 'metric' ? { cm: q('height-cm') } : { ft: q('height-ft'), in: q('height-in') };
    return { sex, height, weight: q('weight'), age: String(this.store.selected.age_years), measurements: {} };
  }

  /** Checks the form; valid numbers are saved at once. `showErrors` false while typing (only clears fixed ones). */
  private changed(showErrors = true): void {
    const reading = readBodyForm(this.readFields(), this.units);
    if (reading.values) {
      // The stored measurements stay with the body: the embed only changes what it shows.
      this.store.update(this.store.selected.id, { ...reading.values, measurements: { ...this.store.selected.measurements } });
    }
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
