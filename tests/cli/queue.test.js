// `chairfit queue` on a real Redis (Debian's redis-server, started here on a free port and stopped after) under
// BullMQ: two workers, one killed in the middle of a job: every job finishes exactly once in the results, the
// killed worker's job finished by the other, and the results equal `chairfit batch` on the same jobs (which
// equal single `chairfit fit` runs: tests/cli/batch.test.js). Bad input fails at once with its reason; a
// missing file is retried with backoff, then failed with its reason; a job queued twice is kept once.
import { describe, it, expect, beforeAll, afterAll } from 'vitest';
import { mkdtempSync, mkdirSync, writeFileSync, rmSync } from 'node:fs';
import { spawn } from 'node:child_process';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { Queue } from 'bullmq';
import IORedis from 'ioredis';
import { chairfit, chairfitProcess } from './support/cli.js';
import { loadChairfitWithBodies } from '../../wasm/js/node.js';

let root, redisServer, url, redis;

const freePort = () => new Promise((resolve, reject) => {
  const s = createServer();
  s.once('error', reject);
  s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => resolve(port)); });
});

const lines = (text) => text.trim().split('\n').filter(Boolean).map((l) => JSON.parse(l));
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const exited = (p) => new Promise((resolve) => (p.exitCode !== null || p.signalCode !== null ? resolve(p.exitCode) : p.once('exit', (code) => resolve(code))));

beforeAll(async () => {
  root = mkdtempSync(join(tmpdir(), 'chairfit-queue-'));
  mkdirSync(join(root, 'chairs'));
  const core = await loadChairfitWithBodies();
  for (const kind of ['stool', 'dining']) writeFileSync(join(root, 'chairs', `${kind}.glb`), core.generateChair(core.defaultChairDesign(kind)).glb);
  const port = await freePort();
  redisServer = spawn('redis-server', ['--port', String(port), '--bind', '127.0.0.1', '--save', '', '--appendonly', 'no'], { stdio: 'ignore' });
  url = `redis://127.0.0.1:${port}`;
  redis = new IORedis(url, { maxRetriesPerRequest: null, retryStrategy: () => 100 });  // retries until the server is up
  redis.on('error', () => {});
  await redis.ping();
});

afterAll(async () => {
  await redis?.quit().catch(() => {});
  if (redisServer && redisServer.exitCode === null) {
    redisServer.kill('SIGTERM');
    await exited(redisServer);
  }
  if (root) rmSync(root, { recursive: true, force: true });
});

