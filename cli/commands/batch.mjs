// chairfit batch JOBS.ndjson > OUT.ndjson: many fits on one machine, on worker threads (one wasm core
// each), one result a line as each finishes; a bad job is an ok: false line and never stops the others.
import { closeSync, fstatSync, openSync, readSync, statSync } from 'node:fs';
import { runJobs, readJobLines, idsIn, idKey, parseShard, inShard, matrixJobs, defaultWorkers } from '../../lib/batch.js';
import { numberOption } from '../common.mjs';
import { UsageError } from '../args.mjs';
import { Progress } from '../progress.mjs';

export default {
  name: 'batch',
  order: 5,
  summary: 'many fits on worker threads: one job a line in, one result a line out (NDJSON), as they finish',
  usage: [
    'batch JOBS.ndjson [--workers N] [--shard i/N] [--resume OUT.ndjson] [--root DIR] > OUT.ndjson',
    'batch --chairs DIR --bodies bodies.json [--material M] [--workers N] [--shard i/N] [--resume OUT.ndjson] > OUT.ndjson',
  ],
  notes: [
    'job:    {"id", "chair", "body": {"sex", "stature_m", "mass_kg", ...} | "avatar": "me.glb", "seat"?, "material"?, "optimizer"?, "scale"?}',
    'result: {"id", "ok": true, "scores", "pressure", "pose"} | {"id", "ok": false, "error": {"code", "message"}}',
    'Files are read only under --root (default: the current folder); relative paths resolve against it.',
    'With --resume, append to the same file: chairfit batch jobs.ndjson --resume out.ndjson >> out.ndjson',
  ],
  positionals: { max: 1 },
  options: {
    workers: { type: 'string', value: 'N', help: `worker threads, one wasm core each (default ${defaultWorkers()}: the cores, at most 8)` },
    shard: { type: 'string', value: 'i/N', help: 'run only shard i of N (a stable hash of the job id), e.g. one per machine' },
    resume: { type: 'string', value: 'OUT.ndjson', help: 'skip the jobs whose id is already in this output' },
    root: { type: 'string', value: 'DIR', help: 'the folder jobs may read (default: the current folder)' },
    chairs: { type: 'string', value: 'DIR', help: 'with --bodies: every .glb/.gltf under DIR times every body' },
    bodies: { type: 'string', value: 'FILE.json', help: 'with --chairs: [{"name", "sex", "stature_m", "mass_kg"} | {"name", "avatar"}]' },
    material: { type: 'string', value: 'M', help: 'with --chairs: the seat material of every job' },
  },
  async run({ values, positionals }) {
    const root = values.root ?? process.cwd();
    try {
      if (!statSync(root).isDirectory()) throw new Error();
    } catch {
      throw new UsageError(`batch: --root ${root}: no such folder`);
    }
    const workers = numberOption(values, 'workers', { command: 'batch', integer: true }) ?? defaultWorkers();
    const shard = values.shard !== undefined ? parseShard(values.shard) : null;
    let items;
    if (values.chairs !== undefined || values.bodies !== undefined) {
      if (values.chairs === undefined || values.bodies === undefined) throw new UsageError('batch: --chairs and --bodies go together');
      if (positionals.length) throw new UsageError('batch: give either JOBS.ndjson or --chairs DIR --bodies bodies.json');
      items = matrixJobs(values.chairs, values.bodies, root, values.material !== undefined ? { material: values.material } : {});
    } else {
      if (!positionals[0]) throw new UsageError('batch: give JOBS.ndjson (or - for stdin), or --chairs DIR --bodies bodies.json');
      if (values.material !== undefined) throw new UsageError('batch: --material goes with --chairs (a job names its own "material")');
      items = await readJobLines(positionals[0]);
    }
    const done = values.resume !== undefined ? await idsIn(values.resume) : new Set();
    if (values.resume !== undefined) guardResumeTarget(values.resume);
    const seen = new Set();
    let duplicates = 0;
    const todo = items.filter((it) => {
      if (it.error) return inShard(`line ${it.line}`, shard) && !done.has(idKey(`line ${it.line}`));
      const id = it.job?.id;
      if (id === undefined || id === null) return inShard(`line ${it.line}`, shard);
      const key = idKey(id);
      if (seen.has(key)) { ++duplicates; return false; }
      seen.add(key);
      return inShard(id, shard) && !done.has(key);
    });
    if (duplicates) process.stderr.write(`chairfit: batch: ${duplicates} job${duplicates === 1 ? '' : 's'} repeat an earlier id and were skipped\n`);
    const progress = new Progress(todo.length, { skipped: items.length - todo.length });
    await runJobs(todo, {
      workers, root,
      onResult: (result) => {
        process.stdout.write(JSON.stringify(result) + '\n');
        progress.tick(result.ok);
      },
    });
    progress.end();
  },
};

/** With --resume appending to the same file: a last line cut short by an interrupted run is ended first. */
function guardResumeTarget(path) {
  let out, res;
  try {
    out = fstatSync(1);
    res = statSync(path);
  } catch {
    return;  // stdout is not a file, or there is no earlier output
  }
  if (out.ino !== res.ino || out.dev !== res.dev || res.size === 0) return;
  const fd = openSync(path, 'r');
  const last = Buffer.alloc(1);
  readSync(fd, last, 0, 1, res.size - 1);
  closeSync(fd);
  if (last[0] !== 0x0a) process.stdout.write('\n');
}
