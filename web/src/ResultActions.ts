// "Keep or share this fit", under the result card: a link that opens the same fit (the body's numbers and
// the chair after the "#", said so), a picture (PNG), the printable report, the seated body as GLB and the
// result as JSON. Each button says what it makes; the one that cannot work now says why beside it.
import { el } from './dom';

export interface ResultActionHandlers {
  onLink(): void;
  onPicture(): void;
  onPrint(): void;
  onGlb(): void;
  onJson(): void;
}

/** Whether each action works for the fit shown, with the reason when not. */
export interface ResultActionState {
  /** null: a link can be made; otherwise the sentence why not (e.g. the chair is the user's own file) */
  linkBlocked: string | null;
  /** null: the 3D view shows this fit (picture and report can be made); otherwise why not */
  viewBlocked: string | null;
}

function button(id: string, text: string, primary = false): HTMLButtonElement {
  const b = el('button', `button small-button${primary ? ' primary' : ''}`, text);
  b.type = 'button';
  b.id = id;
  return b;
}

export class ResultActions {
  private readonly link = button('share-link', 'Copy a link to this fit', true);
  private readonly picture = button('save-picture', 'Save a picture');
  private readonly print = button('print-the-report', 'Print the report');
  private readonly glb = button('download-glb', 'Seated body (.glb)');
  private readonly json = button('download-json', 'Result (.json)');
  private readonly linkNote = el('p', 'muted small');
  private readonly viewNote = el('p', 'muted small');
  private readonly urlRow = el('div', 'share-url-row');
  private readonly urlBox = el('input', 'text-input share-url');
  private readonly status = el('p', 'share-status small');

  constructor(private readonly root: HTMLElement, handlers: ResultActionHandlers) {
    root.classList.add('result-actions');
    root.hidden = true;
    const heading = el('h3', 'tool-subheading', 'Keep or share this fit');
    heading.id = 'keep-heading';
    root.setAttribute('aria-labelledby', heading.id);
    this.linkNote.id = 'share-link-note';
    this.link.setAttribute('aria-describedby', this.linkNote.id);
    this.viewNote.id = 'share-view-note';
    this.viewNote.hidden = true;
    for (const b of [this.picture, this.print]) b.setAttribute('aria-describedby', this.viewNote.id);
    this.urlBox.id = 'share-url';
    this.urlBox.readOnly = true;
    this.urlBox.type = 'url';
    const urlLabel = el('label', 'field-label', 'Link to this fit');
    urlLabel.htmlFor = this.urlBox.id;
    this.urlRow.append(urlLabel, this.urlBox);
    this.urlRow.hidden = true;
    this.urlBox.addEventListener('focus', () => this.urlBox.select());
    this.status.setAttribute('role', 'status');
    this.status.dataset.testid = 'share-status';
    const row = el('div', 'action-row');
    row.append(this.link, this.picture, this.print, this.glb, this.json);
    root.append(heading, row, this.linkNote, this.urlRow, this.viewNote, this.status);
    this.link.addEventListener('click', () => handlers.onLink());
    this.picture.addEventListener('click', () => handlers.onPicture());
    this.print.addEventListener('click', () => handlers.onPrint());
    this.glb.addEventListener('click', () => handlers.onGlb());
    this.json.addEventListener('click', () => handlers.onJson());
  }

  /** Shows the actions for a fit (null: hides them). */
  setState(state: ResultActionState | null): void {
    this.root.hidden = state === null;
    if (!state) return;
    this.link.disabled = state.linkBlocked !== null;
    this.linkNote.textContent = state.linkBlocked ??
      'The link carries your body’s numbers (sex, height, weight, age and any measurements you gave) and the chair, after the “#”: browsers never send that part to a server, but anyone you give the link to can read them.';
    if (state.linkBlocked !== null) this.urlRow.hidden = true;
    this.picture.disabled = this.print.disabled = state.viewBlocked !== null;
    this.viewNote.hidden = state.viewBlocked === null;
    this.viewNote.textContent = state.viewBlocked ?? '';
  }

  /** Shows the link in a box to copy from (selected), with what happened to the clipboard. */
  showLink(url: string): void {
    this.urlBox.value = url;
    this.urlRow.hidden = false;
    this.urlBox.focus();
    this.urlBox.select();
  }

  /** A line saying what was done ("Link copied.", "Picture saved as …"). */
  say(text: string): void {
    this.status.textContent = text;
  }
}
