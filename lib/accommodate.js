// How many people a chair fits: a seeded sample of a population (lib/population.js, data/populations.json) fitted
// on the chair on a pool of threads, summarised as the share accommodated, the share failing each checklist item
// and the stature range accommodated. An adjustable seat (seatHeightRange_m) is rated at each body's best setting.
import { readFileSync } from 'node:fs';
import { runJobs, defaultWorkers } from './batch.js';
import { sampleBodies, accommodationSummary, populationNames } from './population.js';
import { inputError } from './errors.js';

export const POPULATIONS_URL = new URL('../data/populations.json', import.meta.url);

let populations = null;
/** The population summary (data/populations.json), read once. */
export function populationData() {
  return (populations ??= JSON.parse(readFileSync(POPULATIONS_URL, 'utf8')));
}

/**
 * {population, sample, seed, chair, accommodated, items, statureRange_m, fitted, notFitted, seatHeightRange_m?,
 * settings_m?}; the same seed gives the same answer. `chair` is a path (read as given). onProgress(done, total).
 */
export async function accommodate({ chair, population = 'ansur', sample = 100, seed = 1, seatHeightRange_m = null, material, seat,
  workers = defaultWorkers(), onProgress = () => {} }) {
  const data = populationData();
  if (!Object.hasOwn(data.populations, population))
    throw inputError('invalid-input', `accommodate: unknown population '${population}' (${populationNames(data).join(', ')})`);
  if (!(Number.isInteger(sample) && sample >= 1)) throw inputError('invalid-input', 'accommodate: the sample must be a whole number from 1');
  const bodies = sampleBodies(data, population, sample, seed);
  const extra = { ...(material !== undefined ? { material } : {}), ...(seat !== undefined ? { seat } : {}),
    ...(seatHeightRange_m ? { seatHeightRange_m } : {}) };
  const reports = new Array(bodies.length).fill(null);
  const failures = new Map();
  let done = 0;
  await runJobs(bodies.map((body, i) => ({ job: { id: i, chair, body, ...extra } })), {
    workers, root: null,
    onResult: (r) => {
      if (r.ok) reports[r.id] = r;
      else {
        const key = `${r.error.code}\0${r.error.message}`;
        failures.set(key, { code: r.error.code, message: r.error.message, bodies: (failures.get(key)?.bodies ?? 0) + 1 });
      }
      onProgress(++done, bodies.length);
    },
  });
  const summary = accommodationSummary({ bodies, reports });
  if (summary.fitted === 0) {
    const first = [...failures.values()][0];
    throw inputError(first?.code ?? 'internal', first?.message ?? `${chair}: no body could be fitted`);
  }
  return {
    population, sample, seed, chair, ...summary, notFitted: [...failures.values()],
    ...(seatHeightRange_m ? { seatHeightRange_m } : {}),
  };
}
