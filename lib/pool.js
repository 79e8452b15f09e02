// A pool of worker threads (lib/worker.js), each holding one session (one wasm core). Calls queue in order and
// go to the first idle thread; a thread that dies fails only the call it was running and is replaced. Idle
// threads do not keep the process alive.
import { Worker } from 'node:worker_threads';
import { availableParallelism } from 'node:os';
import { ChairfitError } from './errors.js';

const WORKER_URL = new URL('./worker.js', import.meta.url);

/** A sensible default: one thread per core, at most 8 (each holds a wasm instance of up to 2 GB). */
export function defaultWorkers() {
  return Math.max(1, Math.min(8, availableParallelism()));
}

export class ThreadPool {
  /** size: threads (started when first needed); root: the folder their sessions may read (null: any path). */
  constructor(size = defaultWorkers(), { root = null } = {}) {
    this.size = Math.max(1, size);
    this.root = root;
    this.threads = [];
    this.waiting = [];
    this.nextId = 1;
    this.closed = false;
  }

  /** Runs op(...args) in a thread (see lib/worker.js OPS): resolves with its value, rejects with a ChairfitError. */
  run(op, ...args) {
    if (this.closed) return Promise.reject(new ChairfitError('closed', 'chairfit: the thread pool is closed'));
    return new Promise((resolve, reject) => {
      this.waiting.push({ op, args, resolve, reject });
      this.dispatch();
    });
  }

  dispatch() {
    while (this.waiting.length) {
      let t = this.threads.find((x) => !x.call);
      if (!t && this.threads.length < this.size) t = this.spawn();
      if (!t) return;
      const call = this.waiting.shift();
      call.rid = this.nextId++;
      t.call = call;
      t.worker.ref();
      t.worker.postMessage({ rid: call.rid, op: call.op, args: call.args });
    }
  }

  spawn() {
    const t = { worker: new Worker(WORKER_URL, { workerData: { root: this.root } }), call: null };
    t.worker.unref();
    t.worker.on('message', ({ rid, ok, value, error }) => {
      const call = t.call;
      if (!call || call.rid !== rid) return;
      t.call = null;
      t.worker.unref();
      if (ok) call.resolve(value);
      else call.reject(new ChairfitError(error.code, error.message));
      this.dispatch();
    });
    t.worker.on('error', (err) => this.lost(t, err));
    t.worker.on('exit', (code) => { if (!this.closed) this.lost(t, new Error(`exit code ${code}`)); });
    this.threads.push(t);
    return t;
  }

  /** A thread died (a V8 heap limit, a crash in the runtime): fail its call and let a new thread take the rest. */
  lost(t, err) {
    const i = this.threads.indexOf(t);
    if (i < 0) return;
    this.threads.splice(i, 1);
    t.worker.removeAllListeners();
    const call = t.call;
    t.call = null;
    if (call) call.reject(new ChairfitError('worker-died', `the thread running this died: ${String(err?.message ?? err).split('\n')[0]}`));
    this.dispatch();
  }

  /** Ends every thread (calls still running are rejected). */
  async close() {
    this.closed = true;
    const threads = this.threads.splice(0);
    for (const c of this.waiting.splice(0)) c.reject(new ChairfitError('closed', 'chairfit: the thread pool is closed'));
    await Promise.all(threads.map(async (t) => {
      t.worker.removeAllListeners('exit');
      const call = t.call;
      await t.worker.terminate();
      if (call) call.reject(new ChairfitError('closed', 'chairfit: the thread pool is closed'));
    }));
  }
}
