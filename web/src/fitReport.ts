// What a fit says, in plain words: the fitChair report (chair, avatar, pose, timings_ms) read into the
// sentences and numbers the result card shows, and the ranking of the chairs tried for one body. The
// ergonomic scores (E and its three terms, the verdict, the checklist: ergonomic_rating.h scoresJson) and
// the pressure summary are optional: they are read only when the report has them and are valid, and
// nothing stands in for them otherwise. Pure functions, no DOM (tests/unit/fitReport.test.ts).
import type { FitReport, PoseReport } from '../../wasm/js/chairfit.js';
import { formatLength, type UnitSystem } from './units';

/** One checklist item of the rating (ergonomic_rating.h ChecklistItem). */
export interface ChecklistItem {
  /** "seatHeight", "seatDepth", "seatWidth", "backrestHeight", "lumbarSupport", "armrestHeight", "seatAngle", "seatToBackAngle", "feetOnFloor", "backSupport" */
  id: string;
  /** 20 (good), 10 (fair) or -10 (poor) */
  score: number;
  body: number | null;
  chair: number | null;
  unit?: string;
  /** the target range in words, with its source */
  target: string;
  /** one plain sentence for a shopper */
  message: string;
}

/** Why the verdict is held at "fair" at most (ergonomic_rating.h VerdictLimit). */
export interface VerdictLimit {
  /** "feetDoNotReach", "notOnSeatPan" */
  id: string;
  message: string;
}

/** What the fitted pose says, as the rating read it (seated_facts.h seatedFactsJson). */
export interface SeatedFacts {
  feet: 'floor' | 'footrest' | 'seat' | 'hanging';
  /** the lowest point of the feet above the floor, metres (0 unless hanging) */
  feetAboveFloor_m: number;
  feetReachInShoes: boolean;
  legsAlongSeat: boolean;
  onSeatPan: boolean;
}

/** The ergonomic rating (paper eq. 7): every term and the total in 0-100. */
export interface FitScores {
  position: number;
  pressure: number;
  support: number;
  total: number;
  /** "excellent", "good", "fair", "poor", "bad" */
  verdict: string;
  /** why the verdict is not above fair (empty when eq. 7 stands) */
  limits: VerdictLimit[];
  /** the pose's facts behind the sentences, when the core gives them */
  seated: SeatedFacts | null;
  checklist: ChecklistItem[];
}

/** The pressure summary (kPa, m²); the per-vertex maps travel apart. */
export interface FitPressure {
  seatPeak_kPa: number;
  seatMean_kPa?: number;
  seatContact_m2?: number;
  backContact_m2?: number;
  [key: string]: unknown;
}

/** The fitChair report, with what later versions of the core add. */
export type FitResultReport = FitReport & { scores?: unknown; pressure?: unknown };

const finite = (x: unknown): x is number => typeof x === 'number' && Number.isFinite(x);
const isObject = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null;

/** The report's scores when it has them and they are whole; null otherwise (nothing is made up). */
export function scoresOf(report: FitResultReport): FitScores | null {
  const s = report.scores;
  if (!isObject(s) || !finite(s.position) || !finite(s.pressure) || !finite(s.support) || !finite(s.total) ||
    typeof s.verdict !== 'string') return null;
  const list = Array.isArray(s.checklist) ? s.checklist : [];
  const checklist = list.filter((i): i is ChecklistItem => isObject(i) && typeof i.id === 'string' && finite(i.score) &&
    typeof i.message === 'string' && i.message.trim() !== '').map((i) => ({
    id: i.id, score: i.score, message: i.message.trim(), target: typeof i.target === 'string' ? i.target : '',
    body: finite(i.body) ? i.body : null, chair: finite(i.chair) ? i.chair : null, unit: typeof i.unit === 'string' ? i.unit : undefined,
  }));
  const limits = (Array.isArray(s.limits) ? s.limits : []).filter((l): l is VerdictLimit => isObject(l) && typeof l.id === 'string' &&
    typeof l.message === 'string' && l.message.trim() !== '').map((l) => ({ id: l.id, message: l.message.trim() }));
  return { position: s.position, pressure: s.pressure, support: s.support, total: s.total, verdict: s.verdict, limits, seated: seatedOf(s.seated), checklist };
}

