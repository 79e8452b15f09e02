// The saved bodies at the top of "Your body": a list to choose one, Add, Rename (an inline name field) and
// Delete (an inline confirmation; the last body cannot be deleted). Changes go to the BodyStore at once.
import type { BodyStore } from './BodyStore';
import { el } from './dom';

export interface SavedBodiesEvents {
  /** another body was chosen, added, or the chosen one deleted: the form shows the selected body */
  chosen(): void;
  /** the selected body was renamed */
  renamed(): void;
}

function button(text: string, className = 'button small-button'): HTMLButtonElement {
  const b = el('button', className, text);
  b.type = 'button';
  return b;
}

export class SavedBodiesBar {
  /** the bar with the list and its buttons, the rename bar and the delete bar, in page order */
  readonly bars: readonly HTMLElement[];
  private readonly select: HTMLSelectElement;
  private readonly renameButton: HTMLButtonElement;
  private readonly deleteButton: HTMLButtonElement;
  private readonly profileBar = el('div', 'profile-bar');
  private readonly renameBar = el('div', 'profile-bar inline-edit');
  private readonly renameInput = el('input', 'text-input');
  private readonly deleteBar = el('div', 'profile-bar confirm');
  private readonly deleteText = el('p', 'confirm-text');

  constructor(private readonly store: BodyStore, private readonly on: SavedBodiesEvents) {
    const selectLabel = el('label', 'field-label', 'Saved body');
    selectLabel.htmlFor = 'body-select';
    this.select = el('select', 'select');
    this.select.id = 'body-select';
    const addButton = button('Add');
    addButton.id = 'body-add';
    addButton.setAttribute('aria-label', 'Add a body');
    this.renameButton = button('Rename');
    this.renameButton.id = 'body-rename';
    this.deleteButton = button('Delete');
    this.deleteButton.id = 'body-delete';
    const selectRow = el('div', 'profile-row');
    selectRow.append(this.select, addButton, this.renameButton, this.deleteButton);
    this.profileBar.append(selectLabel, selectRow);
    this.bars = [this.profileBar, this.buildRenameBar(), this.buildDeleteBar()];

    this.select.addEventListener('change', () => {
      this.store.select(this.select.value);
      this.on.chosen();
    });
    addButton.addEventListener('click', () => {
      this.store.add();
      this.refresh();
      this.on.chosen();
      this.select.focus();
    });
    this.renameButton.addEventListener('click', () => this.startRename());
    this.deleteButton.addEventListener('click', () => this.startDelete());
    this.refresh();
  }

  /** Lists the saved bodies with the selected one chosen; Delete only while there are two or more. */
  refresh(): void {
    this.select.replaceChildren(...this.store.bodies.map((b) => {
      const o = el('option', undefined, b.name);
      o.value = b.id;
      return o;
    }));
    this.select.value = this.store.selected.id;
    this.deleteButton.disabled = this.store.bodies.length <= 1;
    this.deleteButton.title = this.deleteButton.disabled ? 'The last body cannot be deleted' : '';
  }

  /** Shows the selected body as chosen in the list. */
  showSelected(): void {
    this.select.value = this.store.selected.id;
  }

  /** Closes a rename or a delete left open (another body is chosen from elsewhere). */
  closeInline(): void {
    this.renameBar.hidden = true;
    this.deleteBar.hidden = true;
    this.profileBar.hidden = false;
  }

  private buildRenameBar(): HTMLElement {
    this.renameBar.hidden = true;
    const label = el('label', 'field-label', 'Name of this body');
    label.htmlFor = 'body-name';
    const input = this.renameInput;
    input.id = 'body-name';
    input.type = 'text';
    input.maxLength = 40;
    input.autocomplete = 'off';
    const save = button('Save', 'button small-button primary');
    const cancel = button('Cancel');
    const row = el('div', 'profile-row');
    row.append(input, save, cancel);
    this.renameBar.append(label, row);
    save.addEventListener('click', () => this.finishRename(true));
    cancel.addEventListener('click', () => this.finishRename(false));
    input.addEventListener('keydown', (e) => {
      if (e.key === 'Enter') { e.preventDefault(); this.finishRename(true); }
      if (e.key === 'Escape') { e.preventDefault(); this.finishRename(false); }
    });
    return this.renameBar;
  }

  private buildDeleteBar(): HTMLElement {
    const bar = this.deleteBar;
    bar.hidden = true;
    bar.setAttribute('role', 'group');
    this.deleteText.id = 'body-delete-question';
    bar.setAttribute('aria-labelledby', this.deleteText.id);
    const yes = button('Delete', 'button small-button danger');
    yes.id = 'body-delete-confirm';
    const no = button('Keep it');
    const row = el('div', 'profile-row');
    row.append(yes, no);
    bar.append(this.deleteText, row);
    yes.addEventListener('click', () => this.finishDelete(true));
    no.addEventListener('click', () => this.finishDelete(false));
    bar.addEventListener('keydown', (e) => { if (e.key === 'Escape') { e.preventDefault(); this.finishDelete(false); } });
    return bar;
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
    this.refresh();
    if (save) this.on.renamed();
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
    this.refresh();
    if (yes) {
      this.on.chosen();
      this.select.focus();
    } else {
      this.deleteButton.focus();
    }
  }
}
