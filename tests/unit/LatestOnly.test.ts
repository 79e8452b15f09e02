// LatestOnly: one run at a time, the newest waiting value replaces older ones; and Debounce (Debounce.ts).
import { afterEach, describe, expect, it, vi } from 'vitest';
import { Debounce } from '../../web/src/Debounce';
import { LatestOnly } from '../../web/src/LatestOnly';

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
});

describe('Debounce', () => {
  afterEach(() => { vi.useRealTimers(); });
  it('calls once, with the last value, after the delay; flush() calls at once', () => {
    vi.useFakeTimers();
    const calls: string[] = [];
    const d = new Debounce<string>(150, (v) => calls.push(v));
    d.push('a'); vi.advanceTimersByTime(100);
    d.push('b'); vi.advanceTimersByTime(149);
    expect(calls).toEqual([]);
    vi.advanceTimersByTime(1);
    expect(calls).toEqual(['b']);
    d.push('c');
    expect(d.pending).toBe(true);
    d.flush();
    expect(calls).toEqual(['b', 'c']);
    d.flush();
    expect(calls).toEqual(['b', 'c']);
    d.push('d'); d.cancel(); vi.advanceTimersByTime(500);
    expect(calls).toEqual(['b', 'c']);
  });
});