describe('chairfit queue', () => {
  it('two workers, one killed mid-job: every job finishes exactly once, as chairfit batch gives it', async () => {
    const bodies = [
      { sex: 'female', stature_m: 1.525, mass_kg: 53 }, { sex: 'male', stature_m: 1.756, mass_kg: 85.5 }, { sex: 'male', stature_m: 1.9, mass_kg: 100 },
    ];
    const jobs = ['stool', 'dining'].flatMap((k) => bodies.map((body, i) => ({ id: `${k}-${i}`, chair: `chairs/${k}.glb`, body })));
    writeFileSync(join(root, 'jobs.ndjson'), [...jobs, jobs[0]].map((j) => JSON.stringify(j)).join('\n') + '\n');  // the first twice
    const add = chairfit('queue', 'add', 'jobs.ndjson', '--redis', url, '--queue', 'kill', { cwd: root });
    expect(add.code, add.stderr).toBe(0);
    expect(add.stdout).toMatch(/queued 6 jobs on kill/);

    const args = ['queue', 'work', '--redis', url, '--queue', 'kill', '--concurrency', '1', '--lock-timeout-s', '4', '--exit-when-idle'];
    const a = chairfitProcess(args, { cwd: root });
    const b = chairfitProcess(args, { cwd: root });
    let bErr = '';
    b.stderr.on('data', (d) => { bErr += d; });
    // Kill worker a while it is fitting a job (its progress names its pid), after it finished at least one.
    const q = new Queue('kill', { connection: redis });
    let killedJob = null;
    const done = async () => (await q.getJobCounts('completed')).completed;
    for (let t = 0; t < 600 && !killedJob; ++t) {
      await sleep(250);
      if ((await done()) < 1) continue;
      for (const job of await q.getActive()) {
        if (job.progress?.worker === a.pid && job.progress?.stage === 'fitting') { killedJob = job.id; break; }
      }
    }
    expect(killedJob, 'worker a never held a job').toBeTruthy();
    a.kill('SIGKILL');
    await exited(a);
    expect(await exited(b), bErr).toBe(0);

    const r = chairfit('queue', 'results', '--redis', url, '--queue', 'kill', { cwd: root });
    expect(r.code, r.stderr).toBe(0);
    const results = lines(r.stdout);
    const ids = results.map((x) => x.id).sort();
    expect(ids).toEqual(jobs.map((j) => j.id).sort());       // each job once
    expect(results.every((x) => x.ok)).toBe(true);
    const counts = await q.getJobCounts('completed', 'failed', 'waiting', 'active');
    expect(counts).toMatchObject({ completed: 6, failed: 0, waiting: 0, active: 0 });
    const again = await q.getJob(killedJob);
    expect(again.attemptsStarted).toBeGreaterThanOrEqual(2);   // taken again after worker a died
    await q.close();

    const batch = chairfit('batch', 'jobs.ndjson', '--workers', '2', { cwd: root });
    expect(batch.code, batch.stderr).toBe(0);
    const byId = new Map(lines(batch.stdout).map((x) => [x.id, x]));
    for (const res of results) expect(res, res.id).toEqual(byId.get(res.id));
  });

  it('bad input fails at once with its reason, a missing file after its retries; a job queued twice is kept once', async () => {
    writeFileSync(join(root, 'bad.ndjson'), [
      JSON.stringify({ id: 'typo', chair: 'chairs/stool.glb', body: { sex: 'female', stature_m: 1.6, mass_kg: 60 }, matrial: 'wood' }),
      JSON.stringify({ id: 'late', chair: 'chairs/not-yet.glb', body: { sex: 'female', stature_m: 1.6, mass_kg: 60 } }),
      'not json',
    ].join('\n') + '\n');
    const add = chairfit('queue', 'add', 'bad.ndjson', '--redis', url, '--queue', 'bad', '--attempts', '3', '--backoff-ms', '100', { cwd: root });
    expect(add.code, add.stderr).toBe(0);
    expect(add.stdout).toMatch(/queued 2 jobs/);
    expect(add.stderr).toMatch(/line 3: not JSON: not queued/);
    expect(chairfit('queue', 'add', 'bad.ndjson', '--redis', url, '--queue', 'bad', { cwd: root }).stdout).toMatch(/queued 0 jobs on bad \(2 already queued, kept once\)/);
    const w = chairfit('queue', 'work', '--redis', url, '--queue', 'bad', '--concurrency', '1', '--exit-when-idle', { cwd: root });
    expect(w.code, w.stderr).toBe(0);
    const results = new Map(lines(chairfit('queue', 'results', '--redis', url, '--queue', 'bad', { cwd: root }).stdout).map((x) => [x.id, x]));
    expect(results.get('typo')).toMatchObject({ ok: false, error: { code: 'bad-job' } });
    expect(results.get('late')).toMatchObject({ ok: false, error: { code: 'file-not-found', message: 'chairs/not-yet.glb: no such file' } });
    const q = new Queue('bad', { connection: redis });
    const failed = new Map((await q.getFailed()).map((j) => [j.data.job.id, j]));
    expect(failed.get('typo').attemptsMade).toBe(1);                       // not retried
    expect(failed.get('typo').failedReason).toMatch(/^bad-job: .*"matrial" \(did you mean "material"\?\)/);
    expect(failed.get('late').attemptsMade).toBe(3);                       // retried twice
    expect(failed.get('late').failedReason).toBe('file-not-found: chairs/not-yet.glb: no such file');
    await q.close();
    const status = JSON.parse(chairfit('queue', 'status', '--redis', url, '--queue', 'bad').stdout);
    expect(status).toMatchObject({ completed: 0, failed: 2, results: 2 });
  });

  it('refuses a bad URL, an unreachable Redis and options of another subcommand with exit 2 and one line', async () => {
    const one = (r) => { expect(r.code).toBe(2); expect(r.stderr.trim().split('\n')).toHaveLength(1); return r.stderr; };
    expect(one(chairfit('queue', 'status', '--redis', 'http://x'))).toMatch(/--redis must be a redis:\/\/ URL/);
    expect(one(chairfit('queue', 'status', '--redis', `redis://127.0.0.1:${await freePort()}`))).toMatch(/cannot reach Redis/);
    expect(one(chairfit('queue', 'add', 'jobs.ndjson', '--redis', url, '--concurrency', '2', { cwd: root }))).toMatch(/--concurrency is not an option of queue add/);
    expect(one(chairfit('queue', 'results'))).toMatch(/give --redis URL/);
  });
});
