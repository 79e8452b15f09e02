// Several fits in a row (the saved bodies on one chair, one body on every catalogue chair): one at a
// time, in order, with the item about to run reported, stopped by an AbortSignal. A failed item is kept
// with its error and the batch goes on; a cancelled one ends the batch. No DOM (tests/unit/batch.test.ts).
import { isCancelled } from './CoreClient';

export type BatchOutcome<T, R> = { item: T; ok: true; value: R } | { item: T; ok: false; error: unknown };

export interface BatchResult<T, R> {
  /** one per item that ran to an end, in order */
  outcomes: BatchOutcome<T, R>[];
  /** true when the signal stopped the batch (the item running then is not in `outcomes`) */
  cancelled: boolean;
}

export interface BatchOptions<T> {
  signal?: AbortSignal;
  /** called before each item runs: its index (0-based), the count and the item */
  onStart?: (index: number, total: number, item: T) => void;
}

/** Runs `run` on each item in turn. Never rejects: errors are outcomes, a cancel ends the batch. */
export async function runBatch<T, R>(items: readonly T[], run: (item: T, index: number) => Promise<R>,
  options: BatchOptions<T> = {}): Promise<BatchResult<T, R>> {
  const outcomes: BatchOutcome<T, R>[] = [];
  const { signal, onStart } = options;
  for (let i = 0; i < items.length; i++) {
    if (signal?.aborted) return { outcomes, cancelled: true };
    const item = items[i];
    onStart?.(i, items.length, item);
    try {
      const value = await run(item, i);
      if (signal?.aborted) return { outcomes, cancelled: true };
      outcomes.push({ item, ok: true, value });
    } catch (error) {
      if (signal?.aborted || isCancelled(error)) return { outcomes, cancelled: true };
      outcomes.push({ item, ok: false, error });
    }
  }
  return { outcomes, cancelled: false };
}

export interface PooledOptions<T> {
  signal?: AbortSignal;
  /** called when an item starts on a lane: its index, the count, the item, and the items running now */
  onStart?: (index: number, total: number, item: T, running: readonly T[]) => void;
  /** called when an item ends (done or failed): how many ended, the count, the items still running */
  onEnd?: (ended: number, total: number, running: readonly T[]) => void;
}

/**
 * Runs `run` on each item with `lanes` of them at a time (one per worker of a pool): each lane takes the
 * next item as soon as its last one ends, so quick items do not wait for slow ones. The outcomes come back
 * in the items' order. A failed item is kept with its error and the others go on; a cancel (the signal, or
 * a request rejected as cancelled) ends the batch: nothing more starts, the items still running are not in
 * `outcomes`. Never rejects.
 */
export async function runPooled<T, R>(items: readonly T[], lanes: number, run: (item: T, index: number, lane: number) => Promise<R>,
  options: PooledOptions<T> = {}): Promise<BatchResult<T, R>> {
  const { signal, onStart, onEnd } = options;
  const results: (BatchOutcome<T, R> | undefined)[] = new Array(items.length);
  const running = new Set<number>();
  let next = 0, ended = 0, cancelled = Boolean(signal?.aborted);
  const runningItems = (): T[] => [...running].sort((a, b) => a - b).map((i) => items[i]);
  const lane = async (id: number): Promise<void> => {
    while (!cancelled && next < items.length) {
      const i = next++;
      running.add(i);
      onStart?.(i, items.length, items[i], runningItems());
      try {
        const value = await run(items[i], i, id);
        if (signal?.aborted) cancelled = true;
        else results[i] = { item: items[i], ok: true, value };
      } catch (error) {
        if (signal?.aborted || isCancelled(error)) cancelled = true;
        else results[i] = { item: items[i], ok: false, error };
      }
      running.delete(i);
      ended++;
      onEnd?.(ended, items.length, runningItems());
    }
  };
  await Promise.all(Array.from({ length: Math.max(1, Math.min(lanes, items.length)) }, (_, id) => lane(id)));
  return { outcomes: results.filter((o): o is BatchOutcome<T, R> => o !== undefined), cancelled };
}
