// Fits in a row: in order, one at a time, errors kept as outcomes, a cancel ends the batch.
import { describe, expect, it } from 'vitest';
import { runBatch, runPooled } from '../../web/src/batch';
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

describe('runPooled', () => {
  const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

  it('runs `lanes` items at a time, a free lane taking the next item; outcomes in the items\' order', async () => {
    let running = 0, most = 0;
    const lanesOf: number[] = [];
    const ms = [250, 5, 5, 5, 20, 5];
    const result = await runPooled(ms.map((m, i) => ({ i, m })), 2, async (item, _index, lane) => {
      running++; most = Math.max(most, running);
      lanesOf[item.i] = lane;
      await sleep(item.m);
      running--;
      if (item.i === 3) throw new Error('no seat');
      return item.i * 10;
    });
    expect(most).toBe(2);
    expect(result.cancelled).toBe(false);
    expect(result.outcomes.map((o) => (o.ok ? o.value : (o.error as Error).message))).toEqual([0, 10, 20, 'no seat', 40, 50]);
    // The slow first item keeps lane 0; lane 1 takes the quick ones meanwhile.
    expect(lanesOf.slice(0, 4)).toEqual([0, 1, 1, 1]);
  });

  it('reports starts with the items running and ends with the count ended', async () => {
    const log: string[] = [];
    await runPooled(['a', 'b', 'c'], 2, async (x) => { await sleep(x === 'a' ? 250 : 5); return x; }, {
      onStart: (i, n, item, running) => log.push(`start ${i + 1}/${n} ${item} [${running.join('')}]`),
      onEnd: (ended, n, running) => log.push(`end ${ended}/${n} [${running.join('')}]`),
    });
    expect(log).toEqual(['start 1/3 a [a]', 'start 2/3 b [ab]', 'end 1/3 [a]', 'start 3/3 c [ac]', 'end 2/3 [a]', 'end 3/3 []']);
  });

  it('a cancel ends it: nothing more starts, the items running are dropped, those done are kept', async () => {
    const controller = new AbortController();
    const started: number[] = [];
    const result = await runPooled([0, 1, 2, 3, 4], 2, async (i) => {
      started.push(i);
      if (i === 2) { controller.abort(); throw new CoreError('cancelled', 'chairfit: cancelled'); }
      await sleep(i === 1 ? 30 : 1);
      return i;
    }, { signal: controller.signal });
    expect(result.cancelled).toBe(true);
    expect(started).toEqual([0, 1, 2]);
    expect(result.outcomes).toEqual([{ item: 0, ok: true, value: 0 }]);
  });

  it('more lanes than items runs each item once; no items, no lanes', async () => {
    const seen: number[] = [];
    const r = await runPooled([7], 4, async (x) => { seen.push(x); return x; });
    expect(seen).toEqual([7]);
    expect(r.outcomes).toHaveLength(1);
    expect(await runPooled([], 3, async () => 1)).toEqual({ outcomes: [], cancelled: false });
  });
});
