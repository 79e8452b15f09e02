// Rankings: one body on many chairs (a shopper's catalogue) or many bodies on one chair (a family), best
// first. A chair or body that cannot be fitted (no seat, a broken file) is ranked last with its reason
// instead of stopping the ranking.
import { checkBody } from './jobs.js';
import { inputError } from './errors.js';

/** One line of a ranking: what a shopper compares. */
export function rankRow(name, report) {
  const s = report.scores;
  const worst = s ? [...s.checklist].sort((a, b) => a.score - b.score)[0] : null;
  return {
    name, total: s ? s.total : null, verdict: s ? s.verdict : null,
    position: s ? s.position : null, pressure: s ? s.pressure : null, support: s ? s.support : null,
    seatPeak_kPa: report.pressure ? report.pressure.seatPeak_kPa : null,
    worstIssue: s?.limits?.length ? s.limits[0].message : worst && worst.score < 20 ? worst.message : null,
  };
}

/** The row of a pair that could not be fitted: no scores, the reason as its issue. */
export function failedRow(name, error) {
  return { name, total: null, verdict: null, position: null, pressure: null, support: null, seatPeak_kPa: null,
    worstIssue: null, error: { code: error.code, message: error.message } };
}

/** Rows sorted best first (unrated rows last, in their given order), numbered from 1. */
export function sortRanking(rows) {
  const sorted = rows.map((r, i) => ({ r, i })).sort((a, b) => (b.r.total ?? -1) - (a.r.total ?? -1) || a.i - b.i).map((x) => x.r);
  sorted.forEach((r, i) => { r.rank = i + 1; });
  return sorted;
}

async function rowOf(session, name, request) {
  try {
    const { report } = await session.fitRequest(request);
    return rankRow(name, report);
  } catch (e) {
    return failedRow(name, e);
  }
}

/** One body ({body} or {avatar: {file, stature_m}}) on each chair: rows best first. */
export async function rankChairs(session, { chairs, body = null, avatar = null, options = {} }) {
  const rows = [];
  for (const chair of chairs) rows.push(await rowOf(session, chair, { chair, body, avatar, options }));
  return sortRanking(rows);
}

/**
 * The members of a family.json ([{name, sex, stature_cm, mass_kg, age?} | {name, avatar, stature_cm?}])
 * as requests' bodies, checked: [{name, body} | {name, avatar}].
 */
export function familyMembers(family, source) {
  const members = Array.isArray(family) ? family : family?.members;
  if (!Array.isArray(members) || members.length === 0) throw inputError('invalid-input', `rank: ${source}: give a list of people`);
  return members.map((m, i) => {
    const name = String(m?.name ?? `person ${i + 1}`);
    if (m?.avatar) return { name, avatar: { file: String(m.avatar), stature_m: m.stature_cm ? Number(m.stature_cm) / 100 : 0 } };
    if (!['female', 'male'].includes(m?.sex)) throw inputError('invalid-input', `rank: ${name}: "sex" must be "female" or "male"`);
    const st = Number(m.stature_cm), ma = Number(m.mass_kg);
    if (!(st > 0) || !(ma > 0)) throw inputError('invalid-input', `rank: ${name}: give "stature_cm" and "mass_kg" as positive numbers`);
    const body = checkBody({ sex: m.sex, stature_m: st / 100, mass_kg: ma, ...(m.age ? { age_years: Number(m.age) } : {}) }, `rank: ${name}`);
    return { name, body };
  });
}

/** Each member on one chair: rows best first. */
export async function rankFamily(session, { chair, members, options = {} }) {
  const rows = [];
  for (const m of members) rows.push(await rowOf(session, m.name, { chair, body: m.body ?? null, avatar: m.avatar ?? null, options }));
  return sortRanking(rows);
}
