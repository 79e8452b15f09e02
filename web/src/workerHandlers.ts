// The core worker's request handlers, as plain functions of a Chairfit instance: no `self`, no DOM, so
// the unit tests call them in node with the real wasm (tests/unit/workerHandlers.test.ts).
import type { Chairfit } from '../../wasm/js/chairfit.js';
import { decompressGltf, needsDecompression, type DecompressOptions } from '../../wasm/js/decompress.js';
import {
  isWorkerRequest,
  ownBuffer,
  type AnalyseChairRequest,
  type BuildBodyRequest,
  type ErrorResponse,
  type ImportAvatarRequest,
  type LoadBodyDataRequest,
  type PostResponse,
  type ProgressStage,
  type ResultResponse,
  type WorkerRequest,
} from './protocol';

/** A final answer and the buffers to transfer with it. */
export interface Reply {
  message: ResultResponse | ErrorResponse;
  transfer: Transferable[];
}

const now = (): number => (typeof performance !== 'undefined' ? performance.now() : Date.now());

/** Turns anything thrown into an error response; ChairfitError keeps its code. */
export function errorResponse(id: number, err: unknown, fallbackCode = 'internal'): ErrorResponse {
  const code = typeof err === 'object' && err !== null && typeof (err as { code?: unknown }).code === 'string'
    ? (err as { code: string }).code
    : fallbackCode;
  let message = err instanceof Error ? err.message : String(err);
  if (!message) message = 'unknown error';
  return { type: 'error', id, code, message };
}

/** Analyses one chair. Never throws: a bad file becomes an `error` reply. */
export function handleAnalyseChair(core: Chairfit, request: AnalyseChairRequest, startedAt = now()): Reply {
  try {
    const { report, mesh } = core.analyseChair(request.bytes, request.fileName, request.externals);
    const positions = ownBuffer(mesh.positions);
    const indices = ownBuffer(mesh.indices);
    const parts = ownBuffer(mesh.parts);
    return {
      message: {
        type: 'result',
        request: 'analyseChair',
        id: request.id,
        report,
        mesh: { positions, indices, parts },
        elapsed_ms: now() - startedAt,
      },
      transfer: [positions.buffer, indices.buffer, parts.buffer],
    };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}

/** How the worker loads the decoders for compressed glTF (the browser passes its bundled Draco wasm). */
export type DecoderOptions = Pick<DecompressOptions, 'loadDracoDecoder' | 'loadMeshoptDecoder'>;

/** Loads the body pack and calibration into the core. Never throws. */
export function handleLoadBodyData(core: Chairfit, request: LoadBodyDataRequest, startedAt = now()): Reply {
  try {
    core.loadBodyData(request.pack, request.calibration);
    return { message: { type: 'result', request: 'loadBodyData', id: request.id, elapsed_ms: now() - startedAt }, transfer: [] };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}

/** Builds a body from its parameters (the body data must be loaded). Never throws: bad numbers become an `error` reply. */
export function handleBuildBody(core: Chairfit, request: BuildBodyRequest, startedAt = now()): Reply {
  try {
    const { report, glb } = core.buildBody(request.params);
    const own = ownBuffer(glb);
    return {
      message: { type: 'result', request: 'buildBody', id: request.id, report, glb: own, elapsed_ms: now() - startedAt },
      transfer: [own.buffer],
    };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}

/** Reads, rigs and measures an avatar file. Never throws: an unreadable file or a non-body becomes an `error` reply. */
export function handleImportAvatar(core: Chairfit, request: ImportAvatarRequest, startedAt = now()): Reply {
  try {
    const { report, glb } = core.importAvatar(request.bytes, request.fileName, request.externals, request.stature_m);
    const own = ownBuffer(glb);
    return {
      message: { type: 'result', request: 'importAvatar', id: request.id, report, glb: own, elapsed_ms: now() - startedAt },
      transfer: [own.buffer],
    };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}

/** Runs one request on a loaded core. Never throws. */
export function handle(core: Chairfit, request: WorkerRequest, startedAt = now()): Reply {
  switch (request.type) {
    case 'analyseChair': return handleAnalyseChair(core, request, startedAt);
    case 'loadBodyData': return handleLoadBodyData(core, request, startedAt);
    case 'buildBody': return handleBuildBody(core, request, startedAt);
    case 'importAvatar': return handleImportAvatar(core, request, startedAt);
  }
}

/** The progress line posted before a request runs. */
export function progressFor(request: WorkerRequest): { stage: ProgressStage; message: string } {
  switch (request.type) {
    case 'analyseChair': return { stage: 'analysing', message: `Analysing ${request.fileName}…` };
    case 'loadBodyData': return { stage: 'loading-body-data', message: 'Loading the body model…' };
    case 'buildBody': return { stage: 'building-body', message: 'Building the body…' };
    case 'importAvatar': return { stage: 'importing-avatar', message: `Reading ${request.fileName}…` };
  }
}

/**
 * A request whose file uses Draco or meshopt compression, made plain for the core (which refuses
 * compressed geometry); other requests are returned as they are. Throws a ChairfitError naming the file.
 */
export async function decompressRequest<R extends AnalyseChairRequest | ImportAvatarRequest>(request: R, decoders: DecoderOptions = {}): Promise<R> {
  if (!needsDecompression(request.bytes)) return request;
  const component = request.type === 'analyseChair' ? 'chair' : 'avatar';
  const bytes = await decompressGltf(request.bytes, request.externals, { ...decoders, fileName: request.fileName, component });
  return { ...request, bytes, externals: {} };
}

/**
 * Handles one incoming message: validates it, waits for the core, decompresses Draco/meshopt geometry,
 * posts progress and then exactly one result or error. `core` may be a promise (the worker starts
 * loading the wasm before the first request).
 */
export async function handleRequest(core: Chairfit | Promise<Chairfit>, data: unknown, post: PostResponse,
  decoders: DecoderOptions = {}): Promise<void> {
  const startedAt = now();
  if (!isWorkerRequest(data)) {
    const id = typeof data === 'object' && data !== null && typeof (data as { id?: unknown }).id === 'number'
      ? (data as { id: number }).id : -1;
    post({ type: 'error', id, code: 'invalid-request', message: 'chairfit worker: unknown or malformed request' });
    return;
  }
  let instance: Chairfit;
  try {
    if (core instanceof Promise) post({ type: 'progress', id: data.id, stage: 'loading-core', message: 'Loading the chair analyser…' });
    instance = await core;
  } catch (err) {
    const e = errorResponse(data.id, err, 'core-load-failed');
    post({ ...e, code: 'core-load-failed', message: `chairfit worker: could not load the core: ${e.message}` });
    return;
  }
  let request: WorkerRequest = data;
  if ((data.type === 'analyseChair' || data.type === 'importAvatar') && needsDecompression(data.bytes)) {
    post({ type: 'progress', id: data.id, stage: 'decompressing', message: `Decompressing ${data.fileName}…` });
    try {
      request = await decompressRequest(data, decoders);
    } catch (err) {
      post(errorResponse(data.id, err));
      return;
    }
  }
  post({ type: 'progress', id: data.id, ...progressFor(request) });
  const reply = handle(instance, request, startedAt);
  post(reply.message, reply.transfer);
}
