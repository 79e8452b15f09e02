// LatestOnly: one run at a time, the newest waiting value replaces older ones; with dropStale only the
// latest run's answer (result or error) comes through; supersede() and mark(). Latest: tickets.
import { describe, expect, it, vi } from 'vitest';
import { Latest, LatestOnly } from '../../web/src/LatestOnly';

function deferred<T>() {
  let resolve!: (v: T) => void, reject!: (e: unknown) => void;
  const promise = new Promise<T>((res, rej) => { resolve = res; reject = rej; });
  return { promise, resolve, reject };
}

describe('LatestOnly', () => {
  it('runs the first value at once, then only the latest of those that came while it ran', async () => {
    const runs: number[] = [];
    const gates = new Map<number, ReturnType<typeof deferred<string>>>();
    const l = new LatestOnly<number, string>((v) => { runs.push(v); const d = deferred<string>(); gates.set(v, d); return d.promise; });
    const p1 = l.run(1), p2 = l.run(2), p3 = l.run(3);
    expect(runs).toEqual([1]);
    expect(l.busy).toBe(true);
    await expect(p2).resolves.toEqual({ status: 'superseded' });
    gates.get(1)!.resolve('one');
    await expect(p1).resolves.toEqual({ status: 'done', result: 'one' });
    await vi.waitFor(() => expect(runs).toEqual([1, 3]));
    gates.get(3)!.resolve('three');
    await expect(p3).resolves.toEqual({ status: 'done', result: 'three' });
    await vi.waitFor(() => expect(l.busy).toBe(false));
  });

  it('passes a failure to its caller and goes on with the next value', async () => {
    let n = 0;
    const l = new LatestOnly<number, number>(async (v) => { n++; if (v < 0) throw new Error('negative'); return v * 2; });
    const bad = l.run(-1);
    const good = l.run(4);
    await expect(bad).rejects.toThrow('negative');
    await expect(good).resolves.toEqual({ status: 'done', result: 8 });
    expect(n).toBe(2);
  });

  it('clear() drops the waiting value', async () => {
    const d = deferred<number>();
    const l = new LatestOnly<number, number>(() => d.promise);
    const a = l.run(1), b = l.run(2);
    l.clear();
    await expect(b).resolves.toEqual({ status: 'superseded' });
    d.resolve(1);
    await expect(a).resolves.toEqual({ status: 'done', result: 1 });
  });

  it('with dropStale, a run that finishes after a newer value came settles as superseded, result or error', async () => {
    const gates: ReturnType<typeof deferred<string>>[] = [];
    const l = new LatestOnly<number, string>(() => { const d = deferred<string>(); gates.push(d); return d.promise; }, { dropStale: true });
    const p1 = l.run(1), p2 = l.run(2);
    gates[0].resolve('one');
    await expect(p1).resolves.toEqual({ status: 'superseded' });
    await vi.waitFor(() => expect(gates).toHaveLength(2));
    const p3 = l.run(3);  // while 2 runs
    gates[1].reject(new Error('two failed'));
    await expect(p2).resolves.toEqual({ status: 'superseded' });
    await vi.waitFor(() => expect(gates).toHaveLength(3));
    gates[2].reject(new Error('three failed'));
    await expect(p3).rejects.toThrow('three failed');
    expect(l.busy).toBe(false);
  });

  it('supersede() drops the value waiting and, with dropStale, the run in flight; mark() turns stale with it', async () => {
    const gates: ReturnType<typeof deferred<number>>[] = [];
    const seen: boolean[] = [];
    const l = new LatestOnly<number, number>((_v, ticket) => { const d = deferred<number>(); gates.push(d); return d.promise.then((x) => { seen.push(ticket()); return x; }); }, { dropStale: true });
    const a = l.run(1), b = l.run(2);
    const mark = l.mark();
    expect(mark()).toBe(true);
    l.supersede();
    expect(mark()).toBe(false);
    await expect(b).resolves.toEqual({ status: 'superseded' });
    gates[0].resolve(1);
    await expect(a).resolves.toEqual({ status: 'superseded' });
    expect(seen).toEqual([false]);  // the task's own ticket said so too
    expect(gates).toHaveLength(1);   // 2 never ran
    const c = l.run(3);
    expect(l.mark()()).toBe(true);
    gates[1].resolve(3);
    await expect(c).resolves.toEqual({ status: 'done', result: 3 });
    expect(seen).toEqual([false, true]);
  });

  it('busy is already up to date when the caller hears of its run', async () => {
    const d = deferred<number>();
    const l = new LatestOnly<number, number>(() => d.promise);
    const done = l.run(1).then(() => l.busy);
    d.resolve(1);
    await expect(done).resolves.toBe(false);
  });
});

describe('Latest', () => {
  it('each take() makes the tickets before it stale; peek() does not; supersede() makes all stale', () => {
    const latest = new Latest();
    const a = latest.take();
    expect(a()).toBe(true);
    const b = latest.take();
    expect([a(), b()]).toEqual([false, true]);
    const p = latest.peek();
    expect([b(), p()]).toEqual([true, true]);
    latest.supersede();
    expect([b(), p()]).toEqual([false, false]);
  });
});