function seatedOf(x: unknown): SeatedFacts | null {
  if (!isObject(x) || !['floor', 'footrest', 'seat', 'hanging'].includes(x.feet as string)) return null;
  return {
    feet: x.feet as SeatedFacts['feet'], feetAboveFloor_m: finite(x.feetAboveFloor_m) ? x.feetAboveFloor_m : 0,
    feetReachInShoes: x.feetReachInShoes === true, legsAlongSeat: x.legsAlongSeat === true, onSeatPan: x.onSeatPan !== false,
  };
}

/** The report's pressure summary when it has a seat peak; null otherwise. */
export function pressureOf(report: FitResultReport): FitPressure | null {
  const p = report.pressure;
  if (!isObject(p) || !finite(p.seatPeak_kPa) || p.seatPeak_kPa < 0) return null;
  return p as FitPressure;
}

/** A checklist score as a word (the rating scores each item 20, 10 or -10). */
export function checklistGrade(score: number): 'good' | 'fair' | 'poor' {
  return score >= 20 ? 'good' : score > 0 ? 'fair' : 'poor';
}

/** The verdict with a capital, for a heading. */
export function verdictLabel(verdict: string): string {
  const v = verdict.trim();
  return v ? v.charAt(0).toUpperCase() + v.slice(1) : '';
}

export interface FitAngleRow {
  key: 'knees' | 'hips' | 'elbows' | 'trunk';
  label: string;
  /** "93°", or "93° left, 96° right" when the sides differ by 2° or more */
  value: string;
  hint: string;
}

export interface FitSupportLine {
  key: 'feet' | 'back' | 'arms';
  /** true when the body rests on that support */
  ok: boolean;
  text: string;
}

export interface FitContactRow {
  key: keyof PoseReport['contacts_m2'];
  label: string;
  cm2: number;
}

export interface FitDescription {
  angles: FitAngleRow[];
  support: FitSupportLine[];
  contacts: FitContactRow[];
  /** cautions about the fit itself (did not settle, sinks into the chair) */
  notes: string[];
  /** the core's time for the whole fit, in ms (chair, body, pose), or null */
  coreMs: number | null;
  seat: number;
}

const deg = (x: number): string => `${Math.round(x)}°`;

function pair(l: number, r: number): string {
  if (!finite(l) && !finite(r)) return '–';
  if (!finite(l) || !finite(r)) return deg(finite(l) ? l : r);
  return Math.abs(l - r) >= 2 ? `${deg(l)} left, ${deg(r)} right` : deg((l + r) / 2);
}

const CONTACTS: readonly [FitContactRow['key'], string][] = [
  ['buttocks-seat', 'Buttocks on the seat'],
  ['thighs-seat', 'Thighs on the seat'],
  ['back-backrest', 'Back on the backrest'],
  ['feet-floor', 'Feet on the floor'],
  ['forearms-armrest', 'Forearms on the armrests'],
];

/** A penetration deeper than this is mentioned on the card. */
export const DEEP_PENETRATION_M = 0.02;

