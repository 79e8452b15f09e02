// The question about a chair model not drawn in metres, the same in the app and in <chair-fit>: the seat
// height as drawn and at the suggested scale, and three answers (the suggested scale, as drawn, the seat
// height the product page states). The answer is a ScaleChoice for the worker; nothing is fitted before.
import { REAL_SEAT_HEIGHT_M, SCALE_ANSWERS, type ScaleChoice, type ScaleQuestion } from './ScaleChoice';
import { CM_PER_INCH, parseNumber } from './units';
import type { Measures } from './words/Measures';
import type { Words } from './words/Words';

let promptCount = 0;

export class ScalePrompt {
  /** the question's box (the element gives it part="scale") */
  readonly box: HTMLElement;
  private readonly id = `scale-${++promptCount}`;

  constructor(box?: HTMLElement) {
    this.box = box ?? document.createElement('div');
    this.box.classList.add('scale');
    this.box.hidden = true;
    this.box.setAttribute('role', 'group');
  }

  /** Asks `question`; `answer` gets the choice once the shopper picks one and presses the button. */
  show(question: ScaleQuestion, words: Words, measures: Measures, answer: (choice: ScaleChoice) => void): void {
    const m = measures;
    const metric = m.units === 'metric';
    const text = document.createElement('p');
    text.id = `${this.id}-q`;
    text.textContent = words.scaleQuestion(m.length(question.seatAsDrawn_m));
    this.box.setAttribute('aria-labelledby', text.id);
    const option = (value: string, label: string, checked = false): { label: HTMLLabelElement; input: HTMLInputElement } => {
      const input = document.createElement('input');
      input.type = 'radio';
      input.name = this.id;
      input.value = value;
      input.checked = checked;
      const l = document.createElement('label');
      l.append(input, ' ', label);
      return { label: l, input };
    };
    const suggested = option('suggested', words.scaleSuggested(m.length(question.seatAtSuggested_m), m.number(question.suggestedFactor, 2, 2)), true);
    const asDrawn = option('as-drawn', words.scaleAsDrawn(m.length(question.seatAsDrawn_m)));
    const stated = option('stated', words.scaleStated);
    const height = document.createElement('input');
    height.type = 'text';
    height.inputMode = 'decimal';
    height.className = 'stated-height';
    height.setAttribute('aria-label', `${words.scaleStated} (${words.scaleStatedUnit(m.units)})`);
    height.addEventListener('focus', () => { stated.input.checked = true; });
    stated.label.append(' ', height, ` ${words.scaleStatedUnit(m.units)}`);
    const problem = document.createElement('p');
    problem.className = 'field-error';
    problem.hidden = true;
    problem.setAttribute('aria-live', 'polite');
    const apply = document.createElement('button');
    apply.type = 'button';
    apply.className = 'secondary apply';
    apply.setAttribute('part', 'button');
    apply.textContent = words.scaleApply;
    apply.addEventListener('click', () => {
      if (suggested.input.checked) { this.hide(); answer(SCALE_ANSWERS.suggested()); return; }
      if (asDrawn.input.checked) { this.hide(); answer(SCALE_ANSWERS.asDrawn()); return; }
      const x = parseNumber(height.value);
      const metres = metric ? x / 100 : x * CM_PER_INCH / 100;
      if (!Number.isFinite(metres) || metres < REAL_SEAT_HEIGHT_M[0] || metres > REAL_SEAT_HEIGHT_M[1]) {
        problem.textContent = words.scaleStatedRange(m.lengthLimit(REAL_SEAT_HEIGHT_M[0]), m.lengthLimit(REAL_SEAT_HEIGHT_M[1]));
        problem.hidden = false;
        height.setAttribute('aria-invalid', 'true');
        height.focus();
        return;
      }
      this.hide();
      answer(SCALE_ANSWERS.stated(metres));
    });
    this.box.replaceChildren(text, suggested.label, asDrawn.label, stated.label, problem, apply);
    this.box.hidden = false;
  }

  hide(): void {
    this.box.hidden = true;
    this.box.replaceChildren();
  }

  get shown(): boolean {
    return !this.box.hidden;
  }
}
