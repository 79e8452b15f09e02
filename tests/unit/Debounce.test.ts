// Debounce (web/src/Debounce.ts): one call with the last value after the pause; flush() and cancel().
import { afterEach, describe, expect, it, vi } from 'vitest';
import { Debounce } from '../../web/src/Debounce';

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
