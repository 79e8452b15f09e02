// The embed's Web Worker: the app's core worker (chairfit.worker.ts) plus the fit request (fitHandlers.ts).
// Loads the wasm once and answers requests one at a time, in order; self.onmessage only inside a worker.
import wasmUrl from '../../../wasm/dist/chairfit_core.wasm?url';
import { loadChairfit, type Chairfit } from '../../../wasm/js/chairfit.js';
import { browserDecoders } from '../decoders';
import { errorResponse } from '../workerHandlers';
import { handleEmbedRequest } from './fitHandlers';
import type { EmbedResponse } from './fitProtocol';

interface WorkerScope {
  onmessage: ((event: MessageEvent<unknown>) => void) | null;
  postMessage(message: EmbedResponse, transfer?: Transferable[]): void;
}

declare const WorkerGlobalScope: { new (): unknown } | undefined;

const inWorker = typeof WorkerGlobalScope !== 'undefined' && typeof self !== 'undefined' && self instanceof WorkerGlobalScope;

if (inWorker) {
  const scope = self as unknown as WorkerScope;
  const post = (message: EmbedResponse, transfer: Transferable[] = []) => scope.postMessage(message, transfer);
  const loading = loadChairfit({ locateFile: (path: string) => (path.endsWith('.wasm') ? wasmUrl : path) });
  let core: Chairfit | Promise<Chairfit> = loading;
  loading.then((c) => { core = c; }, () => { /* reported per request */ });
  let queue: Promise<void> = Promise.resolve();
  scope.onmessage = (event) => {
    const data = event.data;
    queue = queue.then(() => handleEmbedRequest(core, data, post, browserDecoders)).catch((err: unknown) => {
      const id = typeof data === 'object' && data !== null && typeof (data as { id?: unknown }).id === 'number'
        ? (data as { id: number }).id : -1;
      post(errorResponse(id, err));
    });
  };
}
