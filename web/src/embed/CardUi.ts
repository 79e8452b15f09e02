// The nodes of a <chair-fit> card inside its shadow root, each with the ::part name a page styles it by
// (elementSpec.ts lists them): the title, the 3D view with its poster and note, the chair's line, the size
// question, the body's form or line, Try it and the status, the error, and the summary with its score and
// buttons. Only the building and the words; what they show is the element's business.
import { h } from '../dom';
import type { Words } from '../words/Words';

const withPart = <T extends HTMLElement>(node: T, part: string): T => {
  node.setAttribute('part', part);
  return node;
};

export class CardUi {
  readonly root: HTMLElement;
  readonly titleText: HTMLElement;
  readonly view: HTMLElement;
  readonly poster: HTMLImageElement;
  readonly viewNote: HTMLElement;
  readonly chairLine: HTMLElement;
  readonly scaleBox: HTMLElement;
  readonly bodyLine: HTMLElement;
  readonly bodyText: HTMLElement;
  readonly changeBody: HTMLButtonElement;
  readonly tryButton: HTMLButtonElement;
  readonly status: HTMLElement;
  readonly error: HTMLElement;
  readonly summary: HTMLElement;
  readonly summaryHeading: HTMLElement;
  readonly scoreLine: HTMLElement;
  readonly summaryList: HTMLElement;
  readonly pressureButton: HTMLButtonElement;
  readonly pressureLegend: HTMLElement;
  readonly saveButton: HTMLButtonElement;
  readonly printButton: HTMLButtonElement;

  /** Builds the card; `form` is the body form's fieldset, placed under the chair's line. */
  constructor(form: HTMLElement) {
    this.titleText = h('strong', {});
    this.poster = withPart(h('img', { class: 'poster', alt: '', hidden: true }), 'poster');
    this.poster.decoding = 'async';
    this.viewNote = h('p', { class: 'view-note', hidden: true });
    this.view = withPart(h('div', { class: 'view' }, this.poster, this.viewNote), 'view');
    this.chairLine = withPart(h('p', { class: 'chair-line' }), 'chair-line');
    this.scaleBox = withPart(h('div', { class: 'scale', hidden: true }), 'scale');
    this.bodyText = h('span', { class: 'body-text' });
    this.changeBody = withPart(h('button', { type: 'button', class: 'link change', hidden: true }), 'button');
    this.bodyLine = withPart(h('p', { class: 'body-line', hidden: true }, this.bodyText, ' ', this.changeBody), 'body-line');
    this.tryButton = withPart(h('button', { class: 'try', type: 'button' }), 'try-button');
    this.status = withPart(h('p', { class: 'status' }), 'status');
    this.status.setAttribute('role', 'status');
    this.error = withPart(h('p', { class: 'error', hidden: true }), 'error');
    this.error.setAttribute('role', 'alert');
    this.summaryHeading = h('h3', {});
    this.scoreLine = withPart(h('p', { class: 'score', hidden: true }), 'score');
    this.summaryList = h('ul', {});
    this.pressureButton = withPart(h('button', { type: 'button', class: 'secondary pressure', hidden: true }), 'button');
    this.pressureButton.setAttribute('aria-pressed', 'false');
    this.pressureLegend = h('p', { class: 'legend', hidden: true });
    this.saveButton = withPart(h('button', { type: 'button', class: 'secondary save' }), 'button');
    this.printButton = withPart(h('button', { type: 'button', class: 'secondary print' }), 'button');
    this.summary = withPart(h('section', { class: 'summary', hidden: true }, this.summaryHeading, this.scoreLine, this.summaryList,
      this.pressureLegend, h('div', { class: 'result-actions' }, this.pressureButton, this.saveButton, this.printButton)), 'summary');
    this.summary.setAttribute('aria-live', 'polite');
    this.root = withPart(h('div', { class: 'cf' },
      withPart(h('p', { class: 'title' }, this.titleText, h('span', { class: 'brand', textContent: 'chairfit' })), 'title'),
      this.view, this.chairLine, this.scaleBox, form, this.bodyLine,
      h('div', { class: 'actions' }, this.tryButton, this.status), this.error, this.summary), 'root');
  }

  /** The words that do not depend on what is shown. */
  setWords(w: Words): void {
    this.titleText.textContent = w.title;
    this.changeBody.textContent = w.changeBody;
    this.saveButton.textContent = w.savePicture;
    this.printButton.textContent = w.printReport;
    if (!this.pressureButton.textContent) this.pressureButton.textContent = w.showPressure;
  }

  /** A note over the view (null hides it). */
  note(text: string | null): void {
    this.viewNote.hidden = text === null;
    this.viewNote.textContent = text ?? '';
  }
}
