// "Your body": the saved bodies (select, add, rename, delete), the units toggle, sex, height, weight and age,
// the optional measurements ("I know my measurements"), with a readable message per field. Valid numbers are
// saved at once (BodyStore) and reported to the page, which builds the body in the worker. The panel also
// lays out the hosts of the preview, the measurement table and the avatar drop zone.
import { BodyStore } from './BodyStore';
import {
  MEASUREMENTS,
  bodyFormOf,
  readBodyForm,
  type BodyForm,
  type BodyProfile,
  type BodyValues,
  type FieldKey,
  type MeasurementKey,
  type Sex,
} from './bodyProfile';
import type { UnitSystem } from './units';
import { el } from './dom';

export interface BodyPanelHandlers {
  /** valid numbers for the selected body; `immediate` for a click (select, sex, units), false while typing */
  onValues(values: BodyValues, profile: BodyProfile, immediate: boolean): void;
  /** the form has an error: nothing is built until it is fixed */
  onInvalid(): void;
  /** the units changed (the table and labels follow) */
  onUnits(units: UnitSystem): void;
  /** the user wants the body from the numbers again instead of their avatar file */
  onUseNumbers(): void;
}

function button(text: string, className = 'button small-button'): HTMLButtonElement {
  const b = el('button', className, text);
  b.type = 'button';
  return b;
}

interface Field {
  wrap: HTMLElement;
  inputs: HTMLInputElement[];
  error: HTMLElement;
  unit?: HTMLElement[];
}

export class BodyPanel {
  /** where the page puts the 3D preview, the measurement table and the avatar drop zone */
  readonly previewHost: HTMLElement;
  readonly previewStatus: HTMLElement;
  readonly anthropometryHost: HTMLElement;
  readonly avatarHost: HTMLElement;

  private readonly select: HTMLSelectElement;
  private readonly addButton: HTMLButtonElement;
  private readonly renameButton: HTMLButtonElement;
  private readonly deleteButton: HTMLButtonElement;
  private readonly profileBar: HTMLElement;
  private readonly renameBar: HTMLElement;
  private readonly renameInput: HTMLInputElement;
  private readonly deleteBar: HTMLElement;
  private readonly deleteText: HTMLElement;
  private readonly storageNote: HTMLElement;
  private readonly avatarBanner: HTMLElement;
  private readonly avatarBannerText: HTMLElement;
  private readonly form: HTMLFormElement;
  private readonly unitRadios: Record<UnitSystem, HTMLInputElement>;
  private readonly sexRadios: Record<Sex, HTMLInputElement>;
  private readonly heightMetric: Field;
  private readonly heightImperial: Field;
  private readonly weight: Field;
  private readonly age: Field;
  private readonly measurementFields = new Map<MeasurementKey, Field>();
  private readonly details: HTMLDetailsElement;
  private readonly formNote: HTMLElement;
  /** the text loadValues put in the fields: a field still showing it keeps its stored value exactly */
  private displayed: BodyForm | null = null;

