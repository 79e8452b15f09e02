// The page's analysis queue (web/src/embed/TaskQueue.ts): one task at a time, the most urgent first (lowest
// priority number, ties in the order added), tasks nobody wants any more dropped unrun, failures passed on.
import { describe, expect, it } from 'vitest';
import { TaskQueue } from '../../web/src/embed/TaskQueue';

/** A task that finishes when its `finish` is called, recording when it started. */
function gate(log: string[], name: string): { run: () => Promise<string>; finish: () => void } {
  let finish = (): void => {};
  const run = (): Promise<string> => { log.push(name); return new Promise((r) => { finish = () => r(name); }); };
  return { run, finish: () => finish() };
}
const tick = (): Promise<void> => new Promise((r) => setTimeout(r, 0));

describe('TaskQueue', () => {
  it('runs one task at a time and then the most urgent waiting one', async () => {
    const q = new TaskQueue(1);
    const log: string[] = [];
    const a = gate(log, 'a'), b = gate(log, 'b'), c = gate(log, 'c'), d = gate(log, 'd');
    const priority = { b: 300, c: 0, d: 300 };
    const pa = q.add(a.run);
    const pb = q.add(b.run, { priority: () => priority.b });
    const pc = q.add(c.run, { priority: () => priority.c });
    const pd = q.add(d.run, { priority: () => priority.d });
    await tick();
    expect(log).toEqual(['a']);
    expect(q.runningCount).toBe(1);
    expect(q.waitingCount).toBe(3);
    a.finish();
    await expect(pa).resolves.toEqual({ ran: true, value: 'a' });
    await tick();
    expect(log).toEqual(['a', 'c']);  // c is nearest
    priority.d = 10;                  // d scrolled nearer while c ran: asked again at the pick
    c.finish();
    await pc;
    await tick();
    expect(log).toEqual(['a', 'c', 'd']);
    d.finish();
    await pd;
    await tick();
    b.finish();
    await expect(pb).resolves.toEqual({ ran: true, value: 'b' });
    expect(log).toEqual(['a', 'c', 'd', 'b']);
  });

  it('keeps the order added among equal priorities', async () => {
    const q = new TaskQueue(1);
    const log: string[] = [];
    const gates = ['a', 'b', 'c', 'd'].map((n) => gate(log, n));
    const done = gates.map((g) => q.add(g.run, { priority: () => 5 }));
    for (const g of gates) { await tick(); g.finish(); }
    await Promise.all(done);
    expect(log).toEqual(['a', 'b', 'c', 'd']);
  });

  it('drops a task no longer wanted when its turn comes, without running it', async () => {
    const q = new TaskQueue(1);
    const log: string[] = [];
    const a = gate(log, 'a'), b = gate(log, 'b'), c = gate(log, 'c');
    let wanted = true;
    q.add(a.run);
    const pb = q.add(b.run, { stillWanted: () => wanted });
    const pc = q.add(c.run);
    wanted = false;
    a.finish();
    await expect(pb).resolves.toEqual({ ran: false });
    await tick();
    c.finish();
    await pc;
    expect(log).toEqual(['a', 'c']);
  });

  it('passes a failure to its caller and goes on with the next task', async () => {
    const q = new TaskQueue(1);
    const failing = q.add(() => Promise.reject(new Error('no seat')));
    const thrown = q.add(() => { throw new Error('thrown'); });
    const next = q.add(() => Promise.resolve(7));
    await expect(failing).rejects.toThrow('no seat');
    await expect(thrown).rejects.toThrow('thrown');
    await expect(next).resolves.toEqual({ ran: true, value: 7 });
    expect(q.runningCount).toBe(0);
  });

  it('runs up to its concurrency at once', async () => {
    const q = new TaskQueue(2);
    const log: string[] = [];
    const gates = ['a', 'b', 'c'].map((n) => gate(log, n));
    gates.forEach((g) => q.add(g.run));
    await tick();
    expect(log).toEqual(['a', 'b']);
    gates[0].finish();
    await tick(); await tick();
    expect(log).toEqual(['a', 'b', 'c']);
  });

  it('is one queue for the page', () => {
    expect(TaskQueue.analyses()).toBe(TaskQueue.analyses());
  });
});
