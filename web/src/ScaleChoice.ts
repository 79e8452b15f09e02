// The size of a chair model that does not look drawn in metres (the core's suspectScale warning: game and
// web asset packs draw furniture about 1.5x real): the choice the app asks for and the element takes as an
// attribute, and what the worker is sent for it. Never fitted as is without the shopper or the store
// saying so: "the suggested scale" (the warning's factor), "as drawn", or "the product page says the seat is
// N cm high". Pure functions (tests/unit/ScaleChoice.test.ts).
import type { ChairReport } from '../../wasm/js/chairfit.js';

/** What the worker's analyseChair and fitChair requests carry for the scale (the core's ScaleOptions). */
export interface ScaleChoice {
  /** a factor for every position, or "auto": the suspectScale warning's suggested factor */
  scale?: number | 'auto';
  /** the seat height a product page states (metres): the model is scaled to it */
  realSeatHeight_m?: number;
}

/** The real seat heights the core accepts for realSeatHeight_m (metres; it names a value outside). */
export const REAL_SEAT_HEIGHT_M: readonly [number, number] = [0.1, 1.5];

/** What the question shows: the seat as drawn and at the suggested scale. */
export interface ScaleQuestion {
  seatAsDrawn_m: number;
  suggestedFactor: number;
  seatAtSuggested_m: number;
}

/** The scale the analysis applied, when the core reports it. */
export function appliedScaleOf(report: ChairReport): { factor: number; from: string; seatHeightAsDrawn_m: number } | null {
  const s = (report as { scale?: { factor?: unknown; from?: unknown; seatHeightAsDrawn_m?: unknown } }).scale;
  if (!s || typeof s.factor !== 'number' || !Number.isFinite(s.factor) || s.factor <= 0) return null;
  return { factor: s.factor, from: typeof s.from === 'string' ? s.from : 'as-drawn', seatHeightAsDrawn_m: typeof s.seatHeightAsDrawn_m === 'number' ? s.seatHeightAsDrawn_m : NaN };
}

/** The factor the analysis applied (1: as drawn, or a core that does not report it). */
export function scaleFactorOf(report: ChairReport): number {
  return appliedScaleOf(report)?.factor ?? 1;
}

/**
 * The question to ask about a chair analysed as drawn: null when the core found its size plausible, or when
 * it was analysed at a chosen scale already.
 */
export function scaleQuestion(report: ChairReport): ScaleQuestion | null {
  const warning = report.warnings.find((w) => w.code === 'suspectScale');
  const applied = appliedScaleOf(report);
  if (!warning || (applied && applied.from !== 'as-drawn')) return null;
  const factor = warning.suggestedFactor;
  const seat = applied && Number.isFinite(applied.seatHeightAsDrawn_m) && applied.seatHeightAsDrawn_m > 0
    ? applied.seatHeightAsDrawn_m : report.seats[0]?.designParameters.seatHeight_m;
  if (typeof factor !== 'number' || !(factor > 0) || typeof seat !== 'number' || !(seat > 0)) return null;
  return { seatAsDrawn_m: seat, suggestedFactor: factor, seatAtSuggested_m: seat * factor };
}

/** The store's choice from the element's attributes (scale="auto" | a factor; real-seat-height-cm), or null. */
export function scaleChoiceFromAttributes(scale: string | null, realSeatHeightCm: string | null): ScaleChoice | null {
  const cm = realSeatHeightCm === null || realSeatHeightCm.trim() === '' ? NaN : Number(realSeatHeightCm);
  if (Number.isFinite(cm)) return { realSeatHeight_m: cm / 100 };
  const s = (scale ?? '').trim().toLowerCase();
  if (s === 'auto') return { scale: 'auto' };
  const f = s === '' ? NaN : Number(s);
  return Number.isFinite(f) ? { scale: f } : null;
}

/** The three answers to the question, as requests. */
export const SCALE_ANSWERS = {
  suggested: (): ScaleChoice => ({ scale: 'auto' }),
  asDrawn: (): ScaleChoice => ({ scale: 1 }),
  stated: (seatHeight_m: number): ScaleChoice => ({ realSeatHeight_m: seatHeight_m }),
};

/** The same choice (a question answered again the same way asks nothing of the worker). */
export function sameScaleChoice(a: ScaleChoice | null, b: ScaleChoice | null): boolean {
  return (a?.scale ?? null) === (b?.scale ?? null) && (a?.realSeatHeight_m ?? null) === (b?.realSeatHeight_m ?? null);
}