  constructor(root: HTMLElement, private readonly store: BodyStore, private readonly handlers: BodyPanelHandlers) {
    root.classList.add('body-panel');
    const heading = el('h2', 'section-heading', 'Your body');
    heading.id = 'body-heading';
    root.setAttribute('aria-labelledby', heading.id);

    // --- saved bodies ---
    this.profileBar = el('div', 'profile-bar');
    const selectLabel = el('label', 'field-label', 'Saved body');
    selectLabel.htmlFor = 'body-select';
    this.select = el('select', 'select');
    this.select.id = 'body-select';
    this.addButton = button('Add');
    this.addButton.id = 'body-add';
    this.addButton.setAttribute('aria-label', 'Add a body');
    this.renameButton = button('Rename');
    this.renameButton.id = 'body-rename';
    this.deleteButton = button('Delete');
    this.deleteButton.id = 'body-delete';
    const selectRow = el('div', 'profile-row');
    selectRow.append(this.select, this.addButton, this.renameButton, this.deleteButton);
    this.profileBar.append(selectLabel, selectRow);

    this.renameBar = el('div', 'profile-bar inline-edit');
    this.renameBar.hidden = true;
    const renameLabel = el('label', 'field-label', 'Name of this body');
    renameLabel.htmlFor = 'body-name';
    this.renameInput = el('input', 'text-input');
    this.renameInput.id = 'body-name';
    this.renameInput.type = 'text';
    this.renameInput.maxLength = 40;
    this.renameInput.autocomplete = 'off';
    const renameSave = button('Save', 'button small-button primary');
    const renameCancel = button('Cancel');
    const renameRow = el('div', 'profile-row');
    renameRow.append(this.renameInput, renameSave, renameCancel);
    this.renameBar.append(renameLabel, renameRow);

    this.deleteBar = el('div', 'profile-bar confirm');
    this.deleteBar.hidden = true;
    this.deleteBar.setAttribute('role', 'group');
    this.deleteText = el('p', 'confirm-text');
    this.deleteText.id = 'body-delete-question';
    this.deleteBar.setAttribute('aria-labelledby', this.deleteText.id);
    const deleteYes = button('Delete', 'button small-button danger');
    deleteYes.id = 'body-delete-confirm';
    const deleteNo = button('Keep it');
    const deleteRow = el('div', 'profile-row');
    deleteRow.append(deleteYes, deleteNo);
    this.deleteBar.append(this.deleteText, deleteRow);

    this.storageNote = el('p', 'muted small');
    this.storageNote.hidden = store.persistent;
    this.storageNote.textContent = 'This browser does not let the page save bodies: they are kept until you close it.';

    // --- the avatar in use instead of the numbers ---
    this.avatarBanner = el('div', 'avatar-banner');
    this.avatarBanner.hidden = true;
    this.avatarBannerText = el('p');
    const useNumbers = button('Use the body from my numbers');
    useNumbers.id = 'body-use-numbers';
    this.avatarBanner.append(this.avatarBannerText, useNumbers);

    // --- the form and the preview side by side ---
    const main = el('div', 'body-main');
    this.form = el('form', 'body-form');
    this.form.noValidate = true;
    this.form.setAttribute('aria-label', 'Your numbers');

    const unitsSet = this.radioGroup('Units', 'body-units', [['metric', 'cm, kg'], ['imperial', 'ft in, lb']]);
    this.unitRadios = unitsSet.radios as Record<UnitSystem, HTMLInputElement>;
    const sexSet = this.radioGroup('Body shape', 'body-sex', [['female', 'Female'], ['male', 'Male']]);
    this.sexRadios = sexSet.radios as Record<Sex, HTMLInputElement>;

    this.heightMetric = this.numberField('height', 'Height', [['body-height-cm', 'cm', 'Height in centimetres']]);
    this.heightImperial = this.numberField('height', 'Height', [['body-height-ft', 'ft', 'Height: feet'], ['body-height-in', 'in', 'Height: inches']]);
    for (const i of this.heightImperial.inputs) i.classList.add('short');
    this.weight = this.numberField('weight', 'Weight', [['body-weight', 'kg', 'Weight']]);
    this.age = this.numberField('age', 'Age', [['body-age', 'years', 'Age in years']]);
    this.age.inputs[0].inputMode = 'numeric';

    this.details = el('details', 'measurements');
    const summary = el('summary', undefined, 'I know my measurements');
    const detailsHelp = el('p', 'muted small', 'Optional, seated, without shoes. Leave a field empty to use the value that goes with your height and weight.');
    this.details.append(summary, detailsHelp);
    for (const m of MEASUREMENTS) {
      const f = this.numberField(m.key, m.label, [[`body-${m.key.replace(/_m$/, '')}`, 'cm', m.label]], m.hint);
      this.measurementFields.set(m.key, f);
      this.details.appendChild(f.wrap);
    }

    this.formNote = el('p', 'form-note');
    this.formNote.setAttribute('role', 'status');
    this.form.append(unitsSet.fieldset, sexSet.fieldset, this.heightMetric.wrap, this.heightImperial.wrap, this.weight.wrap, this.age.wrap);

    const previewBox = el('figure', 'body-preview');
    this.previewHost = el('div', 'body-preview-view');
    this.previewStatus = el('figcaption', 'body-preview-caption');
    this.previewStatus.setAttribute('aria-live', 'polite');
    this.previewStatus.dataset.testid = 'body-caption';
    previewBox.append(this.previewHost, this.previewStatus);
    main.append(previewBox, this.form);

    this.anthropometryHost = el('section', 'anthropometry-host');
    this.avatarHost = el('section', 'avatar-host');

    root.append(heading, this.profileBar, this.renameBar, this.deleteBar, this.storageNote, this.avatarBanner, main,
      this.formNote, this.details, this.avatarHost, this.anthropometryHost);

    // --- behaviour ---
    this.select.addEventListener('change', () => {
      this.store.select(this.select.value);
      this.loadSelected();
      this.emit(true);
    });
    this.addButton.addEventListener('click', () => {
      this.store.add();
      this.refreshProfiles();
      this.loadSelected();
      this.emit(true);
      this.select.focus();
    });
    this.renameButton.addEventListener('click', () => this.startRename());
    renameSave.addEventListener('click', () => this.finishRename(true));
    renameCancel.addEventListener('click', () => this.finishRename(false));
    this.renameInput.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') { e.preventDefault(); this.finishRename(true); }
      if (e.key === 'Escape') { e.preventDefault(); this.finishRename(false); }
    });
    this.deleteButton.addEventListener('click', () => this.startDelete());
    deleteYes.addEventListener('click', () => this.finishDelete(true));
    deleteNo.addEventListener('click', () => this.finishDelete(false));
    this.deleteBar.addEventListener('keydown', (e) => { if (e.key === 'Escape') { e.preventDefault(); this.finishDelete(false); } });
    useNumbers.addEventListener('click', () => this.handlers.onUseNumbers());

    for (const u of ['metric', 'imperial'] as const) {
      this.unitRadios[u].addEventListener('change', () => {
        if (!this.unitRadios[u].checked) return;
        // The stored values (valid input is stored as it is typed) in the new units: converting the text
        // instead would round the body a little at every toggle. A field with an error shows the last
        // valid value again.
        this.store.units = u;
        this.loadValues(this.store.selected);
        this.showErrors({});
        this.setNote('');
        this.handlers.onUnits(u);
        this.handlers.onValues(this.store.selected, this.store.selected, true);
      });
    }
    for (const s of ['female', 'male'] as const) this.sexRadios[s].addEventListener('change', () => this.validate(true));
    this.form.addEventListener('input', (e) => {
      if ((e.target as HTMLInputElement).type === 'radio') return;
      this.validate(false);
    });
    this.details.addEventListener('input', () => this.validate(false));
    this.form.addEventListener('submit', (e) => { e.preventDefault(); this.validate(true); });

    this.refreshProfiles();
    this.loadSelected();
  }

  get units(): UnitSystem {
    return this.store.units;
  }

  /** The selected body and its values as stored. */
  get profile(): BodyProfile {
    return this.store.selected;
  }

  /** A line under the preview: "Me · 163 cm, 68 kg", "Updating…". */
  setCaption(text: string): void {
    this.previewStatus.textContent = text;
  }

  /** A note under the form: a body that could not be made (`error`), or '' to clear it. */
  setNote(text: string, error = false): void {
    this.formNote.textContent = text;
    this.formNote.classList.toggle('error', error);
  }

  /** Scrolls the preview (and the banner above it) into sight, e.g. after an avatar file was read below. */
  revealPreview(): void {
    (this.avatarBanner.hidden ? this.previewHost : this.avatarBanner).scrollIntoView({ block: 'nearest' });
  }

  /** Marks the preview as updating (a build in flight). */
  setBusy(busy: boolean): void {
    this.previewHost.parentElement?.classList.toggle('busy', busy);
  }

  /** Shows that the user's avatar file is the body in use (null: the body from the numbers is). */
  showAvatarInUse(text: string | null): void {
    this.avatarBanner.hidden = text === null;
    this.avatarBannerText.textContent = text ?? '';
    this.form.classList.toggle('inactive', text !== null);
  }

  /** Validates the form; valid numbers are saved and reported. */
  private validate(immediate: boolean): void {
    const reading = this.read();
    this.showErrors(reading.errors);
    if (!reading.values) {
      this.setNote('Fix the field marked above; the preview keeps the last body that could be made.');
      this.handlers.onInvalid();
      return;
    }
    this.setNote('');
    this.store.update(this.store.selected.id, reading.values);
    this.handlers.onValues(reading.values, this.store.selected, immediate);
  }

  /** Reports the stored values of the selected body (at start, and after select/add/delete). */
  private emit(immediate: boolean): void {
    this.showErrors({});
    this.setNote('');
    this.handlers.onValues(this.store.selected, this.store.selected, immediate);
  }

  /** Selects a saved body as if it were chosen in the list (e.g. a row of the family table). */
  selectBody(id: string): void {
    if (!this.store.bodies.some((b) => b.id === id)) return;
    this.renameBar.hidden = true;
    this.deleteBar.hidden = true;
    this.profileBar.hidden = false;
    this.store.select(id);
    this.refreshProfiles();
    this.loadSelected();
    this.emit(true);
  }

  /** Reports the selected body to the page again (e.g. at start). */
  announce(): void {
    this.emit(true);
  }

  /**
   * Reads the form. A field whose text is still what loadValues wrote keeps the stored value (5 ft 5 in
   * shown for 1.650 m must not become 1.651 m because the weight was edited).
   */
  private read(): ReturnType<typeof readBodyForm> {
    const text = this.formText();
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

  private formText(): BodyForm {
    const sex: Sex = this.sexRadios.male.checked ? 'male' : 'female';
    const height = this.store.units === 'metric'
      ? { cm: this.heightMetric.inputs[0].value }
      : { ft: this.heightImperial.inputs[0].value, in: this.heightImperial.inputs[1].value };
    const measurements: Partial<Record<MeasurementKey, string>> = {};
    for (const [key, f] of this.measurementFields) measurements[key] = f.inputs[0].value;
    return { sex, height, weight: this.weight.inputs[0].value, age: this.age.inputs[0].value, measurements };
  }

  private loadSelected(): void {
    this.loadValues(this.store.selected);
    this.select.value = this.store.selected.id;
  }

  /** Fills the form from values, in the current units, and shows the unit words. */
  private loadValues(values: BodyValues): void {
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
    this.weight.unit![0].textContent = units === 'metric' ? 'kg' : 'lb';
    this.age.inputs[0].value = text.age;
    for (const [key, f] of this.measurementFields) {
      f.inputs[0].value = text.measurements[key] ?? '';
      f.unit![0].textContent = units === 'metric' ? 'cm' : 'in';
    }
    if (Object.keys(values.measurements).length > 0) this.details.open = true;
    this.displayed = this.formText();
  }

  private showErrors(errors: Partial<Record<FieldKey, string>>): void {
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

  private refreshProfiles(): void {
    this.select.replaceChildren(...this.store.bodies.map((b) => {
      const o = el('option', undefined, b.name);
      o.value = b.id;
      return o;
    }));
    this.select.value = this.store.selected.id;
    this.deleteButton.disabled = this.store.bodies.length <= 1;
    this.deleteButton.title = this.deleteButton.disabled ? 'The last body cannot be deleted' : '';
  }

  private startRename(): void {
    this.renameInput.value = this.store.selected.name;
    this.profileBar.hidden = true;
    this.renameBar.hidden = false;
    this.renameInput.focus();
    this.renameInput.select();
  }

  private finishRename(save: boolean): void {
    if (save) this.store.rename(this.store.selected.id, this.renameInput.value);
    this.renameBar.hidden = true;
    this.profileBar.hidden = false;
    this.refreshProfiles();
    if (save) this.handlers.onValues(this.store.selected, this.store.selected, true);
    this.renameButton.focus();
  }

  private startDelete(): void {
    if (this.store.bodies.length <= 1) return;
    this.deleteText.textContent = `Delete “${this.store.selected.name}”? Its numbers are forgotten.`;
    this.profileBar.hidden = true;
    this.deleteBar.hidden = false;
    (this.deleteBar.querySelector('button') as HTMLButtonElement).focus();
  }

  private finishDelete(yes: boolean): void {
    if (yes) this.store.remove(this.store.selected.id);
    this.deleteBar.hidden = true;
    this.profileBar.hidden = false;
    this.refreshProfiles();
    if (yes) {
      this.loadSelected();
      this.emit(true);
      this.select.focus();
    } else {
      this.deleteButton.focus();
    }
  }

  private radioGroup(legend: string, name: string, options: [string, string][]): { fieldset: HTMLFieldSetElement; radios: Record<string, HTMLInputElement> } {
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
  private numberField(key: string, label: string, inputs: [string, string, string][], hint?: string): Field {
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
}
