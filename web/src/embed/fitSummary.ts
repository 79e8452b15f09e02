// A fit in plain words for the embed (a few sentences: the seat against the sitter's own measurements, what
// the body rests on, and the core's verdict with the reason it is held at fair, when the report is rated),
// and the detail of the `score` event. Facts the core measured, no rating of its own: the feet and the legs
// along a chaise are said from the core's seated facts (report.scores.seated) when it has them, and the
// event's `scores` is the core's report.scores when it has one, else null.
import type { BodyParams, DesignParameters, PoseReport } from '../../../wasm/js/chairfit.js';
import { formatLength, formatMass, type UnitSystem } from '../units';
import type { FitResultReport } from '../fitReport';

/** `event.detail` of the `score` event <chair-fit> dispatches when a fit finishes. */
export interface ScoreDetail {
  chair: {
    /** the chair attribute, resolved against the page */
    url: string;
    file: string;
    /** the seat sat on (0-based) and how many the chair has */
    seat: number;
    seatCount: number;
    designParameters: DesignParameters | null;
  };
  body: { sex: BodyParams['sex']; stature_m: number; mass_kg: number };
  /** the fitted pose: the 18 joints (chair coordinates, metres), joint angles, supports, contact areas */
  pose: Pick<PoseReport, 'joints' | 'angles_deg' | 'support' | 'contacts_m2' | 'converged' | 'seat' | 'maxPenetration_m'>;
  /** the core's ergonomic scores (report.scores) when the report has them, otherwise null */
  scores: Record<string, unknown> | null;
  /** the sentences shown in the element */
  summary: string[];
  /** time the worker spent on the fit */
  elapsed_ms: number;
}

const num = (x: unknown): number | null => (typeof x === 'number' && Number.isFinite(x) ? x : null);

/** Within this the seat and the body "match" (metres). */
const SAME_M = 0.01;

/** A difference said as "3.0 cm higher than" / "about the same as" (words for above and below). */
function compare(value: number, reference: number, more: string, less: string, units: UnitSystem): string {
  const d = value - reference;
  if (Math.abs(d) < SAME_M) return 'about the same as';
  return `${formatLength(Math.abs(d), units)} ${d > 0 ? more : less} than`;
}

/** What the core's rating says of the pose and the verdict, when the report has scores. */
interface RatingWords {
  verdict: string;
  total: number;
  limits: string[];
  feet: 'floor' | 'footrest' | 'seat' | 'hanging' | null;
  feetAboveFloor_m: number;
  legsAlongSeat: boolean;
}

function ratingWords(report: FitResultReport): RatingWords | null {
  const s = (report as { scores?: unknown }).scores;
  if (typeof s !== 'object' || s === null) return null;
  const r = s as Record<string, unknown>;
  if (typeof r.verdict !== 'string' || num(r.total) === null) return null;
  const seated = typeof r.seated === 'object' && r.seated !== null ? (r.seated as Record<string, unknown>) : {};
  const feet = ['floor', 'footrest', 'seat', 'hanging'].includes(seated.feet as string) ? (seated.feet as RatingWords['feet']) : null;
  const limits = Array.isArray(r.limits) ? r.limits.map((l) => (l as { message?: unknown })?.message).filter((m): m is string => typeof m === 'string') : [];
  return { verdict: r.verdict, total: num(r.total) as number, limits, feet, feetAboveFloor_m: num(seated.feetAboveFloor_m) ?? 0, legsAlongSeat: seated.legsAlongSeat === true };
}

/** The feet in one sentence: from the rating's facts when the report has them, else from the pose's flags. */
function feetSentence(s: PoseReport['support'], rated: RatingWords | null, units: UnitSystem): string {
  if (s.feetOnFootrest) return 'Your feet rest on the footrest.';
  if (s.feetOnFloor) return 'Your feet rest on the floor.';
  if (rated?.feet === 'seat') return 'Your legs lie along the seat.';
  if (rated?.feet === 'hanging' && rated.feetAboveFloor_m > 0) return `Your feet hang ${formatLength(rated.feetAboveFloor_m, units)} above the floor.`;
  return 'Your feet do not rest flat on the floor.';
}

