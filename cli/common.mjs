// Option groups several commands share (spread into each command's own table) and the helpers that turn
// their values into the library's requests (metres, kilograms, years).
import { writeFileSync } from 'node:fs';
import { UsageError } from './args.mjs';
import { describeError, inputError } from '../lib/errors.js';

/** The body from numbers (`avatar`, `fit`, `rank`): sex, stature, mass, age and optional measurements. */
export const BODY_OPTIONS = {
  sex: { type: 'string', value: 'female|male', help: 'the body\'s sex' },
  'stature-cm': { type: 'string', value: 'N', help: 'stature in cm (with an avatar file: its true stature, when known)' },
  'mass-kg': { type: 'string', value: 'N', help: 'body mass in kg' },
  age: { type: 'string', value: 'N', help: 'age in years (optional)' },
  'popliteal-cm': { type: 'string', value: 'N', help: 'your popliteal height, if measured (cm)' },
  'buttock-popliteal-cm': { type: 'string', value: 'N', help: 'your buttock-popliteal length, if measured (cm)' },
  'hip-breadth-cm': { type: 'string', value: 'N', help: 'your sitting hip breadth, if measured (cm)' },
  'elbow-rest-cm': { type: 'string', value: 'N', help: 'your sitting elbow rest height, if measured (cm)' },
};

/** How a fit runs (`fit`, `rank`): which seat, the seat's material, the solver. */
export const FIT_OPTIONS = {
  seat: { type: 'string', value: 'i', help: 'the seat to sit on, from 0 (sofas and benches have several)' },
  material: { type: 'string', value: 'M', help: 'seat material: soft-foam, medium-foam, firm-foam, upholstery, mesh, wood, plastic, metal' },
  optimizer: { type: 'string', value: 'hill-climbing|pattern-search', help: 'the paper\'s solver (default) or Hooke-Jeeves' },
  units: { type: 'string', value: 'metric|imperial', help: 'the rating\'s sentences in cm and kg or in inches and pounds (default metric)' },
};

/** A model drawn at another scale (`fit`, `rank`, `chair`): the suggested factor, a factor, or the real seat height. */
export const SCALE_OPTIONS = {
  scale: { type: 'string', value: 'auto|F', help: 'the chair\'s scale: auto (the factor the analysis suggests) or a factor F (every position times F)' },
  'real-seat-height-cm': { type: 'string', value: 'N', help: 'the seat height the product states (cm, front edge above the floor): the scale that gives it' },
};

/**
 * The chair's scale from --scale auto|F or --real-seat-height-cm N, as the core's options ({scale} or
 * {realSeatHeight_m}). `fit` and `rank` refuse a suspect-scale chair given neither (require: requireScale);
 * `chair` only reports the warning.
 */
export function scaleOptionsFrom(values, command, { require = false } = {}) {
  const hasScale = values.scale !== undefined, hasHeight = values['real-seat-height-cm'] !== undefined;
  if (hasScale && hasHeight) throw new UsageError(`${command}: give --scale or --real-seat-height-cm, not both`);
  if (hasScale) {
    if (values.scale === 'auto') return { scale: 'auto' };
    const f = Number(values.scale);
    if (values.scale.trim() === '' || !Number.isFinite(f) || f <= 0) throw new UsageError(`${command}: --scale must be auto or a positive number, not '${values.scale}'`);
    return { scale: f };
  }
  if (hasHeight) return { realSeatHeight_m: numberOption(values, 'real-seat-height-cm', { command, scale: 0.01 }) };
  return require ? { requireScale: true } : {};
}

/** The core's refusal of a suspect-scale chair in the CLI's words: the flags that choose a scale. */
export function withScaleFlags(err) {
  if (err?.code === 'suspect-scale' && typeof err.message === 'string')
    err.message = err.message.replace(/choose a scale to fit it$/, 'give --scale auto, --scale F or --real-seat-height-cm N');
  return err;
}

/** A positive number from a flag given in `scale` units (e.g. cm -> m with 0.01); undefined when absent. */
export function numberOption(values, name, { command, required = false, scale = 1, integer = false, min = 0 } = {}) {
  const text = values[name];
  if (text === undefined) {
    if (required) throw new UsageError(`${command}: give --${name}`);
    return undefined;
  }
  const v = Number(text);
  if (text.trim() === '' || !Number.isFinite(v) || v <= min || (integer && !Number.isInteger(v)))
    throw new UsageError(`${command}: --${name} must be a ${integer ? 'whole' : 'positive'} number${integer && min > 0 ? ` from ${min + 1}` : ''}, not '${text}'`);
  return v * scale;
}

/** BodyParams (metres, kg, years) from the BODY_OPTIONS flags. */
export function bodyParamsFrom(values, command, alternative = '--avatar A.glb') {
  const sex = values.sex;
  if (!sex) throw new UsageError(`${command}: give --sex female or --sex male (or ${alternative})`);
  if (!['female', 'male'].includes(sex)) throw new UsageError(`${command}: --sex must be female or male, not '${sex}'`);
  const n = (name, opts) => numberOption(values, name, { command, ...opts });
  const params = {
    sex,
    stature_m: n('stature-cm', { required: true, scale: 0.01 }),
    mass_kg: n('mass-kg', { required: true }),
    age_years: n('age'),
    poplitealHeight_m: n('popliteal-cm', { scale: 0.01 }),
    buttockPoplitealLength_m: n('buttock-popliteal-cm', { scale: 0.01 }),
    hipBreadthSitting_m: n('hip-breadth-cm', { scale: 0.01 }),
    elbowRestHeight_m: n('elbow-rest-cm', { scale: 0.01 }),
  };
  for (const k of Object.keys(params)) if (params[k] === undefined) delete params[k];
  return params;
}

/** The fit options from the FIT_OPTIONS flags (names and ranges are checked again by the core). */
export function fitOptionsFrom(values, command) {
  const o = {};
  if (values.seat !== undefined) {
    const seat = Number(values.seat);
    if (values.seat.trim() === '' || !Number.isInteger(seat) || seat < 0) throw new UsageError(`${command}: --seat must be a seat number from 0, not '${values.seat}'`);
    o.seat = seat;
  }
  if (values.material !== undefined) o.material = values.material;
  if (values.optimizer !== undefined) o.optimizer = values.optimizer;
  if (values.units !== undefined) {
    if (!['metric', 'imperial'].includes(values.units)) throw new UsageError(`${command}: --units must be metric or imperial, not '${values.units}'`);
    o.units = values.units;
  }
  return o;
}

/** The body a `fit` or `rank` sits: {body} from the numbers, or {avatar: {file, stature_m}} from --avatar. */
export function bodyRequestFrom(values, command) {
  if (values.avatar !== undefined) {
    return { body: null, avatar: { file: values.avatar, stature_m: numberOption(values, 'stature-cm', { command, scale: 0.01 }) ?? 0 } };
  }
  return { body: bodyParamsFrom(values, command), avatar: null };
}

/** Writes an output file, turning a filesystem error into one line naming it. */
export function writeOutput(path, data) {
  try {
    writeFileSync(path, data);
  } catch (e) {
    const d = describeError(Object.assign(e, { path }));
    throw inputError(d.code, d.message.replace('no such file', 'its folder does not exist'));
  }
}

/** One JSON document a line on stdout. */
export function printJson(o) {
  process.stdout.write(JSON.stringify(o) + '\n');
}