/** Reads a fit report into the card's rows and sentences (lengths in `units`). */
export function describeFit(report: FitResultReport, units: UnitSystem = 'metric'): FitDescription {
  const p = report.pose;
  const a = p.angles_deg;
  const s = p.support;
  const seat = finite(p.seat) ? p.seat : 0;
  const dp = report.chair?.seats?.[seat]?.designParameters;
  const hasBack = !!dp && dp.backrestTop_m !== null && dp.backrestTop_m !== undefined;
  const hasArms = !!dp && dp.armrestHeight_m !== null && dp.armrestHeight_m !== undefined;

  const angles: FitAngleRow[] = [
    { key: 'knees', label: 'Knees', value: pair(a.l_knee, a.r_knee), hint: 'bent from straight; 90° is a right angle' },
    { key: 'hips', label: 'Hips', value: pair(a.l_hipFlexion, a.r_hipFlexion), hint: 'thighs raised from standing' },
    { key: 'elbows', label: 'Elbows', value: pair(a.l_elbow, a.r_elbow), hint: 'bent from straight' },
    { key: 'trunk', label: 'Trunk', value: finite(a.trunkRecline) ? `${deg(Math.abs(a.trunkRecline))} ${a.trunkRecline >= 0 ? 'back' : 'forward'}` : '–', hint: 'leaning from upright' },
  ];

  const support: FitSupportLine[] = [];
  const seated = scoresOf(report)?.seated ?? null;
  if (s.feetOnFootrest) support.push({ key: 'feet', ok: true, text: 'Your feet rest on the footrest.' });
  else if (s.feetOnFloor) support.push({ key: 'feet', ok: true, text: 'Your feet rest on the floor.' });
  else if (seated?.feet === 'seat') support.push({ key: 'feet', ok: true, text: 'Your legs lie along the seat.' });
  else support.push({ key: 'feet', ok: false, text: 'Your feet do not reach the floor.' });
  if (s.backOnBackrest) support.push({ key: 'back', ok: true, text: 'Your back rests on the backrest.' });
  else support.push({ key: 'back', ok: false, text: hasBack ? 'Your back does not reach the backrest.' : 'There is no backrest to lean on.' });
  if (s.forearmsOnArmrests) support.push({ key: 'arms', ok: true, text: 'Your forearms rest on the armrests.' });
  else if (s.handsOnThighs) support.push({ key: 'arms', ok: false, text: hasArms ? 'Your forearms do not reach the armrests: your hands rest on your thighs.' : 'There are no armrests: your hands rest on your thighs.' });
  else support.push({ key: 'arms', ok: false, text: hasArms ? 'Your forearms do not rest on the armrests.' : 'There are no armrests.' });

  const contacts = CONTACTS.map(([key, label]) => ({ key, label, cm2: finite(p.contacts_m2?.[key]) ? p.contacts_m2[key] * 1e4 : 0 }));

  const notes: string[] = [];
  if (p.converged === false) notes.push('The pose search stopped before it settled, so this pose may be rough.');
  if (finite(p.maxPenetration_m) && p.maxPenetration_m > DEEP_PENETRATION_M) {
    notes.push(`The body sinks up to ${formatLength(p.maxPenetration_m, units)} into the chair somewhere: the picture is less exact there.`);
  }
  const t = report.timings_ms ?? {};
  const coreMs = finite(t.all) ? t.all : finite(t.total) ? t.total : null;
  return { angles, support, contacts, notes, coreMs, seat };
}

/** One line for the comparison list: "feet on the floor · back on the backrest · knees 93°". */
export function fitSummary(report: FitResultReport): string {
  const s = report.pose.support;
  const seated = scoresOf(report)?.seated ?? null;
  const feet = s.feetOnFootrest ? 'feet on the footrest' : s.feetOnFloor ? 'feet on the floor' : seated?.feet === 'seat' ? 'legs along the seat' : 'feet off the floor';
  const back = s.backOnBackrest ? 'back on the backrest' : 'back unsupported';
  const arms = s.forearmsOnArmrests ? 'forearms on the armrests' : null;
  const knees = report.pose.angles_deg;
  return [feet, back, arms, `knees ${pair(knees.l_knee, knees.r_knee)}`].filter(Boolean).join(' · ');
}

/** A chair tried for a body, as the comparison list needs it. */
export interface TriedChair {
  chairKey: string;
  report: FitResultReport;
  /** when it was tried (a counter or a time): the order without scores, newest first */
  order: number;
}

