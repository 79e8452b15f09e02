// Fit jobs: the NDJSON a batch or a queue reads, one job a line,
//   {"id", "chair", "body": {"sex", "stature_m", "mass_kg", ...} | "avatar": "me.glb" | {"file", "stature_m"},
//    "seat"?, "material"?, "optimizer"?, "units"? ("metric" | "imperial": the rating's sentences),
//    "scale"?: F | "auto", "realSeatHeight_m"? (a chair the analysis finds drawn at another scale is refused
//    without one of them), "seatHeight_m"?, "seatHeightRange_m"?: [lo, hi]}
// and their results, one a line, in any order:
//   {"id", "ok": true, "scores", "pressure", "pose": {...summary}} | {"id", "ok": false, "error": {"code", "message"}}.
// `chairfit fit` builds the same request from its flags, so a job and a single fit run the same code.
import { nearest } from './text.js';
import { inputError, describeError } from './errors.js';

/** The body fields a job (or bodies.json) may give: BodyParams in metres, kilograms and years. */
export const BODY_FIELDS = ['sex', 'stature_m', 'mass_kg', 'age_years', 'poplitealHeight_m', 'buttockPoplitealLength_m',
  'hipBreadthSitting_m', 'elbowRestHeight_m'];
const JOB_FIELDS = ['id', 'chair', 'body', 'avatar', 'seat', 'material', 'optimizer', 'units', 'scale', 'realSeatHeight_m', 'seatHeight_m', 'seatHeightRange_m'];

function unknownField(where, key, known) {
  return inputError('bad-job', `${where}: unknown field "${key}" (did you mean "${nearest(key, known)}"?)`);
}

/** A body from JSON, checked: {sex, stature_m, mass_kg, ...} (the core checks the ranges). */
export function checkBody(body, where) {
  if (!body || typeof body !== 'object' || Array.isArray(body)) throw inputError('bad-job', `${where}: "body" must be an object {"sex", "stature_m", "mass_kg"}`);
  for (const key of Object.keys(body)) if (!BODY_FIELDS.includes(key)) throw unknownField(where, key, BODY_FIELDS);
  if (body.sex !== 'female' && body.sex !== 'male') throw inputError('bad-job', `${where}: body "sex" must be "female" or "male"`);
  for (const key of BODY_FIELDS.slice(1)) {
    if (body[key] === undefined || body[key] === null) {
      if (key === 'stature_m' || key === 'mass_kg') throw inputError('bad-job', `${where}: body needs "${key}" (a positive number)`);
      continue;
    }
    if (typeof body[key] !== 'number' || !(body[key] > 0)) throw inputError('bad-job', `${where}: body "${key}" must be a positive number`);
  }
  return body;
}

/**
 * A fit request from a job object: {id, chair, body?, avatar?: {file, stature_m}, options}. Throws a
 * ChairfitError with code "bad-job" naming the field for anything malformed.
 */
