// Batch fitting on one machine: jobs spread over worker threads, each holding one wasm core (lib/session.js),
// results handed back as they finish (in any order). A bad job is an ok: false result; a worker thread that
// dies fails only the job it was running and is replaced.
import { createReadStream, readdirSync, statSync } from 'node:fs';
import { createInterface } from 'node:readline';
import { createHash } from 'node:crypto';
import { join, relative, resolve, isAbsolute, extname, sep } from 'node:path';
import { checkBody, failedResult } from './jobs.js';
import { inputError, describeError } from './errors.js';
import { ThreadPool, defaultWorkers } from './pool.js';
import { readJsonFile } from './json-files.js';

export { defaultWorkers };

/**
 * Runs jobs ({job} items as readJobLines gives them, or {line, error} placeholders for unparsable lines) on
 * `workers` threads; calls onResult(result) as each finishes (in any order). `root`: the folder jobs may
 * read. Resolves when all are done; never rejects for a job's sake.
 */
export async function runJobs(items, { workers = defaultWorkers(), root = process.cwd(), onResult = () => {} } = {}) {
  const real = items.filter((it) => !it.error).length;
  const pool = new ThreadPool(Math.max(1, Math.min(workers, real)), { root });
  try {
    await Promise.all(items.map(async (item) => {
      if (item.error) {
        onResult({ id: `line ${item.line}`, ok: false, error: item.error });
        return;
      }
      const job = item.job;
      let result;
      try {
        result = await pool.run('job', job);
      } catch (e) {
        result = failedResult(job && typeof job === 'object' ? job.id ?? null : null, describeError(e));
      }
      onResult(result);
    }));
  } finally {
    await pool.close();
  }
}

/** Jobs from an NDJSON file ('-' = stdin): [{line, job} | {line, error}], blank lines skipped. */
export async function readJobLines(path) {
  const input = path === '-' ? process.stdin : createReadStream(path);
  const out = [];
  const opened = new Promise((res, rej) => { input.once('error', rej); if (path === '-') res(); else input.once('open', res); });
  try {
    await opened;
  } catch (e) {
    throw inputError(e.code === 'ENOENT' ? 'file-not-found' : 'file-error', `batch: ${path}: ${e.code === 'ENOENT' ? 'no such file' : e.code === 'EISDIR' ? 'is a directory' : `cannot read it (${e.code})`}`);
  }
  let n = 0;
  for await (const raw of createInterface({ input, crlfDelay: Infinity })) {
    ++n;
    const line = raw.trim();
    if (line === '') continue;
    try {
      out.push({ line: n, job: JSON.parse(line) });
    } catch {
      out.push({ line: n, error: { code: 'bad-job', message: `${path} line ${n}: not JSON` } });
    }
  }
  return out;
}

/** The ids already in an earlier output (for --resume): every parsable line's id. */
export async function idsIn(path) {
  const ids = new Set();
  let stream;
  try {
    statSync(path);
  } catch {
    return ids;  // nothing done yet
  }
  stream = createReadStream(path);
  for await (const raw of createInterface({ input: stream, crlfDelay: Infinity })) {
    try {
      const r = JSON.parse(raw);
      if (r && r.id !== undefined && r.id !== null) ids.add(typeof r.id === 'string' ? `s:${r.id}` : `n:${r.id}`);
    } catch {
      // a line cut short by an interrupted run: that job runs again
    }
  }
  return ids;
}

export const idKey = (id) => (typeof id === 'string' ? `s:${id}` : `n:${id}`);

/** Parses "i/N" (1 <= i <= N): {index: i - 1, count: N}. */
export function parseShard(text) {
  const m = /^(\d+)\/(\d+)$/.exec(String(text));
  const i = m ? Number(m[1]) : NaN, n = m ? Number(m[2]) : NaN;
  if (!m || n < 1 || i < 1 || i > n) throw inputError('invalid-input', `batch: --shard must be i/N with 1 <= i <= N (e.g. 2/4), not '${text}'`);
  return { index: i - 1, count: n };
}

/** Whether a job id falls in a shard: a stable hash of the id, so shards do not change when lines move. */
export function inShard(id, shard) {
  if (!shard || shard.count === 1) return true;
  const h = createHash('sha1').update(String(id)).digest();
  return h.readUInt32BE(0) % shard.count === shard.index;
}

const MODEL_EXTENSIONS = new Set(['.glb', '.gltf']);

/**
 * The full matrix: every .glb/.gltf under `chairsDir` (sorted, subfolders included) times every body of
 * bodies.json ([{name, sex, stature_m, mass_kg, ...} | {name, avatar, stature_m?}]); chair paths relative
 * to `root`, job ids "chair|body". `extra` is merged into each job (e.g. {material}).
 */
export function matrixJobs(chairsDir, bodiesFile, root, extra = {}) {
  const bodies = readJsonFile(bodiesFile, 'batch');
  if (!Array.isArray(bodies) || bodies.length === 0) throw inputError('invalid-input', `batch: ${bodiesFile}: give a list of bodies`);
  const named = bodies.map((b, i) => {
    const where = `batch: ${bodiesFile}: body ${i + 1}`;
    if (!b || typeof b !== 'object') throw inputError('invalid-input', `${where}: not an object`);
    const { name, avatar, ...rest } = b;
    if (typeof name !== 'string' || name === '') throw inputError('invalid-input', `${where}: needs a "name"`);
    if (avatar !== undefined) return { name, avatar: rest.stature_m ? { file: avatar, stature_m: rest.stature_m } : avatar };
    return { name, body: checkBody(rest, `${where} (${name})`) };
  });
  const names = new Set();
  for (const b of named) {
    if (names.has(b.name)) throw inputError('invalid-input', `batch: ${bodiesFile}: two bodies are named "${b.name}"`);
    names.add(b.name);
  }
  const chairs = [];
  const walk = (dir) => {
    let entries;
    try {
      entries = readdirSync(dir, { withFileTypes: true });
    } catch (e) {
      throw inputError('file-error', `batch: ${dir}: ${e.code === 'ENOENT' ? 'no such folder' : `cannot read it (${e.code})`}`);
    }
    for (const e of entries.sort((a, b) => a.name.localeCompare(b.name))) {
      const p = join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else if (MODEL_EXTENSIONS.has(extname(e.name).toLowerCase())) chairs.push(p);
    }
  };
  walk(chairsDir);
  if (chairs.length === 0) throw inputError('invalid-input', `batch: ${chairsDir}: no .glb or .gltf files`);
  const jobs = [];
  for (const chairPath of chairs) {
    const rel = relative(resolve(root), resolve(chairPath));
    if (rel.startsWith('..') || isAbsolute(rel)) throw inputError('outside-root', `batch: ${chairsDir}: outside the folder jobs may read (${root})`);
    const chair = rel.split(sep).join('/');
    for (const b of named) jobs.push({ line: null, job: { id: `${chair}|${b.name}`, chair, ...(b.body ? { body: b.body } : { avatar: b.avatar }), ...extra } });
  }
  return jobs;
}
