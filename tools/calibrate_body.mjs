// Fits the per-sex calibration of the parametric body on ANSUR II (the 2012 public data, the half with even
// subject ids; its folder is the first argument) and writes data/body-calibration.json (committed: the app has no ANSUR).
// For each sex and each seated dimension, a least-squares line on stature and mass fitted on the
// calibration rows; the held-out rows (every fifth subject: (id / 2) % 5 == 0) are never used here.
// At run time the body is shaped (local MakeHuman targets) so that its measured dimensions equal these
// predictions (or the user's own measurements); tests/native/body/body_calibration_test.cpp reports the
// held-out error against the same regression's own error (the "floor").
//   node tools/calibrate_body.mjs [path/to/ansur]
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('..', import.meta.url));
const ANSUR = process.argv[2] || join(ROOT, '..', 'shared', 'data', 'ansur');

// Our dimension name -> ANSUR II column (mm).
export const DIMENSIONS = {
  poplitealHeight_m: 'poplitealheight',
  buttockPoplitealLength_m: 'buttockpopliteallength',
  hipBreadthSitting_m: 'hipbreadthsitting',
  sittingHeight_m: 'sittingheight',
  kneeHeight_m: 'kneeheightsitting',
  sittingElbowHeight_m: 'elbowrestheight',
  thighThickness_m: 'thighclearance',
  shoulderBreadth_m: 'biacromialbreadth',
};

export function readAnsur(file) {
  const [head, ...lines] = readFileSync(file, 'utf8').trim().split(/\r?\n/);
  const cols = head.split(',').map((c) => c.trim().toLowerCase());
  return lines.map((l) => {
    const v = l.split(',');
    const row = {};
    cols.forEach((c, i) => { row[c] = v[i]; });
    return row;
  });
}

export const isHeldOut = (row) => (Number(row.subjectid) / 2) % 5 === 0;

// Solves the 3x3 normal equations of y = a + b * stature_m + c * mass_kg.
function fit(xs, ys) {
  const S = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  const r = [0, 0, 0];
  xs.forEach((x, i) => {
    const v = [1, x[0], x[1]];
    for (let p = 0; p < 3; ++p) {
      for (let q = 0; q < 3; ++q) S[p][q] += v[p] * v[q];
      r[p] += v[p] * ys[i];
    }
  });
  const det = (m) => m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  const d = det(S);
  return [0, 1, 2].map((k) => det(S.map((row, p) => row.map((v, q) => (q === k ? r[p] : v)))) / d);
}

function main() {
  const out = {
    source: 'ANSUR II 2012 public data, even subject ids (../shared/data/ansur); calibration rows: (id / 2) % 5 != 0',
    model: 'dimension_m = a + b * stature_m + c * mass_kg',
    sexes: {},
  };
  for (const [sex, file] of [['female', 'ansur2_female_even.csv'], ['male', 'ansur2_male_even.csv']]) {
    const rows = readAnsur(join(ANSUR, file)).filter((r) => !isHeldOut(r));
    const xs = rows.map((r) => [Number(r.stature) / 1000, Number(r.weightkg) / 10]);
    const dims = {};
    for (const [name, col] of Object.entries(DIMENSIONS)) {
      const ys = rows.map((r) => Number(r[col]) / 1000);
      const [a, b, c] = fit(xs, ys);
      const rmse = Math.sqrt(ys.reduce((s, y, i) => s + (y - (a + b * xs[i][0] + c * xs[i][1])) ** 2, 0) / ys.length);
      dims[name] = { a: +a.toFixed(6), b: +b.toFixed(6), c: +c.toFixed(7), rmse_m: +rmse.toFixed(5) };
    }
    out.sexes[sex] = { rows: rows.length, dimensions: dims };
  }
  writeFileSync(join(ROOT, 'data', 'body-calibration.json'), JSON.stringify(out, null, 1) + '\n');
  console.log(JSON.stringify(out, null, 1));
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) main();
