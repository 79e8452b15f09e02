// chairfit queue add|work|results|status --redis URL: fit jobs on a BullMQ job queue over Redis, worked on by as
// many machines as you like (each `queue work` a pool of threads), results read back as NDJSON.
import { statSync } from 'node:fs';
import { readJobLines, defaultWorkers } from '../../lib/batch.js';
import { numberOption, printJson } from '../common.mjs';
import { UsageError } from '../args.mjs';
import { Progress } from '../progress.mjs';

const SUBCOMMANDS = {
  add: ['queue', 'attempts', 'backoff-ms'],
  work: ['queue', 'concurrency', 'root', 'lock-timeout-s', 'exit-when-idle'],
  results: ['queue', 'wait'],
  status: ['queue'],
};

export default {
  name: 'queue',
  order: 6,
  summary: 'fit jobs on a BullMQ job queue over Redis: add them, work on them from any number of machines, read the results',
  usage: [
    'queue add JOBS.ndjson --redis URL [--attempts N] [--backoff-ms MS]',
    'queue work --redis URL [--concurrency N] [--root DIR] [--lock-timeout-s S] [--exit-when-idle]',
    'queue results --redis URL [--wait] > OUT.ndjson',
    'queue status --redis URL',
  ],
  notes: [
    'Jobs and results are those of chairfit batch (one JSON a line). A job is queued once per id; its result is stored',
    'once per id. Bad input fails at once (kept with its reason); a missing file or a lost worker is retried with backoff.',
    'Run `chairfit queue work --redis redis://HOST:6379` on every machine that shares the files (same --root layout).',
  ],
  positionals: { max: 2 },
  options: {
    redis: { type: 'string', value: 'URL', help: 'the Redis server, e.g. redis://127.0.0.1:6379 (required)' },
    queue: { type: 'string', value: 'NAME', help: 'the queue\'s name (default chairfit)' },
    attempts: { type: 'string', value: 'N', help: 'add: tries per job for failures that may pass (default 3)' },
    'backoff-ms': { type: 'string', value: 'MS', help: 'add: delay before the first retry, doubling after (default 5000)' },
    concurrency: { type: 'string', value: 'N', help: `work: jobs at once, one thread and wasm core each (default ${defaultWorkers()})` },
    root: { type: 'string', value: 'DIR', help: 'work: the folder jobs may read (default: the current folder)' },
    'lock-timeout-s': { type: 'string', value: 'S', help: 'work: a job of a worker that stopped answering goes to another after this (default 30)' },
    'exit-when-idle': { type: 'boolean', help: 'work: stop when the queue has nothing waiting, delayed or running' },
    wait: { type: 'boolean', help: 'results: wait until every queued job has finished' },
  },
  async run({ values, positionals }) {
    const [sub, file] = positionals;
    if (!sub || !Object.hasOwn(SUBCOMMANDS, sub)) throw new UsageError(`queue: give add, work, results or status${sub ? `, not '${sub}'` : ''}`);
    for (const name of Object.keys(values)) {
      if (name !== 'redis' && name !== 'help' && !SUBCOMMANDS[sub].includes(name)) throw new UsageError(`queue ${sub}: --${name} is not an option of queue ${sub}`);
    }
    if (values.redis === undefined) throw new UsageError(`queue ${sub}: give --redis URL (e.g. redis://127.0.0.1:6379)`);
    if (sub !== 'add' && file !== undefined) throw new UsageError(`queue ${sub}: unexpected argument '${file}'`);
    const q = await import('../../lib/queue.js');  // BullMQ loads only for this command
    const queue = values.queue ?? q.DEFAULT_QUEUE;
    if (sub === 'work') return work(q, values, queue);
    const redis = await q.connect(values.redis);
    try {
      if (sub === 'add') {
        if (!file) throw new UsageError('queue add: give JOBS.ndjson (or - for stdin)');
        const items = await readJobLines(file);
        const jobs = [];
        for (const it of items) {
          const id = it.job?.id;
          if (it.error || !(typeof id === 'string' ? id !== '' : Number.isFinite(id)))
            process.stderr.write(`chairfit: queue add: ${file} line ${it.line}: ${it.error ? 'not JSON' : 'no "id"'}: not queued\n`);
          else jobs.push(it.job);
        }
        const attempts = numberOption(values, 'attempts', { command: 'queue add', integer: true }) ?? 3;
        const backoff_ms = numberOption(values, 'backoff-ms', { command: 'queue add', integer: true, min: -1 }) ?? 5000;
        const { added, already } = await q.addJobs(redis, jobs, { queue, attempts, backoff_ms });
        process.stdout.write(`queued ${added} job${added === 1 ? '' : 's'} on ${queue}${already ? ` (${already} already queued, kept once)` : ''}\n`);
      } else if (sub === 'status') {
        printJson(await q.queueCounts(redis, queue));
      } else {
        if (values.wait) {
          for (;;) {
            const c = await q.queueCounts(redis, queue);
            if (c.waiting + c.active + c.delayed + c.prioritized === 0) break;
            await new Promise((r) => setTimeout(r, 1000));
          }
        }
        for (const r of await q.readResults(redis, queue)) process.stdout.write(JSON.stringify(r) + '\n');
      }
    } finally {
      await redis.quit().catch(() => {});
    }
  },
};

async function work(q, values, queue) {
  const root = values.root ?? process.cwd();
  try {
    if (!statSync(root).isDirectory()) throw new Error();
  } catch {
    throw new UsageError(`queue work: --root ${root}: no such folder`);
  }
  const concurrency = numberOption(values, 'concurrency', { command: 'queue work', integer: true }) ?? defaultWorkers();
  const lockTimeout_s = numberOption(values, 'lock-timeout-s', { command: 'queue work' }) ?? 30;
  const progress = new Progress(Infinity, { label: 'jobs done here' });
  const w = await q.work(values.redis, { queue, concurrency, root, lockTimeout_s, onResult: (r) => progress.tick(r.ok) });
  // Until SIGINT or SIGTERM (finishing the jobs in hand), or, with --exit-when-idle, until nothing is left.
  let stopping = null;
  let stopped;
  const done = new Promise((resolve) => { stopped = resolve; });
  const stop = () => { stopping ??= w.stop().then(stopped); return stopping; };
  process.once('SIGINT', stop);
  process.once('SIGTERM', stop);
  if (values['exit-when-idle']) {
    while (!stopping) {
      await new Promise((r) => setTimeout(r, 1000));
      const c = await w.counts().catch(() => null);
      if (c && c.waiting + c.active + c.delayed + c.prioritized === 0) stop();
    }
  }
  await done;
  progress.end();
}
