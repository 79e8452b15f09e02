// "Or use your own avatar": choose or drop a GLB, a glTF with its .bin, an OBJ or a PLY. The files are
// read here and handed to the worker; they never leave the browser. A scan normalised to height 1 (or in
// units the core cannot tell) asks for the person's height and is read again with it.
import { AVATAR_FILES, findModel, readModelFiles, type ModelFile } from './modelFiles';
import { feetInchesToMetres, metresToFeetInches, parseNumber, trimNumber, type UnitSystem } from './units';
import { el } from './dom';
import { dragHasFiles, dropEntries, droppedFiles, fileZone } from './FileZone';

export class AvatarDrop {
  readonly input: HTMLInputElement;
  private readonly zone: HTMLElement;
  private readonly status = el('p', 'status small');
  private readonly errorBox = el('div', 'error-box');
  private readonly prompt = el('form', 'stature-prompt');
  private readonly promptText = el('p');
  private readonly promptCm = this.numberInput('avatar-stature-cm', 'Height of the person in the scan, in centimetres');
  private readonly promptFt = this.numberInput('avatar-stature-ft', 'Height of the person in the scan: feet');
  private readonly promptIn = this.numberInput('avatar-stature-in', 'Height of the person in the scan: inches');
  private readonly promptMetric = el('div', 'input-row');
  private readonly promptImperial = el('div', 'input-row');
  private readonly promptError = el('p', 'field-error');
  private lastFiles: File[] = [];
  private dragDepth = 0;

  /**
   * `onFile` gets the file read into memory and the stature to scale a scan with (0 = let the file's units
   * decide); `onError` a file that could not even be read (wrong type, a .gltf without its .bin).
   */
  constructor(root: HTMLElement, private readonly onFile: (file: ModelFile, stature_m: number) => void,
    private readonly onError: (fileName: string, message: string) => void,
    private readonly units: () => UnitSystem) {
    root.classList.add('avatar-drop');
    const heading = el('h3', 'subheading', 'Or use your own avatar');
    heading.id = 'avatar-heading';
    root.setAttribute('aria-labelledby', heading.id);
    const { zone, input } = fileZone({
      id: 'avatar-file', accept: '.glb,.gltf,.bin,.obj,.ply,.png,.jpg,.jpeg,.webp,.ktx2,model/gltf-binary,model/gltf+json,image/*', button: 'Choose an avatar file', buttonClass: 'button',
      folderButton: 'Choose a folder',
      dropText: 'Or drop it here (or its folder). ',
      help: 'A rigged avatar (GLB, or glTF with its .bin) or a standing scan (OBJ, PLY). It stays on this device: read in this page, never uploaded.',
    }, (files) => { void this.accept(files, 0); });
    this.zone = zone;
    this.input = input;
    this.status.setAttribute('role', 'status');
    this.status.hidden = true;
    this.errorBox.setAttribute('role', 'alert');
    this.errorBox.dataset.testid = 'avatar-error';
    this.errorBox.hidden = true;
    root.append(heading, this.zone, this.status, this.errorBox, this.buildPrompt());
    this.listenForDrops();
  }

  /** The form that asks for the height of a scan that does not say it. */
  private buildPrompt(): HTMLFormElement {
    this.prompt.noValidate = true;
    this.prompt.hidden = true;
    this.prompt.setAttribute('aria-labelledby', 'avatar-stature-text');
    this.promptText.id = 'avatar-stature-text';
    this.promptMetric.append(this.promptCm, el('span', 'unit', 'cm'));
    this.promptImperial.append(this.promptFt, el('span', 'unit', 'ft'), this.promptIn, el('span', 'unit', 'in'));
    this.promptError.hidden = true;
    const use = el('button', 'button small-button primary', 'Use this height');
    use.type = 'submit';
    const cancel = el('button', 'button small-button', 'Cancel');
    cancel.type = 'button';
    const row = el('div', 'profile-row');
    row.append(use, cancel);
    this.prompt.append(this.promptText, this.promptMetric, this.promptImperial, this.promptError, row);
    this.prompt.addEventListener('submit', (e) => { e.preventDefault(); this.submitStature(); });
    cancel.addEventListener('click', () => { this.prompt.hidden = true; this.input.focus(); });
    return this.prompt;
  }

