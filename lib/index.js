// chairfit as a library for a node service: promise-returning functions over one shared core. The core (wasm,
// with the body data) runs on its own worker thread, so a fit never blocks the caller's event loop; calls
// queue on it in order. batch() spreads jobs over a pool of threads, one core each. The thread is started on
// first use and does not keep the process alive when idle; close() ends it.
//
//   import { fit, analyse, rank, batch } from 'chairfit';
//   const report = await fit({ chair: 'office.glb', body: { sex: 'female', stature_m: 1.63, mass_kg: 68 } });
//
// Units: metres, kilograms, seconds, kilopascals. Models are paths or {bytes, fileName, externals?}.
import { ChairfitError } from './errors.js';
import { jobRequest, checkBody, okResult } from './jobs.js';
import { runJobs } from './batch.js';
import { ThreadPool, defaultWorkers } from './pool.js';
import { accommodate as accommodateChair } from './accommodate.js';

export { ChairfitError };

/** The body part of a request: {body} (BodyParams, checked) or {avatar: path | bytes model, stature_m?}. */
function bodyOf({ body, avatar, stature_m }) {
  if ((body === undefined) === (avatar === undefined)) throw new ChairfitError('invalid-input', 'chairfit: give either body or avatar');
  if (body !== undefined) return { body: checkBody(body, 'body'), avatar: null };
  return { body: null, avatar: { file: avatar, stature_m: stature_m ?? 0 } };
}

/** The fit options of a request (checked as a job's are). */
function optionsOf(request) {
  const { seat, material, optimizer, units, scale, realSeatHeight_m, seatHeightRange_m } = request;
  return jobRequest({ id: 0, chair: 'x', body: { sex: 'female', stature_m: 1, mass_kg: 1 }, seat, material, optimizer, units, scale, realSeatHeight_m, seatHeightRange_m }).options;
}

/**
 * A chairfit instance: `root` confines batch jobs (and this instance's files) to a folder; `workers` is the
 * batch pool size. The module's own functions use one shared default instance.
 */
export function createChairfit({ root = null, workers = defaultWorkers() } = {}) {
  const thread = new ThreadPool(1, { root });  // the shared core: one thread, calls in order
  return {
    /** The chair report of `chairfit chair --json`. */
    analyse: (chair) => thread.run('analyse', chair),

    /**
     * Sits a body on a chair: the report of `chairfit fit --json` ({chair, avatar, pose, pressure, scores,
     * timings_ms}); with posed: true also `glb` (the seated body), with pressureMap: true also `pressureMap`.
     */
    async fit(request) {
      const { chair, posed = false, pressureMap = false } = request;
      const r = await thread.run('fit', { chair, ...bodyOf(request), options: optionsOf(request) }, { posed, pressureMap });
      return Object.assign(r.report, posed ? { glb: r.glb } : {}, pressureMap ? { pressureMap: r.pressureMap } : {});
    },

    /**
     * A ranking, best first: one body on many chairs ({chairs, body | avatar}) or many people on one chair
     * ({chair, family: [{name, body | avatar}]}). Rows as `chairfit rank --json`; a pair that cannot be
     * fitted is ranked last with its `error`.
     */
    rank(request) {
      const options = optionsOf(request);
      if (request.family) {
        const members = request.family.map((m, i) => ({ name: String(m.name ?? `person ${i + 1}`), ...bodyOf(m) }));
        return thread.run('rankFamily', { chair: request.chair, members, options });
      }
      return thread.run('rankChairs', { chairs: request.chairs, ...bodyOf(request), options });
    },

    /**
     * Runs jobs ({id, chair, body | avatar, seat?, material?, ...}, as `chairfit batch` reads them) on a pool of
     * worker threads; onResult(result) is called as each finishes; resolves with all results (in the order
     * they finished). Paths resolve against `root` (default: the current folder) and may not leave it.
     */
    async batch(jobs, { onResult = () => {}, workers: n = workers, root: batchRoot = root ?? process.cwd() } = {}) {
      const results = [];
      await runJobs(jobs.map((job) => ({ job })), { workers: n, root: batchRoot, onResult: (r) => { results.push(r); onResult(r); } });
      return results;
    },

    /**
     * The share of a population a chair fits: {population, sample, seed, accommodated, items, statureRange_m,
     * fitted, notFitted, settings_m?} as `chairfit accommodate --json` (a seeded sample of ANSUR II bodies).
     */
    accommodate: (request) => accommodateChair({ workers, ...request }),

    /** Ends the core's thread; later calls are refused. */
    close: () => thread.close(),
  };
}

let shared = null;
const instance = () => (shared ??= createChairfit());

export const analyse = (chair) => instance().analyse(chair);
export const fit = (request) => instance().fit(request);
export const rank = (request) => instance().rank(request);
export const batch = (jobs, options) => instance().batch(jobs, options);
export const accommodate = (request) => instance().accommodate(request);
/** Ends the shared core's thread (a later call starts a new one). */
export function close() {
  const s = shared;
  shared = null;
  return s ? s.close() : Promise.resolve();
}

/** The result line a batch writes for a fit report (for callers that fit one by one). */
export const resultOf = okResult;
