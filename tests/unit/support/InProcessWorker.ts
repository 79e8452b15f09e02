// A "worker" that runs the real handlers in this process, asynchronously and in order, cloning messages
// with their transfer lists as postMessage does; terminate() silences it (a late answer goes nowhere).
import type { WorkerLike } from '../../../web/src/CoreClient';
import type { WorkerRequest, WorkerResponse } from '../../../web/src/protocol';
import { handleRequest } from '../../../web/src/workerHandlers';
import type { Chairfit } from '../../../wasm/js/chairfit.js';

export class InProcessWorker implements WorkerLike {
  onmessage: ((event: MessageEvent<WorkerResponse>) => void) | null = null;
  onerror: ((event: ErrorEvent) => void) | null = null;
  private queue: Promise<void> = Promise.resolve();
  private terminated = false;
  constructor(private readonly core: Promise<Chairfit>) {}
  postMessage(message: WorkerRequest, transfer: Transferable[]): void {
    const data = structuredClone(message, { transfer });
    this.queue = this.queue.then(() => new Promise((r) => setTimeout(r, 1))).then(() => handleRequest(this.core, data, (m, t = []) => {
      if (this.terminated) return;
      const copy = structuredClone(m, { transfer: t });
      setTimeout(() => { if (!this.terminated) this.onmessage?.({ data: copy } as MessageEvent<WorkerResponse>); }, 0);
    }));
  }
  terminate(): void { this.terminated = true; }
}
