// The fields of "Your body": the units toggle, sex, height (cm, or ft and in), weight, age, and the optional
// measurements ("I know my measurements", a <details> of their own), each with its unit word and an error
// line. Fills itself from stored values in the current units and reads back what was typed.
import type { BodyStore } from './BodyStore';
import {
  MEASUREMENTS,
  bodyFormOf,
  readBodyForm,
  type BodyForm,
  type BodyValues,
  type FieldKey,
  type MeasurementKey,
  type Sex,
} from './bodyProfile';
import { el } from './dom';
import type { UnitSystem } from './units';

interface Field {
  wrap: HTMLElement;
  inputs: HTMLInputElement[];
  error: HTMLElement;
  unit: HTMLElement[];
}

function radioGroup(legend: string, name: string, options: [string, string][]): { fieldset: HTMLFieldSetElement; radios: Record<string, HTMLInputElement> } {
  const fieldset = el('fieldset', 'segmented');
  fieldset.appendChild(el('legend', 'field-label', legend));
  const row = el('div', 'segmented-row');
  const radios: Record<string, HTMLInputElement> = {};
  for (const [value, text] of options) {
    const id = `${name}-${value}`;
    const input = el('input');
    input.type = 'radio';
    input.name = name;
    input.id = id;
    input.value = value;
    const label = el('label', undefined, text);
    label.htmlFor = id;
    row.append(input, label);
    radios[value] = input;
  }
  fieldset.appendChild(row);
  return { fieldset, radios };
}

/** A labelled field of one or more number inputs (each with its unit word) and an error line. */
function numberField(key: string, label: string, inputs: [string, string, string][], hint?: string): Field {
  const multi = inputs.length > 1;
  const wrap = el(multi ? 'fieldset' : 'div', 'field');
  wrap.dataset.field = key;
  const error = el('p', 'field-error');
  error.id = `${inputs[0][0]}-error`;
  error.hidden = true;
  let hintEl: HTMLElement | null = null;
  if (hint) {
    hintEl = el('p', 'field-hint', hint);
    hintEl.id = `${inputs[0][0]}-hint`;
  }
  if (multi) wrap.appendChild(el('legend', 'field-label', label));
  else {
    const l = el('label', 'field-label', label);
    l.htmlFor = inputs[0][0];
    wrap.appendChild(l);
  }
  if (hintEl) wrap.appendChild(hintEl);
  const row = el('div', 'input-row');
  const made: HTMLInputElement[] = [];
  const units: HTMLElement[] = [];
  for (const [id, unit, aria] of inputs) {
    const input = el('input', 'number-input');
    input.id = id;
    input.type = 'text';
    input.inputMode = 'decimal';
    input.autocomplete = 'off';
    input.spellcheck = false;
    if (multi) input.setAttribute('aria-label', aria);
    const u = el('span', 'unit', unit);
    u.id = `${id}-unit`;
    // The unit word changes with the units toggle; as a description it is read after the label.
    input.setAttribute('aria-describedby', [multi ? '' : u.id, hintEl?.id, error.id].filter(Boolean).join(' '));
    row.append(input, u);
    made.push(input);
    units.push(u);
  }
  wrap.append(row, error);
  return { wrap, inputs: made, error, unit: units };
}

export class BodyFields {
  /** units, sex, height, weight and age */
  readonly form = el('form', 'body-form');
  /** the optional measurements */
  readonly details = el('details', 'measurements');
  private readonly summary = el('summary', undefined, 'I know my measurements');
  readonly unitRadios: Record<UnitSystem, HTMLInputElement>;
  readonly sexRadios: Record<Sex, HTMLInputElement>;
  private readonly heightMetric = numberField('height', 'Height', [['body-height-cm', 'cm', 'Height in centimetres']]);
  private readonly heightImperial = numberField('height', 'Height', [['body-height-ft', 'ft', 'Height: feet'], ['body-height-in', 'in', 'Height: inches']]);
  private readonly weight = numberField('weight', 'Weight', [['body-weight', 'kg', 'Weight']]);
  private readonly age = numberField('age', 'Age', [['body-age', 'years', 'Age in years']]);
  private readonly measurementFields = new Map<MeasurementKey, Field>();
  /** the text loadValues put in the fields: a field still showing it keeps its stored value exactly */
  private displayed: BodyForm | null = null;

