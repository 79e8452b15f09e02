// The pool of core workers (web/src/WorkerPool.ts): the page's own worker and extra ones started on the
// first job and kept for the next, the fits spread over them, the body data sent once to each, the size
// from the device's processors (capped), the extra workers stopped after a while without a job.
import { describe, expect, it } from 'vitest';
import type { BodyData, CoreClient } from '../../web/src/CoreClient';
import { MAX_POOL_WORKERS, WorkerPool, poolSize } from '../../web/src/WorkerPool';

/** A stand-in for a CoreClient: counts its body-data loads and fits, and whether it was stopped. */
function fakeClient(name: string) {
  const c = {
    name, bodyLoads: 0, fits: [] as number[], disposed: false, ensured: null as Promise<void> | null,
    ensureBodyData(load: () => Promise<BodyData>) {
      c.ensured ??= load().then(() => { c.bodyLoads++; });
      return c.ensured;
    },
    dispose() { c.disposed = true; },
  };
  return c;
}
type Fake = ReturnType<typeof fakeClient>;
const asClient = (f: Fake) => f as unknown as CoreClient;
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));
const bodyData = async (): Promise<BodyData> => ({ pack: new Uint8Array(4), calibration: '{}' });

describe('poolSize', () => {
  it('is the logical processors, capped, at least one; a forced size wins', () => {
    expect(poolSize(2)).toBe(2);
    expect(poolSize(16)).toBe(MAX_POOL_WORKERS);
    expect(poolSize(0)).toBe(1);
    expect(poolSize(8, 1)).toBe(1);
    expect(poolSize(8, 3)).toBe(3);
    expect(poolSize(8, 0)).toBe(4);
  });
});

describe('WorkerPool', () => {
  it('spreads the items over the page\'s worker and extra ones, each getting the body data once', async () => {
    const main = fakeClient('main');
    const spawned: Fake[] = [];
    const pool = new WorkerPool(asClient(main), () => { const c = fakeClient(`extra${spawned.length}`); spawned.push(c); return asClient(c); }, 3, Infinity);
    const job = () => pool.run([0, 1, 2, 3, 4, 5], async (client, item) => {
      (client as unknown as Fake).fits.push(item);
      await sleep(5);
      return item * 2;
    }, { bodyData });
    const r1 = await job();
    expect(r1.workers).toBe(3);
    expect(r1.outcomes.map((o) => o.ok && o.value)).toEqual([0, 2, 4, 6, 8, 10]);
    expect(spawned).toHaveLength(2);
    const all = [main, ...spawned];
    expect(all.every((c) => c.fits.length > 0)).toBe(true);
    expect(all.flatMap((c) => c.fits).sort()).toEqual([0, 1, 2, 3, 4, 5]);
    // A second job reuses the same workers: none started, no body data sent again.
    await job();
    expect(spawned).toHaveLength(2);
    expect(all.map((c) => c.bodyLoads)).toEqual([1, 1, 1]);
  });

  it('a job of one item uses one worker (no extra one started)', async () => {
    const main = fakeClient('main');
    let spawns = 0;
    const pool = new WorkerPool(asClient(main), () => { spawns++; return asClient(fakeClient('x')); }, 4, Infinity);
    const r = await pool.run(['only'], async () => 'done');
    expect(r.workers).toBe(1);
    expect(spawns).toBe(0);
  });

  it('stops the extra workers after the idle time, keeps the page\'s own, and starts them again for the next job', async () => {
    const main = fakeClient('main');
    const spawned: Fake[] = [];
    const pool = new WorkerPool(asClient(main), () => { const c = fakeClient('x'); spawned.push(c); return asClient(c); }, 2, 30);
    await pool.run([1, 2], async () => 1);
    expect(pool.started).toBe(2);
    await sleep(80);
    expect(spawned[0].disposed).toBe(true);
    expect(main.disposed).toBe(false);
    expect(pool.started).toBe(1);
    await pool.run([1, 2], async () => 1);
    expect(spawned).toHaveLength(2);
    pool.stopExtra();
  });

  it('a worker that cannot take the body data fails its items with that error; the others run', async () => {
    const main = fakeClient('main');
    const broken = fakeClient('broken');
    broken.ensureBodyData = () => Promise.reject(new Error('body data did not load'));
    const pool = new WorkerPool(asClient(main), () => asClient(broken), 2, Infinity);
    const r = await pool.run([1, 2, 3, 4], async (_c, x) => { await sleep(3); return x; }, { bodyData });
    const failed = r.outcomes.filter((o) => !o.ok);
    expect(failed.length).toBeGreaterThan(0);
    expect(failed.every((o) => !o.ok && (o.error as Error).message === 'body data did not load')).toBe(true);
    expect(r.outcomes.filter((o) => o.ok).length).toBeGreaterThan(0);
  });
});
