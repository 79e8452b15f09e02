// The embed worker's handlers: the fit (fitChair) as a plain function of a Chairfit instance, and the
// dispatcher that hands every other request to the app's handlers (workerHandlers.ts). No `self`, no DOM:
// the unit tests call them in node with the real wasm (tests/unit/embedFit.test.ts).
import type { Chairfit } from '../../../wasm/js/chairfit.js';
import { decompressGltf, needsDecompression } from '../../../wasm/js/decompress.js';
import { ownBuffer } from '../protocol';
import { errorResponse, handleRequest, type DecoderOptions } from '../workerHandlers';
import { isFitChairRequest, type EmbedResponse, type FitChairRequest, type FitResultResponse } from './fitProtocol';
import type { ErrorResponse } from '../protocol';

/** Posts a response of the embed's worker, optionally transferring buffers. */
export type PostEmbedResponse = (message: EmbedResponse, transfer?: Transferable[]) => void;

const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

/**
 * Seats the body on the chair. Never throws: a chair without a seat or numbers the body model cannot make
 * become an `error` reply (the core's message names the file). The buffers of the answer are transferable.
 */
export function handleFitChair(core: Chairfit, request: FitChairRequest, startedAt = now()):
  { message: FitResultResponse | ErrorResponse; transfer: Transferable[] } {
  try {
    const options = request.seat !== undefined ? { seat: request.seat } : {};
    const { report, glb, chairMesh } = core.fitChair(request.bytes, request.fileName, request.externals, { params: request.body.params }, options);
    const own = ownBuffer(glb);
    const positions = ownBuffer(chairMesh.positions);
    const indices = ownBuffer(chairMesh.indices);
    const parts = ownBuffer(chairMesh.parts);
    return {
      message: {
        type: 'result', request: 'fitChair', id: request.id, report, glb: own,
        chairMesh: { positions, indices, parts }, elapsed_ms: now() - startedAt,
      },
      transfer: [own.buffer, positions.buffer, indices.buffer, parts.buffer],
    };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}

/**
 * Handles one message: a fit here (progress, then one result or error), anything else by the app's
 * handleRequest. `core` may be a promise (the worker starts loading the wasm before the first request).
 */
export async function handleEmbedRequest(core: Chairfit | Promise<Chairfit>, data: unknown, post: PostEmbedResponse,
  decoders: DecoderOptions = {}): Promise<void> {
  if (!isFitChairRequest(data)) {
    await handleRequest(core, data, post, decoders);
    return;
  }
  const startedAt = now();
  let instance: Chairfit;
  try {
    if (core instanceof Promise) post({ type: 'progress', id: data.id, stage: 'loading-core', message: 'Loading the chair analyser…' });
    instance = await core;
  } catch (err) {
    const e = errorResponse(data.id, err, 'core-load-failed');
    post({ ...e, code: 'core-load-failed', message: `chairfit worker: could not load the core: ${e.message}` });
    return;
  }
  let request = data;
  if (needsDecompression(data.bytes)) {
    post({ type: 'progress', id: data.id, stage: 'decompressing', message: `Decompressing ${data.fileName}…` });
    try {
      const bytes = await decompressGltf(data.bytes, data.externals, { ...decoders, fileName: data.fileName, component: 'chair' });
      request = { ...data, bytes, externals: {} };
    } catch (err) {
      post(errorResponse(data.id, err));
      return;
    }
  }
  post({ type: 'progress', id: data.id, stage: 'fitting', message: `Seating the body on ${data.fileName}…` });
  const reply = handleFitChair(instance, request, startedAt);
  post(reply.message, reply.transfer);
}