/**
 * The chairs tried, best first: by scores.total where the reports have it (then the newest first); chairs
 * without scores after those with, newest first. Returns a new array.
 */
export function rankTried<T extends TriedChair>(tried: readonly T[]): T[] {
  return [...tried].sort((x, y) => {
    const sx = scoresOf(x.report), sy = scoresOf(y.report);
    if (sx && sy && sx.total !== sy.total) return sy.total - sx.total;
    if (sx && !sy) return -1;
    if (!sx && sy) return 1;
    return y.order - x.order;
  });
}

/**
 * The main issue of a rated fit: why the verdict is held at fair, when it is; otherwise the sentence of the
 * checklist item that scored lowest, when it scored below "good" (as `chairfit rank` prints it); null
 * without scores or when every item is good.
 */
export function mainIssue(report: FitResultReport): string | null {
  const s = scoresOf(report);
  if (!s) return null;
  if (s.limits.length > 0) return s.limits[0].message;
  if (s.checklist.length === 0) return null;
  const worst = [...s.checklist].sort((a, b) => a.score - b.score)[0];
  return worst.score < 20 ? worst.message : null;
}

/** What a fit without scores says at a glance: the family table's columns. */
export interface FitFacts {
  feet: 'floor' | 'footrest' | 'off';
  backSupported: boolean;
  forearmsSupported: boolean;
  /** the mean knee angle in degrees (bent from straight), NaN when absent */
  knee_deg: number;
  /** "93°", or "93° left, 96° right" */
  knees: string;
}

export function fitFacts(report: FitReport): FitFacts {
  const s = report.pose.support;
  const a = report.pose.angles_deg;
  const knees = [a.l_knee, a.r_knee].filter(finite);
  return {
    feet: s.feetOnFootrest ? 'footrest' : s.feetOnFloor ? 'floor' : 'off',
    backSupported: !!s.backOnBackrest,
    forearmsSupported: !!s.forearmsOnArmrests,
    knee_deg: knees.length ? knees.reduce((x, y) => x + y, 0) / knees.length : NaN,
    knees: pair(a.l_knee, a.r_knee),
  };
}

/** How a list of fits was put in order. */
export type FitOrder = 'score' | 'support';

/** The order rankFits uses when the fits have no scores, in words for the page. */
export const SUPPORT_ORDER_TEXT = 'The fits carry no scores yet, so the chairs are ordered by how you sit: first by how many of your feet, back and forearms are supported, then by knees nearest a right angle.';

/**
 * Fits best first. With scores (every fit rated): by E, highest first. Otherwise by what the pose says,
 * no score made up: the number of supports (feet on the floor or a footrest, back on the backrest,
 * forearms on the armrests), most first, then the knee angle nearest 90°. Fits with scores come before
 * fits without. Ties keep the given order. Returns a new array and the order used.
 */
export function rankFits<T extends { report: FitResultReport }>(fits: readonly T[]): { ranked: T[]; by: FitOrder } {
  const supports = (r: FitReport): number => {
    const f = fitFacts(r);
    return (f.feet !== 'off' ? 1 : 0) + (f.backSupported ? 1 : 0) + (f.forearmsSupported ? 1 : 0);
  };
  const kneeGap = (r: FitReport): number => {
    const k = fitFacts(r).knee_deg;
    return Number.isFinite(k) ? Math.abs(k - 90) : Infinity;
  };
  const indexed = fits.map((f, i) => ({ f, i, s: scoresOf(f.report) }));
  indexed.sort((x, y) => {
    if (x.s && y.s) return y.s.total - x.s.total || x.i - y.i;
    if (x.s) return -1;
    if (y.s) return 1;
    return supports(y.f.report) - supports(x.f.report) || kneeGap(x.f.report) - kneeGap(y.f.report) || x.i - y.i;
  });
  const by: FitOrder = fits.length > 0 && indexed.every((x) => x.s) ? 'score' : 'support';
  return { ranked: indexed.map((x) => x.f), by };
}
