// The core's Web Worker: loads the wasm once and answers requests (protocol.ts) with workerHandlers.ts.
// self.onmessage is attached only when this file really runs as a worker.
import wasmUrl from '../../wasm/dist/chairfit_core.wasm?url';
import { loadChairfit, type Chairfit } from '../../wasm/js/chairfit.js';
import type { WorkerResponse } from './protocol';
import { browserDecoders } from './decoders';
import { errorResponse, handleRequest } from './workerHandlers';

interface WorkerScope {
  onmessage: ((event: MessageEvent<unknown>) => void) | null;
  postMessage(message: WorkerResponse, transfer?: Transferable[]): void;
}

declare const WorkerGlobalScope: { new (): unknown } | undefined;

const inWorker = typeof WorkerGlobalScope !== 'undefined' && typeof self !== 'undefined' && self instanceof WorkerGlobalScope;

if (inWorker) {
  const scope = self as unknown as WorkerScope;
  const post = (message: WorkerResponse, transfer: Transferable[] = []) => scope.postMessage(message, transfer);
  // Start loading right away so the first request does not wait for the download as well.
  const loading = loadChairfit({ locateFile: (path: string) => (path.endsWith('.wasm') ? wasmUrl : path) });
  let core: Chairfit | Promise<Chairfit> = loading;
  loading.then((c) => { core = c; }, () => { /* reported per request by handleRequest */ });
  // Requests are handled one at a time, in order.
  let queue: Promise<void> = Promise.resolve();
  scope.onmessage = (event) => {
    const data = event.data;
    queue = queue.then(() => handleRequest(core, data, post, browserDecoders)).catch((err: unknown) => {
      const id = typeof data === 'object' && data !== null && typeof (data as { id?: unknown }).id === 'number'
        ? (data as { id: number }).id : -1;
      post(errorResponse(id, err));
    });
  };
}