  /** This zone takes its own drops (the chair's zone takes drops everywhere else on the page). */
  private listenForDrops(): void {
    this.zone.addEventListener('dragenter', (e) => { if (dragHasFiles(e)) { e.preventDefault(); this.dragDepth++; this.zone.classList.add('dragging'); } });
    this.zone.addEventListener('dragover', (e) => { if (dragHasFiles(e)) { e.preventDefault(); if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy'; } });
    this.zone.addEventListener('dragleave', () => { if (--this.dragDepth <= 0) this.endDrag(); });
    this.zone.addEventListener('drop', (e) => {
      if (!dragHasFiles(e)) return;
      e.preventDefault();
      this.endDrag();
      if (!e.dataTransfer) return;
      const entries = dropEntries(e.dataTransfer);  // in the event: the browser empties the drop after it
      const list = [...e.dataTransfer.files];
      void droppedFiles(entries, list).then((files) => { if (files.length) void this.accept(files, 0); },
        (err: unknown) => this.onError(list[0]?.name ?? 'the drop', `the folder could not be read (${err instanceof Error ? err.message : String(err)})`));
    });
  }

  /** True when a drag or drop at `target` is this zone's. */
  contains(target: EventTarget | null): boolean {
    return target instanceof Node && this.zone.contains(target);
  }

  setStatus(text: string): void {
    this.status.textContent = text;
    this.status.hidden = text === '';
  }

  showError(title: string, detail: string): void {
    this.errorBox.replaceChildren(el('p', 'error-title', title), el('p', 'error-detail', detail));
    const close = el('button', 'error-close', 'Dismiss');
    close.type = 'button';
    close.addEventListener('click', () => this.clearError());
    this.errorBox.appendChild(close);
    this.errorBox.hidden = false;
    this.errorBox.scrollIntoView({ block: 'nearest' });
  }

  clearError(): void {
    this.errorBox.hidden = true;
    this.errorBox.replaceChildren();
  }

  /** Asks for the person's height and reads the last file again with it. */
  askStature(message: string, suggested_m: number): void {
    const units = this.units();
    this.promptText.textContent = message;
    this.promptMetric.hidden = units !== 'metric';
    this.promptImperial.hidden = units !== 'imperial';
    this.promptCm.value = trimNumber(suggested_m * 100);
    const { ft, in: inches } = metresToFeetInches(suggested_m);
    this.promptFt.value = String(ft);
    this.promptIn.value = trimNumber(inches);
    this.promptError.hidden = true;
    this.prompt.hidden = false;
    this.prompt.scrollIntoView({ block: 'nearest' });
    (units === 'metric' ? this.promptCm : this.promptFt).focus();
  }

  hidePrompt(): void {
    this.prompt.hidden = true;
  }

  private submitStature(): void {
    const units = this.units();
    const m = units === 'metric'
      ? parseNumber(this.promptCm.value) / 100
      : feetInchesToMetres(parseNumber(this.promptFt.value), this.promptIn.value.trim() === '' ? 0 : parseNumber(this.promptIn.value));
    if (!(m >= 1.0 && m <= 2.3)) {
      this.promptError.textContent = units === 'metric' ? 'Enter a height between 100 and 230 cm.' : 'Enter a height between 3 ft 3.5 in and 7 ft 6.5 in.';
      this.promptError.hidden = false;
      return;
    }
    this.prompt.hidden = true;
    if (this.lastFiles.length) void this.accept(this.lastFiles, m);
  }

  private numberInput(id: string, aria: string): HTMLInputElement {  // (no `this`: used by the field initialisers)
    const i = el('input', 'number-input');
    i.id = id;
    i.type = 'text';
    i.inputMode = 'decimal';
    i.autocomplete = 'off';
    i.setAttribute('aria-label', aria);
    return i;
  }

  private endDrag(): void {
    this.dragDepth = 0;
    this.zone.classList.remove('dragging');
  }

  private async accept(files: File[], stature_m: number): Promise<void> {
    this.lastFiles = files;
    this.prompt.hidden = true;
    this.setStatus('');
    const name = (findModel(files, AVATAR_FILES) ?? files[0]).name;
    try {
      this.onFile(await readModelFiles(files, AVATAR_FILES), stature_m);
    } catch (err) {
      this.onError(name, err instanceof Error ? err.message : String(err));
    }
  }
}