export function jobRequest(job) {
  if (!job || typeof job !== 'object' || Array.isArray(job)) throw inputError('bad-job', 'a job must be a JSON object');
  const hasId = typeof job.id === 'string' ? job.id !== '' : Number.isFinite(job.id);
  if (!hasId) throw inputError('bad-job', 'a job needs an "id" (a string or a number)');
  const where = `job ${JSON.stringify(job.id)}`;
  for (const key of Object.keys(job)) if (!JOB_FIELDS.includes(key)) throw unknownField(where, key, JOB_FIELDS);
  if (typeof job.chair !== 'string' || job.chair === '') throw inputError('bad-job', `${where}: needs "chair" (a model file)`);
  if ((job.body === undefined) === (job.avatar === undefined)) throw inputError('bad-job', `${where}: give either "body" or "avatar"`);
  let avatar = null;
  if (job.avatar !== undefined) {
    const a = typeof job.avatar === 'string' ? { file: job.avatar } : job.avatar;
    if (!a || typeof a.file !== 'string' || a.file === '') throw inputError('bad-job', `${where}: "avatar" must be a file name or {"file", "stature_m"?}`);
    if (a.stature_m !== undefined && !(typeof a.stature_m === 'number' && a.stature_m > 0)) throw inputError('bad-job', `${where}: avatar "stature_m" must be a positive number`);
    avatar = { file: a.file, stature_m: a.stature_m ?? 0 };
  }
  const body = job.body !== undefined ? checkBody(job.body, where) : null;
  const options = {};
  if (job.seat !== undefined) {
    if (!Number.isInteger(job.seat) || job.seat < 0) throw inputError('bad-job', `${where}: "seat" must be a seat number from 0`);
    options.seat = job.seat;
  }
  for (const key of ['material', 'optimizer', 'units']) {
    if (job[key] === undefined) continue;
    if (typeof job[key] !== 'string') throw inputError('bad-job', `${where}: "${key}" must be a string`);
    options[key] = job[key];  // the core checks the name and lists the choices
  }
  if (job.scale !== undefined && job.realSeatHeight_m !== undefined) throw inputError('bad-job', `${where}: give "scale" or "realSeatHeight_m", not both`);
  if (job.scale !== undefined) {
    if (!(job.scale === 'auto' || (typeof job.scale === 'number' && job.scale > 0))) throw inputError('bad-job', `${where}: "scale" must be "auto" or a positive number`);
    options.scale = job.scale;
  } else if (job.realSeatHeight_m !== undefined) {
    if (!(typeof job.realSeatHeight_m === 'number' && job.realSeatHeight_m > 0)) throw inputError('bad-job', `${where}: "realSeatHeight_m" must be a positive number`);
    options.realSeatHeight_m = job.realSeatHeight_m;
  } else {
    options.requireScale = true;  // a suspect-scale chair is refused, never fitted as drawn without saying so
  }
  if (job.seatHeight_m !== undefined) {
    if (!(typeof job.seatHeight_m === 'number' && job.seatHeight_m > 0)) throw inputError('bad-job', `${where}: "seatHeight_m" must be a positive number`);
    options.seatHeight_m = job.seatHeight_m;
  }
  if (job.seatHeightRange_m !== undefined) {
    const r = job.seatHeightRange_m;
    if (!Array.isArray(r) || r.length !== 2 || !r.every((v) => typeof v === 'number' && v > 0) || r[0] > r[1])
      throw inputError('bad-job', `${where}: "seatHeightRange_m" must be [low, high] in metres`);
    if (job.seatHeight_m !== undefined) throw inputError('bad-job', `${where}: give "seatHeight_m" or "seatHeightRange_m", not both`);
    options.seatHeightRange_m = r;
  }
  return { id: job.id, chair: job.chair, body, avatar, options };
}

// Pose fields that are timings, not results (left out so that a result does not depend on the machine).
const POSE_TIMING_FIELDS = ['steps'];

/** The pose a result keeps: everything `chairfit fit --json` reports except the per-step timings. */
export function poseSummary(pose) {
  const out = {};
  for (const [k, v] of Object.entries(pose)) if (!POSE_TIMING_FIELDS.includes(k)) out[k] = v;
  return out;
}

/** One result line for a fit report. */
export function okResult(id, report) {
  const r = { id, ok: true, scores: report.scores ?? null, pressure: report.pressure ?? null, pose: poseSummary(report.pose) };
  if (report.setting) r.setting = report.setting;
  return r;
}

/** One result line for a failed job. */
export function failedResult(id, error) {
  return { id, ok: false, error: { code: error.code, message: error.message } };
}

/**
 * Runs one job on a session: its result line, never a throw (a bad job, a broken file, a wasm failure are
 * all `ok: false` with the reason). The one function batch workers and queue workers call per job.
 */
export async function runJob(session, job) {
  const id = job && typeof job === 'object' && !Array.isArray(job) ? job.id ?? null : null;
  try {
    const request = jobRequest(job);
    const { report } = await session.fitRequest(request);
    return okResult(request.id, report);
  } catch (e) {
    return failedResult(id, describeError(e));
  }
}
