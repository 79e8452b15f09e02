// A worker thread holding one session (one wasm core): batch workers and the library's shared core both run
// here. Messages {rid, op, args} are answered {rid, ok: true, value} or {rid, ok: false, error: {code, message}};
// op "job" never fails (its value is the job's result line, ok or not).
import { parentPort, workerData } from 'node:worker_threads';
import { Session } from './session.js';
import { runJob } from './jobs.js';
import { rankChairs, rankFamily } from './rank.js';
import { describeError } from './errors.js';

const session = new Session({ root: workerData?.root ?? null });

const OPS = {
  job: (job) => runJob(session, job),
  analyse: (chair) => session.analyse(chair),
  fit: (request, options) => session.fitRequest(request, options),
  rankChairs: (args) => rankChairs(session, args),
  rankFamily: (args) => rankFamily(session, args),
};

parentPort.on('message', async ({ rid, op, args = [] }) => {
  try {
    if (!Object.hasOwn(OPS, op)) throw new Error(`unknown operation ${op}`);
    const value = await OPS[op](...args);
    const transfer = value?.glb instanceof Uint8Array ? [value.glb.buffer] : [];
    parentPort.postMessage({ rid, ok: true, value }, transfer);
  } catch (e) {
    parentPort.postMessage({ rid, ok: false, error: describeError(e) });
  }
});
