// <chair-fit-body>: the page's one "Your body" bar. A shop with many <chair-fit> cards (a category page)
// puts it once, above the products; the cards then show one line ("For a woman of 165.0 cm, 65.0 kg.")
// instead of a form each, and a change in the bar reaches every card at once (and the page's other tabs,
// through PageBody's `storage` listener). It dispatches `change` (bubbles) with the body in metres and kg.
import type { BodyParams } from '../../../wasm/js/chairfit.js';
import { bodyParamsOf } from '../bodyProfile';
import { Measures } from '../words/Measures';
import { langTagFor, wordsFor } from '../words/Words';
import '../words/de';
import '../words/en';
import css from './embed.css?inline';
import { CHAIR_FIT_BODY, reflectAttributes } from './elementSpec';
import { EmbedBodyForm } from './EmbedBodyForm';
import { PageBody } from './PageBody';

export interface ChairFitBodyElement {
  units: 'metric' | 'imperial' | null;
}

export class ChairFitBodyElement extends HTMLElement {
  static readonly observedAttributes = CHAIR_FIT_BODY.attributes.map((a) => a.name);

  private readonly form: EmbedBodyForm;
  private readonly frame: HTMLElement;
  private unsubscribe: (() => void) | null = null;
  private last: BodyParams | null = null;

  constructor() {
    super();
    const shadow = this.attachShadow({ mode: 'open' });
    this.form = new EmbedBodyForm(shadow, { submit: () => {} });
    this.frame = document.createElement('div');
    this.frame.className = 'cf body-bar';
    this.frame.setAttribute('part', 'bar');
    this.frame.append(this.form.fieldset);
    const style = document.createElement('style');
    style.textContent = css;
    shadow.append(style, this.frame);
  }

  /** The body the bar holds (metres, kilograms). */
  get value(): BodyParams {
    return bodyParamsOf(PageBody.shared().values);
  }

  connectedCallback(): void {
    const body = PageBody.shared();
    this.unsubscribe = body.subscribe(() => this.changed());
    body.addBar(this);
    this.render();
    this.last = this.value;
  }

  disconnectedCallback(): void {
    this.unsubscribe?.();
    this.unsubscribe = null;
    PageBody.shared().removeBar(this);
  }

  attributeChangedCallback(): void {
    if (this.isConnected) this.render();
  }

  /** Focuses the bar's first field (a card's "Change" button). */
  focusFirst(): void {
    this.form.focus();
  }

  private unitsNow(): 'metric' | 'imperial' {
    const u = this.getAttribute('units');
    return u === 'metric' || u === 'imperial' ? u : PageBody.shared().units;
  }

  private render(): void {
    const tag = langTagFor(this);
    this.form.render(wordsFor(tag), new Measures(tag, this.unitsNow()), this.getAttribute('units') === null);
    this.form.fieldset.hidden = false;
  }

  /** The page's body changed: the fields again unless the shopper is typing in them; `change` when the numbers did. */
  private changed(): void {
    if (this.unitsNow() !== this.form.unitsShown) this.render();
    else this.form.refresh();
    const now = this.value;
    const before = this.last;
    this.last = now;
    if (before && before.sex === now.sex && before.stature_m === now.stature_m && before.mass_kg === now.mass_kg) return;
    this.dispatchEvent(new CustomEvent<BodyParams>('change', { detail: now, bubbles: true }));
  }
}

reflectAttributes(ChairFitBodyElement.prototype, CHAIR_FIT_BODY);
