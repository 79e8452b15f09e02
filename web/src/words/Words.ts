// The message catalogue: every sentence the element says, one function per message, in each language
// chairfit speaks (en.ts, de.ts). A language is a whole `Words` object, so the compiler refuses a
// catalogue that lacks a message or gets its parameters wrong; numbers come in already formatted by
// Measures (Intl.NumberFormat: the language's decimal sign and unit spelling). The core's own messages
// (a file it cannot read, the rating's checklist sentences) are English and are shown as the core wrote them.
import type { ProgressStage } from '../protocol';
import type { Sex } from '../bodyProfile';
import type { UnitSystem } from '../units';

/** The languages with a catalogue. */
export type Lang = 'en' | 'de';
export const LANGS: readonly Lang[] = ['en', 'de'];

export interface Words {
  lang: Lang;
  // the card
  title: string;
  tryIt: string;
  trying: string;
  loadingChair: string;
  waitingForAnalyser: string;
  loadingBodyModel: string;
  seatingBody: string;
  /** the worker's progress line for a stage (the file's name where it is about one) */
  progress(stage: ProgressStage, fileName: string): string;
  /** "Seat 45.9 cm high, 45.0 cm deep, 48.0 cm wide · 3 seats." */
  seatLine(height: string, depth: string, width: string, seats: number): string;
  /** "a woman of 165.0 cm, 65.0 kg" */
  bodyDescription(sex: Sex, stature: string, mass: string): string;
  /** the line that stands for the form: "For a woman of 165.0 cm, 65.0 kg." */
  forBody(description: string): string;
  /** the summary's heading */
  howItFits(description: string): string;
  changeBody: string;
  variantLine(name: string): string;
  // the form
  yourBody: string;
  sex: string;
  female: string;
  male: string;
  height: string;
  weight: string;
  heightInCentimetres: string;
  heightFeet: string;
  heightInches: string;
  weightIn(units: UnitSystem): string;
  useImperial: string;
  useMetric: string;
  checkYourBody: string;
  heightEmpty(units: UnitSystem): string;
  heightNotNumber(units: UnitSystem): string;
  inchesRange: string;
  heightRange(low: string, high: string): string;
  weightEmpty(units: UnitSystem): string;
  weightNotNumber(units: UnitSystem): string;
  weightRange(low: string, high: string): string;
  bmiRange(mass: string, stature: string, bmi: string, low: number, high: number): string;
  // the view
  viewOf(name: string): string;
  seatedOn(body: string, chair: string): string;
  viewHelp: string;
  noWebgl(reason: string): string;
  bodyNotDrawn(reason: string): string;
  chairNotDrawn(reason: string): string;
  noChairToShow: string;
  // the results
  ratedLine(verdict: string, total: number): string;
  verdict(verdict: string): string;
  notRated: string;
  savePicture: string;
  printReport: string;
  showPressure: string;
  hidePressure: string;
  pressureLegend(top: string): string;
  // what went wrong
  noChairGiven: string;
  notAUrl(attr: string): string;
  otherSite(href: string, origin: string): string;
  bufferOtherSite(fileName: string, href: string): string;
  chairFile(fileName: string): string;
  chairResource(fileName: string, uri: string): string;
  didNotLoad(what: string, reason: string): string;
  serverAnswered(what: string, status: number): string;
  answeredWithPage(what: string): string;
  couldNotUse(name: string, reason: string): string;
  analyserDidNotStart(reason: string): string;
  bodyModelDidNotLoad(reason: string): string;
  nothingToSitOn(fileName: string, reason: string): string;
  fitDidNotWork(reason: string): string;
  nothingToTry: string;
  // the scale of a model not in metres
  scaleQuestion(seatAsDrawn: string): string;
  scaleSuggested(seatAtSuggested: string, factor: string): string;
  scaleAsDrawn(seatAsDrawn: string): string;
  scaleStated: string;
  scaleStatedUnit(units: UnitSystem): string;
  scaleApply: string;
  scaleApplied(from: 'as-drawn' | 'factor' | 'auto' | 'real-seat-height', factor: string): string;
  scaleStatedRange(low: string, high: string): string;
  scaleFirst: string;
  // the printed report
  reportTitle(chair: string): string;
  reportBody: string;
  reportChair: string;
  reportScore: string;
  reportReasons: string;
  reportPressure: string;
  reportMadeBy(date: string): string;
  reportFit: string;
  /** the rows of the report's tables: a body measure or a chair parameter by its key */
  reportRow(key: ReportRowKey): string;
  reportScoreTerms(position: string, pressure: string, support: string): string;
  pressurePeak(peak: string): string;
  noPressure: string;
  notMeasured: string;
  none: string;
}

/** The body's and the chair's numbers the report lists. */
export type ReportRowKey = 'sex' | 'stature' | 'mass' | 'popliteal' | 'thigh' | 'hips' | 'elbow' |
  'seatHeight' | 'seatDepth' | 'seatWidth' | 'seatAngle' | 'seatToBackAngle' | 'backrestTop' | 'lumbarHeight' | 'armrestHeight' | 'seats';

const catalogues = new Map<Lang, Words>();

/** Adds a language's catalogue (en.ts and de.ts add themselves). */
export function addWords(words: Words): void {
  catalogues.set(words.lang, words);
}

/** The language of a BCP 47 tag chairfit speaks ("de-CH" -> "de"); English for any other. */
export function langOf(tag: string | null | undefined): Lang {
  const primary = (tag ?? '').trim().toLowerCase().split(/[-_]/)[0];
  return (LANGS as readonly string[]).includes(primary) ? (primary as Lang) : 'en';
}

/** The catalogue for a BCP 47 tag (English when chairfit does not speak it). */
export function wordsFor(tag: string | null | undefined): Words {
  const words = catalogues.get(langOf(tag)) ?? catalogues.get('en');
  if (!words) throw new Error('chairfit words: no catalogue loaded (import words/en.ts)');
  return words;
}

/**
 * The language an element speaks: its own `lang`, the nearest ancestor's (crossing shadow roots), the
 * document's, then the browser's.
 */
export function langTagFor(el: Element): string {
  for (let n: Node | null = el; n; n = n instanceof ShadowRoot ? n.host : n.parentNode) {
    if (n instanceof Element && n.getAttribute('lang')) return n.getAttribute('lang') as string;
  }
  return (typeof navigator !== 'undefined' && navigator.language) || 'en';
}