  constructor(private readonly store: BodyStore) {
    this.form.noValidate = true;
    this.form.setAttribute('aria-label', 'Your numbers');
    const unitsSet = radioGroup('Units', 'body-units', [['metric', 'cm, kg'], ['imperial', 'ft in, lb']]);
    this.unitRadios = unitsSet.radios as Record<UnitSystem, HTMLInputElement>;
    const sexSet = radioGroup('Body shape', 'body-sex', [['female', 'Female'], ['male', 'Male']]);
    this.sexRadios = sexSet.radios as Record<Sex, HTMLInputElement>;
    for (const i of this.heightImperial.inputs) i.classList.add('short');
    this.age.inputs[0].inputMode = 'numeric';

    const summary = this.summary;
    const help = el('p', 'muted small', 'Optional, seated, without shoes. Leave a field empty to use the value that goes with your height and weight.');
    this.details.append(summary, help);
    for (const m of MEASUREMENTS) {
      const f = numberField(m.key, m.label, [[`body-${m.key.replace(/_m$/, '')}`, 'cm', m.label]], m.hint);
      this.measurementFields.set(m.key, f);
      this.details.appendChild(f.wrap);
    }
    this.form.append(unitsSet.fieldset, sexSet.fieldset, this.heightMetric.wrap, this.heightImperial.wrap, this.weight.wrap, this.age.wrap);
  }

  /**
   * Reads the fields. A field whose text is still what loadValues wrote keeps the stored value (5 ft 5 in
   * shown for 1.650 m must not become 1.651 m because the weight was edited).
   */
  read(): ReturnType<typeof readBodyForm> {
    const text = this.text();
    const reading = readBodyForm(text, this.store.units);
    const d = this.displayed, s = this.store.selected;
    if (reading.values && d) {
      const v = reading.values;
      if (JSON.stringify(text.height) === JSON.stringify(d.height)) v.stature_m = s.stature_m;
      if (text.weight === d.weight) v.mass_kg = s.mass_kg;
      if (text.age === d.age) v.age_years = s.age_years;
      for (const m of MEASUREMENTS) {
        const given = s.measurements[m.key];
        if (given !== undefined && v.measurements[m.key] !== undefined && (text.measurements[m.key] ?? '') === (d.measurements[m.key] ?? '')) {
          v.measurements[m.key] = given;
        }
      }
    }
    return reading;
  }

  /** Fills the fields from values, in the current units, and shows the unit words. */
  load(values: BodyValues): void {
    const units = this.store.units;
    this.unitRadios[units].checked = true;
    const text = bodyFormOf(values, units);
    this.sexRadios[text.sex].checked = true;
    this.heightMetric.wrap.hidden = units !== 'metric';
    this.heightImperial.wrap.hidden = units !== 'imperial';
    if ('cm' in text.height) {
      this.heightMetric.inputs[0].value = text.height.cm;
    } else {
      this.heightImperial.inputs[0].value = text.height.ft;
      this.heightImperial.inputs[1].value = text.height.in;
    }
    this.weight.inputs[0].value = text.weight;
    this.weight.unit[0].textContent = units === 'metric' ? 'kg' : 'lb';
    this.age.inputs[0].value = text.age;
    for (const [key, f] of this.measurementFields) {
      f.inputs[0].value = text.measurements[key] ?? '';
      f.unit[0].textContent = units === 'metric' ? 'cm' : 'in';
    }
    // Measurements given are shown open, except on a phone (below 560 px the chairs and Try it come first, within
    // the first screen); there the summary says how many are given.
    const given = Object.keys(values.measurements).length;
    this.summary.textContent = given > 0 ? `I know my measurements (${given} given)` : 'I know my measurements';
    if (given > 0 && !window.matchMedia('(max-width: 559px)').matches) this.details.open = true;
    this.displayed = this.text();
  }

  /** Shows each field's error (none: clears them all). */
  showErrors(errors: Partial<Record<FieldKey, string>>): void {
    const all: [FieldKey, Field][] = [['height', this.store.units === 'metric' ? this.heightMetric : this.heightImperial],
      ['weight', this.weight], ['age', this.age], ...[...this.measurementFields].map(([k, f]) => [k, f] as [FieldKey, Field])];
    for (const [key, f] of all) {
      const msg = errors[key] ?? '';
      f.error.textContent = msg;
      f.error.hidden = msg === '';
      f.wrap.classList.toggle('invalid', msg !== '');
      for (const i of f.inputs) i.setAttribute('aria-invalid', String(msg !== ''));
    }
  }

  private text(): BodyForm {
    const sex: Sex = this.sexRadios.male.checked ? 'male' : 'female';
    const height = this.store.units === 'metric'
      ? { cm: this.heightMetric.inputs[0].value }
      : { ft: this.heightImperial.inputs[0].value, in: this.heightImperial.inputs[1].value };
    const measurements: Partial<Record<MeasurementKey, string>> = {};
    for (const [key, f] of this.measurementFields) measurements[key] = f.inputs[0].value;
    return { sex, height, weight: this.weight.inputs[0].value, age: this.age.inputs[0].value, measurements };
  }
}
