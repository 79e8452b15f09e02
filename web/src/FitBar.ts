// "Try it": the button that seats the current body on the chair shown, the seat to sit on (sofas and
// benches have several), and while the fit runs an indeterminate progress bar with the stage in words and
// a Cancel button. Sits above the 3D view; the fit itself runs in the worker, so the page stays responsive.

import { el } from './dom';

export interface FitBarHandlers {
  onTry(seat: number): void;
  onCancel(): void;
}

export class FitBar {
  readonly button: HTMLButtonElement;
  private readonly cancelButton: HTMLButtonElement;
  private readonly seatWrap: HTMLElement;
  private readonly seatSelect: HTMLSelectElement;
  private readonly target: HTMLElement;
  private readonly progress: HTMLElement;
  private readonly stage: HTMLElement;
  private readonly note: HTMLElement;
  private running = false;
  private enabled = false;

  constructor(root: HTMLElement, private readonly handlers: FitBarHandlers) {
    root.classList.add('fit-bar');
    this.button = el('button', 'button primary try-button', 'Try it');
    this.button.type = 'button';
    this.button.id = 'try-it';
    this.target = el('p', 'fit-target');
    this.target.id = 'try-it-target';
    this.button.setAttribute('aria-describedby', this.target.id);

    this.seatWrap = el('div', 'fit-seat');
    const seatLabel = el('label', 'field-label', 'Seat');
    seatLabel.htmlFor = 'fit-seat';
    this.seatSelect = el('select', 'select');
    this.seatSelect.id = 'fit-seat';
    this.seatWrap.append(seatLabel, this.seatSelect);
    this.seatWrap.hidden = true;

    this.progress = el('div', 'fit-progress');
    this.progress.hidden = true;
    const bar = el('div', 'progress-track');
    bar.setAttribute('role', 'progressbar');
    bar.setAttribute('aria-label', 'Fitting the body to the chair');
    bar.appendChild(el('div', 'progress-indicator'));
    this.stage = el('p', 'fit-stage');
    this.stage.id = 'fit-stage';
    this.stage.setAttribute('role', 'status');
    this.stage.setAttribute('aria-live', 'polite');
    bar.setAttribute('aria-describedby', this.stage.id);
    this.cancelButton = el('button', 'button small-button', 'Cancel');
    this.cancelButton.type = 'button';
    this.cancelButton.id = 'fit-cancel';
    this.cancelButton.setAttribute('aria-label', 'Cancel the fit');
    const progressRow = el('div', 'fit-progress-row');
    progressRow.append(bar, this.cancelButton);
    this.progress.append(progressRow, this.stage);

    this.note = el('p', 'fit-note');
    this.note.setAttribute('role', 'status');
    this.note.dataset.testid = 'fit-note';
    const main = el('div', 'fit-bar-main');
    main.append(this.button, this.seatWrap, this.target);
    root.append(main, this.progress, this.note);

    this.button.addEventListener('click', () => {
      if (!this.running && this.enabled) this.handlers.onTry(this.seat);
    });
    this.cancelButton.addEventListener('click', () => this.handlers.onCancel());
    this.setTarget(null, null, 0, 'Waiting for the chair…');
  }

  /** The seat chosen (0 when the chair has one). */
  get seat(): number {
    const n = Number(this.seatSelect.value);
    return Number.isInteger(n) && n >= 0 ? n : 0;
  }

  /**
   * What Try it would fit: the body's and the chair's names, the chair's seat count (a choice from 2), and
   * `blocked`, a reason the button cannot be used yet (e.g. the chair is still being read), or null.
   */
  setTarget(body: string | null, chair: string | null, seats: number, blocked: string | null): void {
    const keep = this.seat;
    if (seats !== this.seatSelect.options.length) {
      this.seatSelect.replaceChildren(...Array.from({ length: seats }, (_, i) => {
        const o = el('option', undefined, `Seat ${i + 1} of ${seats}`);
        o.value = String(i);
        return o;
      }));
      this.seatSelect.value = String(keep < seats ? keep : 0);
    }
    this.seatWrap.hidden = seats < 2;
    this.enabled = blocked === null && !!body && !!chair;
    this.button.disabled = !this.enabled || this.running;
    this.target.textContent = blocked ?? (body && chair ? `Seats ${body} on ${chair}.` : '');
  }

  /** Chooses a seat (e.g. the one of a result shown again). */
  selectSeat(seat: number): void {
    if (seat < this.seatSelect.options.length) this.seatSelect.value = String(seat);
  }

  /** A short line under the bar ("Fit cancelled."); '' clears it. */
  setNote(text: string): void {
    this.note.textContent = text;
  }

  /** Shows the fit running, with the stage in words. */
  setRunning(stage: string): void {
    this.setNote('');
    this.running = true;
    this.button.disabled = true;
    this.seatSelect.disabled = true;
    this.button.setAttribute('aria-busy', 'true');
    this.progress.hidden = false;
    this.setStage(stage);
  }

  setStage(stage: string): void {
    this.stage.textContent = stage;
    this.progress.querySelector('[role="progressbar"]')?.setAttribute('aria-valuetext', stage);
  }

  /** Back to idle (done, failed or cancelled); focus goes back to Try it when it was on Cancel. */
  setIdle(): void {
    const hadFocus = document.activeElement === this.cancelButton;
    this.running = false;
    this.progress.hidden = true;
    this.stage.textContent = '';
    this.button.removeAttribute('aria-busy');
    this.seatSelect.disabled = false;
    this.button.disabled = !this.enabled;
    if (hadFocus) this.button.focus();
  }
}
