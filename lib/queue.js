// Fit jobs on a job queue beyond one machine: BullMQ over Redis. `add` queues jobs (the BullMQ job id is derived
// from the job's own id, so queueing the same job again keeps one); `work` runs them on a pool of threads (one
// wasm core each) with retries and exponential backoff for failures that may pass (a file not there yet, a
// worker that died), none for bad input; a job whose worker vanished is handed to another after the lock
// timeout (BullMQ's stalled-job check); `results` reads the results, kept in one Redis hash keyed by job id, so
// a job done twice is stored once. Failed jobs stay in BullMQ's failed set with their reason.
import { Queue, Worker, UnrecoverableError } from 'bullmq';
import IORedis from 'ioredis';
import { ThreadPool, defaultWorkers } from './pool.js';
import { failedResult } from './jobs.js';
import { describeError, inputError } from './errors.js';

export const DEFAULT_QUEUE = 'chairfit';

// Failures worth another attempt: the file may arrive (shared storage), the thread or the core may have died.
const RETRYABLE = new Set(['file-not-found', 'file-error', 'worker-died', 'core-failure', 'out-of-memory', 'internal']);

/** The BullMQ job id of a chairfit job id: one per id (strings and numbers apart), never an integer or a ':'. */
export function queueJobId(id) {
  return `${typeof id === 'number' ? 'n' : 's'}-${encodeURIComponent(String(id))}`;
}

const resultsKey = (queue) => `chairfit:${queue}:results`;

/** A Redis connection from a redis:// URL; `forWorker` never gives up reconnecting (BullMQ's requirement). */
export async function connect(url, { forWorker = false } = {}) {
  if (!/^rediss?:\/\//.test(String(url))) throw inputError('invalid-input', `queue: --redis must be a redis:// URL, not '${url}'`);
  const redis = new IORedis(url, {
    maxRetriesPerRequest: forWorker ? null : 1,
    connectTimeout: 5000,
    lazyConnect: true,
    retryStrategy: forWorker ? (n) => Math.min(200 * n, 5000) : (n) => (n > 3 ? null : 200 * n),
  });
  redis.on('error', () => {});  // reported by the calls that fail
  try {
    await redis.connect();
    await redis.ping();
  } catch (e) {
    redis.disconnect();
    throw inputError('queue-unreachable', `queue: cannot reach Redis at ${url} (${String(e?.code ?? e?.message ?? e)})`);
  }
  return redis;
}

/**
 * Queues jobs (objects with an "id"): {added, already} (already: ids in the queue already, kept once).
 * attempts: tries per job; backoff_ms: the first retry's delay (doubling after).
 */
export async function addJobs(redis, jobs, { queue = DEFAULT_QUEUE, attempts = 3, backoff_ms = 5000 } = {}) {
  const q = new Queue(queue, { connection: redis });
  try {
    const seen = new Set();
    const unique = jobs.filter((job) => { const id = queueJobId(job.id); if (seen.has(id)) return false; seen.add(id); return true; });
    const ids = unique.map((job) => queueJobId(job.id));
    const pipe = redis.pipeline();
    for (const id of ids) pipe.exists(`bull:${queue}:${id}`);
    const exists = (await pipe.exec()).map(([, n]) => n === 1);
    const fresh = unique.filter((_, i) => !exists[i]);
    for (let i = 0; i < fresh.length; i += 500) {
      await q.addBulk(fresh.slice(i, i + 500).map((job) => ({
        name: 'fit',
        data: { job },
        opts: { jobId: queueJobId(job.id), attempts, backoff: { type: 'exponential', delay: backoff_ms }, removeOnComplete: false, removeOnFail: false },
      })));
    }
    return { added: fresh.length, already: jobs.length - fresh.length };
  } finally {
    await q.close();
  }
}

/** The job counts of a queue: {waiting, active, delayed, prioritized, completed, failed, results}. */
export async function queueCounts(redis, queue = DEFAULT_QUEUE) {
  const q = new Queue(queue, { connection: redis });
  try {
    const c = await q.getJobCounts('waiting', 'active', 'delayed', 'prioritized', 'completed', 'failed');
    return { ...c, results: await redis.hlen(resultsKey(queue)) };
  } finally {
    await q.close();
  }
}

/** Every result stored so far, one per job id. */
export async function readResults(redis, queue = DEFAULT_QUEUE) {
  const out = [];
  let cursor = '0';
  do {
    const [next, entries] = await redis.hscan(resultsKey(queue), cursor, 'COUNT', 1000);
    cursor = next;
    for (let i = 1; i < entries.length; i += 2) out.push(JSON.parse(entries[i]));
  } while (cursor !== '0');
  return out;
}

/**
 * Works on a queue until stopped: `concurrency` jobs at once, each on its own thread (one wasm core each).
 * lockTimeout_s: how long a job stays with a worker that stopped answering before another takes it.
 * onResult(result) is called for each job this worker finishes (ok or finally failed). Returns {stop()}.
 */
export async function work(url, { queue = DEFAULT_QUEUE, concurrency = defaultWorkers(), root = process.cwd(), lockTimeout_s = 30,
  onResult = () => {} } = {}) {
  const redis = await connect(url, { forWorker: true });
  const pool = new ThreadPool(concurrency, { root });
  const store = (result) => redis.hset(resultsKey(queue), queueJobId(result.id), JSON.stringify(result));
  const worker = new Worker(queue, async (job) => {
    await job.updateProgress({ stage: 'fitting', worker: process.pid });
    let result;
    try {
      result = await pool.run('job', job.data.job);
    } catch (e) {
      result = failedResult(job.data.job?.id ?? null, describeError(e));
    }
    if (result.ok) {
      await store(result);
      await job.updateProgress({ stage: 'done', worker: process.pid });
      onResult(result);
      return { ok: true };
    }
    const retry = RETRYABLE.has(result.error.code) && job.attemptsMade + 1 < (job.opts.attempts ?? 1);
    if (!retry) {
      await store(result);
      onResult(result);
    }
    const reason = `${result.error.code}: ${result.error.message}`;
    throw retry ? new Error(reason) : new UnrecoverableError(reason);
  }, {
    connection: redis, concurrency, autorun: true,
    lockDuration: lockTimeout_s * 1000, stalledInterval: lockTimeout_s * 1000, maxStalledCount: 2,
  });
  worker.on('error', () => {});  // connection trouble: BullMQ reconnects
  return {
    worker,
    async stop() {
      await worker.close();
      await pool.close();
      await redis.quit().catch(() => {});
    },
    counts: () => queueCounts(redis, queue),
  };
}