/** The fit in a few sentences, in the given units: the verdict (when rated), the seat against the body, what it rests on. */
export function describeFit(report: FitResultReport, units: UnitSystem): string[] {
  const lines: string[] = [];
  const rated = ratingWords(report);
  const pose = report.pose;
  const seat = report.chair.seats[pose.seat] ?? report.chair.seats[0];
  const p = seat?.designParameters;
  const a = report.avatar.anthropometry;
  const popliteal = num(a.poplitealHeight_m), thigh = num(a.buttockPoplitealLength_m), hips = num(a.hipBreadthSitting_m);
  if (report.chair.seatCount > 1) lines.push(`Seated on seat ${pose.seat + 1} of ${report.chair.seatCount}.`);
  if (p && popliteal !== null) {
    lines.push(`The seat is ${formatLength(p.seatHeight_m, units)} high at the front, ${compare(p.seatHeight_m, popliteal, 'higher', 'lower', units)} the backs of your knees (${formatLength(popliteal, units)} seated).`);
  }
  const s = pose.support;
  lines.push(feetSentence(s, rated, units));
  if (p && thigh !== null && !rated?.legsAlongSeat) {
    lines.push(`The seat is ${formatLength(p.seatDepth_m, units)} deep, ${compare(p.seatDepth_m, thigh, 'longer', 'shorter', units)} your thighs (${formatLength(thigh, units)}, buttocks to the back of the knee).`);
  }
  if (p && hips !== null) {
    const room = p.seatWidth_m - hips;
    lines.push(room >= 0
      ? `The seat is ${formatLength(p.seatWidth_m, units)} wide: ${formatLength(room, units)} wider than your hips seated.`
      : `The seat is ${formatLength(p.seatWidth_m, units)} wide: ${formatLength(-room, units)} narrower than your hips seated.`);
  }
  const hasBack = report.chair.parts.back > 0 || (p?.backrestTop_m ?? null) !== null;
  if (s.backOnBackrest) lines.push(`Your back rests on the backrest, reclined ${Math.round(pose.angles_deg.trunkRecline)}° from upright.`);
  else lines.push(hasBack ? 'Your back does not reach the backrest.' : 'The chair has no backrest.');
  if (s.forearmsOnArmrests) lines.push('Your forearms rest on the armrests.');
  else if (s.handsOnThighs) lines.push(p?.armrestHeight_m != null ? 'Your forearms do not reach the armrests; your hands rest on your thighs.' : 'Your hands rest on your thighs.');
  if (!pose.converged) lines.push('The fit did not fully settle, so the pose is approximate.');
  if (rated) lines.push(`Rated ${rated.verdict}, ${Math.round(rated.total)} of 100.`, ...rated.limits);
  return lines;
}

/** The body a fit was made for, in a few words: "a woman of 165.0 cm, 62.0 kg". */
export function describeBody(params: Pick<BodyParams, 'sex' | 'stature_m' | 'mass_kg'>, units: UnitSystem): string {
  return `${params.sex === 'female' ? 'a woman' : 'a man'} of ${formatLength(params.stature_m, units)}, ${formatMass(params.mass_kg, units)}`;
}

/** The `score` event's detail for a finished fit. */
export function scoreDetail(report: FitResultReport, url: string, params: BodyParams, summary: string[], elapsed_ms: number): ScoreDetail {
  const pose = report.pose;
  const seat = report.chair.seats[pose.seat] ?? null;
  const a = report.avatar.anthropometry;
  const measured = (k: string, given: number): number => num(a[k]) ?? given;
  const scores = typeof report.scores === 'object' && report.scores !== null ? (report.scores as Record<string, unknown>) : null;
  return {
    chair: { url, file: report.chair.file, seat: pose.seat, seatCount: report.chair.seatCount, designParameters: seat?.designParameters ?? null },
    body: { sex: params.sex, stature_m: measured('stature_m', params.stature_m), mass_kg: measured('mass_kg', params.mass_kg) },
    pose: {
      joints: pose.joints, angles_deg: pose.angles_deg, support: pose.support, contacts_m2: pose.contacts_m2,
      converged: pose.converged, seat: pose.seat, maxPenetration_m: pose.maxPenetration_m,
    },
    scores,
    summary,
    elapsed_ms,
  };
}
