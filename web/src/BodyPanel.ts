// "Your body": the saved bodies (SavedBodiesBar), the units toggle, sex, height, weight and age and the
// optional measurements (BodyFields), with a readable message per field. Valid numbers are saved at once
// (BodyStore) and reported to the page, which builds the body in the worker. The panel also lays out the
// hosts of the preview, the measurement table and the avatar drop zone.
import { BodyFields } from './BodyFields';
import { BodyStore } from './BodyStore';
import type { BodyProfile, BodyValues } from './bodyProfile';
import { el } from './dom';
import { SavedBodiesBar } from './SavedBodiesBar';
import type { UnitSystem } from './units';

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

export class BodyPanel {
  /** where the page puts the 3D preview, the measurement table and the avatar drop zone */
  readonly previewHost = el('div', 'body-preview-view');
  readonly previewStatus = el('figcaption', 'body-preview-caption');
  readonly anthropometryHost = el('section', 'anthropometry-host');
  readonly avatarHost = el('section', 'avatar-host');

  private readonly bodies: SavedBodiesBar;
  private readonly fields: BodyFields;
  private readonly avatarBanner = el('div', 'avatar-banner');
  private readonly avatarBannerText = el('p');
  private readonly formNote = el('p', 'form-note');

  constructor(root: HTMLElement, private readonly store: BodyStore, private readonly handlers: BodyPanelHandlers) {
    root.classList.add('body-panel');
    const heading = el('h2', 'section-heading', 'Your body');
    heading.id = 'body-heading';
    root.setAttribute('aria-labelledby', heading.id);
    this.bodies = new SavedBodiesBar(store, {
      chosen: () => { this.loadSelected(); this.emit(true); },
      renamed: () => this.handlers.onValues(this.store.selected, this.store.selected, true),
    });
    const storageNote = el('p', 'muted small', 'This browser does not let the page save bodies: they are kept until you close it.');
    storageNote.hidden = store.persistent;
    this.fields = new BodyFields(store);
    this.formNote.setAttribute('role', 'status');
    root.append(heading, ...this.bodies.bars, storageNote, this.buildAvatarBanner(), this.buildMain(),
      this.formNote, this.fields.details, this.avatarHost, this.anthropometryHost);
    this.listen();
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
    this.fields.form.classList.toggle('inactive', text !== null);
  }

  /** Validates the form; valid numbers are saved and reported. */
  private validate(immediate: boolean): void {
    const reading = this.fields.read();
    this.fields.showErrors(reading.errors);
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
    this.fields.showErrors({});
    this.setNote('');
    this.handlers.onValues(this.store.selected, this.store.selected, immediate);
  }

  /** Selects a saved body as if it were chosen in the list (e.g. a row of the family table). */
  selectBody(id: string): void {
    if (!this.store.bodies.some((b) => b.id === id)) return;
    this.bodies.closeInline();
    this.store.select(id);
    this.bodies.refresh();
    this.loadSelected();
    this.emit(true);
  }

  /** Reports the selected body to the page again (e.g. at start). */
  announce(): void {
    this.emit(true);
  }

  private loadSelected(): void {
    this.fields.load(this.store.selected);
    this.bodies.showSelected();
  }

  /** The banner shown while the user's avatar file is the body in use, with the way back to the numbers. */
  private buildAvatarBanner(): HTMLElement {
    this.avatarBanner.hidden = true;
    const useNumbers = el('button', 'button small-button', 'Use the body from my numbers');
    useNumbers.type = 'button';
    useNumbers.id = 'body-use-numbers';
    useNumbers.addEventListener('click', () => this.handlers.onUseNumbers());
    this.avatarBanner.append(this.avatarBannerText, useNumbers);
    return this.avatarBanner;
  }

  /** The preview and the form side by side. */
  private buildMain(): HTMLElement {
    const previewBox = el('figure', 'body-preview');
    this.previewStatus.setAttribute('aria-live', 'polite');
    this.previewStatus.dataset.testid = 'body-caption';
    previewBox.append(this.previewHost, this.previewStatus);
    const main = el('div', 'body-main');
    main.append(previewBox, this.fields.form);
    return main;
  }

  private listen(): void {
    const { unitRadios, sexRadios, form, details } = this.fields;
    for (const u of ['metric', 'imperial'] as const) {
      unitRadios[u].addEventListener('change', () => {
        if (!unitRadios[u].checked) return;
        // The stored values (valid input is stored as it is typed) in the new units: converting the text
        // instead would round the body a little at every toggle. A field with an error shows the last
        // valid value again.
        this.store.units = u;
        this.fields.load(this.store.selected);
        this.fields.showErrors({});
        this.setNote('');
        this.handlers.onUnits(u);
        this.handlers.onValues(this.store.selected, this.store.selected, true);
      });
    }
    for (const s of ['female', 'male'] as const) sexRadios[s].addEventListener('change', () => this.validate(true));
    form.addEventListener('input', (e) => {
      if ((e.target as HTMLInputElement).type === 'radio') return;
      this.validate(false);
    });
    details.addEventListener('input', () => this.validate(false));
    form.addEventListener('submit', (e) => { e.preventDefault(); this.validate(true); });
  }
}
