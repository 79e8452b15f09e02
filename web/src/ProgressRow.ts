// A progress bar with its stage in words and a Cancel button, for the long jobs beside "Try it" (the saved
// bodies compared, the catalogue ranked, a design suggested): determinate ("2 of 5") or indeterminate
// (one long call in the worker, with the seconds counted), hidden when idle.

import { el } from './dom';

/** A list of names in words: "A", "A and B", "A, B and C". */
export function namesText(names: readonly string[]): string {
  return names.length <= 1 ? (names[0] ?? '') : `${names.slice(0, -1).join(', ')} and ${names[names.length - 1]}`;
}

/**
 * The line of a job spread over several workers: what runs now and the count started so far, e.g.
 * `${verb} Office chair and Armchair (4 of 10)…`; `started` null keeps the count said before.
 */
export class PooledProgressText {
  private started = 0;
  constructor(private readonly verb: string) {}
  text(running: readonly string[], total: number, started: number | null): string {
    if (started !== null) this.started = started;
    return running.length > 0 ? `${this.verb} ${namesText(running)} (${this.started} of ${total})…` : `Starting (0 of ${total})…`;
  }
}

export class ProgressRow {
  readonly root: HTMLElement;
  readonly cancelButton: HTMLButtonElement;
  private readonly bar: HTMLElement;
  private readonly fill: HTMLElement;
  private readonly stage: HTMLElement;
  /** the seconds counted while waiting: beside the stage, not read out every second */
  private readonly elapsed: HTMLElement;
  private timer: ReturnType<typeof setInterval> | null = null;

  /** `id` prefixes the element ids; `what` names the job for the bar and the Cancel button ("comparing your bodies"). */
  constructor(id: string, what: string, onCancel: () => void) {
    this.root = el('div', 'job-progress');
    this.root.hidden = true;
    this.bar = el('div', 'progress-track');
    this.bar.setAttribute('role', 'progressbar');
    this.bar.setAttribute('aria-label', what.charAt(0).toUpperCase() + what.slice(1));
    this.fill = el('div', 'progress-indicator');
    this.bar.appendChild(this.fill);
    this.stage = el('p', 'fit-stage');
    this.stage.id = `${id}-stage`;
    this.stage.setAttribute('role', 'status');
    this.stage.setAttribute('aria-live', 'polite');
    this.bar.setAttribute('aria-describedby', this.stage.id);
    this.elapsed = el('span', 'job-elapsed');
    this.elapsed.setAttribute('aria-hidden', 'true');
    this.cancelButton = el('button', 'button small-button', 'Cancel');
    this.cancelButton.type = 'button';
    this.cancelButton.id = `${id}-cancel`;
    this.cancelButton.setAttribute('aria-label', `Cancel ${what}`);
    this.cancelButton.addEventListener('click', onCancel);
    const row = el('div', 'fit-progress-row');
    row.append(this.bar, this.cancelButton);
    const line = el('div', 'job-stage-line');
    line.append(this.stage, this.elapsed);
    this.root.append(row, line);
  }

  get running(): boolean {
    return !this.root.hidden;
  }

  /** Shows `done` of `total` steps done (determinate) with the stage in words. */
  step(done: number, total: number, text: string): void {
    this.stopTimer();
    this.root.hidden = false;
    this.fill.classList.add('determinate');
    this.fill.style.width = `${total > 0 ? Math.round((done / total) * 100) : 0}%`;
    this.bar.setAttribute('aria-valuemin', '0');
    this.bar.setAttribute('aria-valuemax', String(total));
    this.bar.setAttribute('aria-valuenow', String(done));
    this.setText(text);
  }

  /** Shows an indeterminate bar with `text` and the seconds since now ("… 3 s"). */
  wait(text: string): void {
    this.stopTimer();
    this.root.hidden = false;
    this.fill.classList.remove('determinate');
    this.fill.style.width = '';
    for (const a of ['aria-valuemin', 'aria-valuemax', 'aria-valuenow']) this.bar.removeAttribute(a);
    const t0 = performance.now();
    this.setText(text);
    this.timer = setInterval(() => {
      this.elapsed.textContent = `${Math.round((performance.now() - t0) / 1000)} s`;
    }, 1000);
  }

  /** Hides the bar; focus goes to `focusAfter` when it was on Cancel. */
  stop(focusAfter?: HTMLElement): void {
    const hadFocus = document.activeElement === this.cancelButton;
    this.stopTimer();
    this.root.hidden = true;
    this.stage.textContent = '';
    if (hadFocus) focusAfter?.focus();
  }

  private setText(text: string): void {
    this.stage.textContent = text;
    this.bar.setAttribute('aria-valuetext', text);
  }

  private stopTimer(): void {
    if (this.timer !== null) clearInterval(this.timer);
    this.timer = null;
    this.elapsed.textContent = '';
  }
}
