// Writes data/populations.json: the joint distribution of the body measures chairfit's body model takes, per
// sex, summarised from ANSUR II (the 2012 public data, the half with even subject ids; its folder is the first
// argument) so that `chairfit accommodate` and the designer's population panel can sample bodies without the
// survey (committed; the app has no survey data).
//
// Model: a multivariate normal over (stature, ln mass, popliteal height, buttock-popliteal length, hip breadth
// sitting, elbow rest height): mass is right-skewed, its logarithm close to normal; the lengths are close to
// normal. The summary holds each sex's mean vector, covariance and its Cholesky factor. The tool checks the
// model against the survey: the 5th, 50th and 95th percentiles of every measure and of BMI, the survey's
// against 100,000 bodies drawn from the model, are written beside it ("check") and printed.
//   node tools/population_summary.mjs [path/to/ansur]
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { readAnsur } from './calibrate_body.mjs';
import { POPULATION_VARIABLES, cholesky, sampleSex, mulberry32 } from '../lib/population.js';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const ANSUR = process.argv[2] || join(ROOT, '..', 'shared', 'data', 'ansur');

// Our variable -> its value in metres (or ln kg) from an ANSUR II row (lengths in mm, weightkg in tenths of kg).
const FROM_ROW = {
  stature_m: (r) => Number(r.stature) / 1000,
  lnMass_kg: (r) => Math.log(Number(r.weightkg) / 10),
  poplitealHeight_m: (r) => Number(r.poplitealheight) / 1000,
  buttockPoplitealLength_m: (r) => Number(r.buttockpopliteallength) / 1000,
  hipBreadthSitting_m: (r) => Number(r.hipbreadthsitting) / 1000,
  elbowRestHeight_m: (r) => Number(r.elbowrestheight) / 1000,
};

function percentile(sorted, p) {
  const i = (sorted.length - 1) * p;
  const lo = Math.floor(i), hi = Math.ceil(i);
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (i - lo);
}

const round = (v, d = 5) => +v.toFixed(d);

function summarise(rows) {
  const names = POPULATION_VARIABLES;
  const xs = rows.map((r) => names.map((n) => FROM_ROW[n](r))).filter((x) => x.every(Number.isFinite));
  const n = xs.length, k = names.length;
  const mean = names.map((_, j) => xs.reduce((s, x) => s + x[j], 0) / n);
  const cov = names.map((_, a) => names.map((__, b) => xs.reduce((s, x) => s + (x[a] - mean[a]) * (x[b] - mean[b]), 0) / (n - 1)));
  return { rows: n, mean: mean.map((v) => round(v, 6)), covariance: cov.map((r) => r.map((v) => +v.toPrecision(6))), k, xs };
}

function check(xs, sex, summary) {
  // The survey's percentiles against the model's (100,000 bodies, seed 1).
  const drawn = sampleSex(summary, 100000, mulberry32(1)).map((b) => [b.stature_m, Math.log(b.mass_kg), b.poplitealHeight_m,
    b.buttockPoplitealLength_m, b.hipBreadthSitting_m, b.elbowRestHeight_m]);
  const out = {};
  const cols = [...POPULATION_VARIABLES.map((name, j) => [name, (x) => x[j]]), ['bmi', (x) => Math.exp(x[1]) / (x[0] * x[0])]];
  for (const [name, f] of cols) {
    const survey = xs.map(f).sort((a, b) => a - b), model = drawn.map(f).sort((a, b) => a - b);
    const v = name === 'lnMass_kg' ? (t) => round(Math.exp(t), 1) : name === 'bmi' ? (t) => round(t, 1) : (t) => round(t, 4);
    out[name === 'lnMass_kg' ? 'mass_kg' : name] = {
      survey: [0.05, 0.5, 0.95].map((p) => v(percentile(survey, p))),
      model: [0.05, 0.5, 0.95].map((p) => v(percentile(model, p))),
    };
  }
  console.log(sex, JSON.stringify(out));
  return out;
}

const out = {
  source: 'ANSUR II 2012 public data (US Army), the half with even subject ids: women 990, men 2040',
  model: 'multivariate normal over the variables; lnMass_kg is the natural logarithm of the mass in kg',
  variables: POPULATION_VARIABLES,
  populations: {
    'ansur-women': { sexes: { female: 1 } },
    'ansur-men': { sexes: { male: 1 } },
    // Half women, half men (a civilian population), not the survey's army mix of a third women.
    ansur: { sexes: { female: 0.5, male: 0.5 } },
  },
  sexes: {},
};
for (const [sex, file] of [['female', 'ansur2_female_even.csv'], ['male', 'ansur2_male_even.csv']]) {
  const { rows, mean, covariance, xs } = summarise(readAnsur(join(ANSUR, file)));
  const s = { rows, mean, covariance, cholesky: cholesky(covariance).map((r) => r.map((v) => +v.toPrecision(6))) };
  s.check = check(xs, sex, s);
  out.sexes[sex] = s;
}
writeFileSync(join(ROOT, 'data', 'populations.json'), JSON.stringify(out, null, 1) + '\n');
