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
