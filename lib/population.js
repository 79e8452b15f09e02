// Populations of bodies for accommodation (how many people a chair fits): bodies drawn from a summary of ANSUR II
// (data/populations.json, made by tools/population_summary.mjs: per sex a multivariate normal over stature,
// ln mass and the seated measures), and the accommodation summary of their fits. Plain JavaScript with no node
// imports: the CLI (lib/accommodate.js) and a browser worker (the designer's population panel) share it.
//   const bodies = sampleBodies(populationsJson, 'ansur-women', 200, 1);   // seeded: the same bodies every time
//   ... fit each (report.scores) ...
//   const summary = accommodationSummary({ population, seed, bodies, reports });

/** The variables of the summary, in its order (metres; lnMass_kg the natural logarithm of kilograms). */
export const POPULATION_VARIABLES = ['stature_m', 'lnMass_kg', 'poplitealHeight_m', 'buttockPoplitealLength_m', 'hipBreadthSitting_m',
  'elbowRestHeight_m'];

/** Verdicts that count as accommodated: the paper's scale (Sec 6.2) from "good" up. */
export const ACCOMMODATED_VERDICTS = ['good', 'excellent'];

/** mulberry32: a small seeded generator of uniform numbers in [0, 1). */
export function mulberry32(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

/** Standard normal numbers from a uniform generator (Box-Muller). */
function normals(rng) {
  let spare = null;
  return () => {
    if (spare !== null) { const s = spare; spare = null; return s; }
    let u = 0;
    while (u === 0) u = rng();
    const r = Math.sqrt(-2 * Math.log(u)), t = 2 * Math.PI * rng();
    spare = r * Math.sin(t);
    return r * Math.cos(t);
  };
}

/** The lower Cholesky factor L of a symmetric positive-definite matrix (L L^T = A). */
export function cholesky(a) {
  const n = a.length;
  const l = a.map(() => new Array(n).fill(0));
  for (let i = 0; i < n; ++i)
    for (let j = 0; j <= i; ++j) {
      let s = a[i][j];
      for (let k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
      if (i === j) {
        if (!(s > 0)) throw new Error('covariance is not positive definite');
        l[i][i] = Math.sqrt(s);
      } else l[i][j] = s / l[j][j];
    }
  return l;
}

const round = (v, d) => Math.round(v * 10 ** d) / 10 ** d;

/** n bodies ({stature_m, mass_kg, poplitealHeight_m, ...}) from one sex's summary {mean, cholesky}. */
export function sampleSex(summary, n, rng) {
  const z = normals(rng);
  const k = summary.mean.length;
  const out = [];
  for (let i = 0; i < n; ++i) {
    const e = Array.from({ length: k }, z);
    const x = summary.mean.map((m, r) => m + summary.cholesky[r].reduce((s, c, j) => s + c * e[j], 0));
    out.push({
      stature_m: round(x[0], 4), mass_kg: round(Math.exp(x[1]), 2), poplitealHeight_m: round(x[2], 4),
      buttockPoplitealLength_m: round(x[3], 4), hipBreadthSitting_m: round(x[4], 4), elbowRestHeight_m: round(x[5], 4),
    });
  }
  return out;
}

/** The names of the populations a summary offers (e.g. "ansur-women", "ansur-men", "ansur"). */
export function populationNames(populations) {
  return Object.keys(populations.populations);
}

/**
 * `sample` bodies of a population ({sex, stature_m, mass_kg, and the four seated measures}): each sex's
 * share of the sample fixed by the population (rounded, women first), drawn with one generator seeded by
 * `seed`, so the same seed gives the same bodies.
 */
export function sampleBodies(populations, name, sample, seed) {
  const pop = populations.populations[name];
  if (!pop) throw new Error(`unknown population '${name}' (${populationNames(populations).join(', ')})`);
  const rng = mulberry32(seed);
  const sexes = Object.entries(pop.sexes);
  let left = sample;
  const bodies = [];
  sexes.forEach(([sex, share], i) => {
    const n = i === sexes.length - 1 ? left : Math.round(sample * share);
    left -= n;
    for (const b of sampleSex(populations.sexes[sex], n, rng)) bodies.push({ sex, ...b });
  });
  return bodies;
}

/**
 * The accommodation of a chair from its fits: reports[i] is body i's fit report ({scores, setting?}) or null
 * when it could not be fitted. {accommodated: share with a verdict of good or better, items: {checklist id:
 * share failing it (score -10, outside its range and tolerance)}, statureRange_m: [lo, hi] of the bodies
 * accommodated (null when none), fitted, settings_m (adjustable seats: the settings used, low / median /
 * high)}. Shares are over the bodies fitted.
 */
export function accommodationSummary({ bodies, reports }) {
  const fitted = reports.map((r, i) => [r, bodies[i]]).filter(([r]) => r && r.scores);
  const n = fitted.length;
  const share = (k) => (n ? round(k / n, 4) : null);
  const accepted = fitted.filter(([r]) => ACCOMMODATED_VERDICTS.includes(r.scores.verdict));
  const items = {};
  for (const [r] of fitted)
    for (const item of r.scores.checklist) items[item.id] = (items[item.id] ?? 0) + (item.score < 0 ? 1 : 0);
  const statures = accepted.map(([, b]) => b.stature_m).sort((a, b) => a - b);
  const out = {
    accommodated: share(accepted.length),
    items: Object.fromEntries(Object.entries(items).map(([id, k]) => [id, share(k)])),
    statureRange_m: statures.length ? [statures[0], statures.at(-1)] : null,
    fitted: n,
  };
  const settings = fitted.map(([r]) => r.setting?.seatHeight_m).filter((v) => typeof v === 'number').sort((a, b) => a - b);
  if (settings.length) out.settings_m = { low: settings[0], median: settings[Math.floor(settings.length / 2)], high: settings.at(-1) };
  return out;
}
