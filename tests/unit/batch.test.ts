// Fits in a row: in order, one at a time, errors kept as outcomes, a cancel ends the batch.
import { describe, expect, it } from 'vitest';
import { runBatch } from '../../web/src/batch';
import { CoreError } from '../../web/src/CoreClient';

describe('runBatch', () => {
  it('runs the items one at a time, in order, reporting each before it runs; a failure is an outcome', async () => {
    const log: string[] = [];
    let running = 0;
    const result = await runBatch(['a', 'b', 'c'], async (item) => {
      running++;
      expect(running).toBe(1);
      log.push(`run ${item}`);
      await new Promise((r) => setTimeout(r, 2));
      running--;
      if (item === 'b') throw new Error('no seat');
      return item.toUpperCase();
    }, { onStart: (i, n, item) => log.push(`start ${i + 1}/${n} ${item}`) });
    expect(log).toEqual(['start 1/3 a', 'run a', 'start 2/3 b', 'run b', 'start 3/3 c', 'run c']);
    expect(result.cancelled).toBe(false);
    expect(result.outcomes.map((o) => (o.ok ? o.value : (o.error as Error).message))).toEqual(['A', 'no seat', 'C']);
  });

  it('an abort ends the batch: the item in flight is dropped, the rest do not run', async () => {
    const controller = new AbortController();
    const ran: number[] = [];
    const result = await runBatch([0, 1, 2, 3], async (i) => {
      ran.push(i);
      if (i === 1) {
        controller.abort();
        throw new CoreError('cancelled', 'chairfit: cancelled');
      }
      return i;
    }, { signal: controller.signal });
    expect(ran).toEqual([0, 1]);
    expect(result).toEqual({ outcomes: [{ item: 0, ok: true, value: 0 }], cancelled: true });
  });

  it('a request cancelled by someone else (the worker restarted) ends it too; an aborted signal runs nothing', async () => {
    const r = await runBatch([1, 2], async () => { throw new CoreError('cancelled', 'chairfit: cancelled'); });
    expect(r).toEqual({ outcomes: [], cancelled: true });
    const c = new AbortController();
    c.abort();
    let calls = 0;
    expect(await runBatch([1], async () => ++calls, { signal: c.signal })).toEqual({ outcomes: [], cancelled: true });
    expect(calls).toBe(0);
  });
});
