// Messages between the main thread (CoreClient) and the core's worker (chairfit.worker.ts).
// Every request carries an id; the worker answers it with zero or more `progress` messages and then
// exactly one `result` or `error` with the same id. Typed-array buffers travel in transfer lists.
import type { ChairReport } from '../../wasm/js/chairfit.js';

/** Analyse a .glb or .gltf held in memory. `externals` maps a buffer URI, as written in the .gltf, to its bytes. */
export interface AnalyseChairRequest {
  type: 'analyseChair';
  id: number;
  bytes: Uint8Array;
  fileName: string;
  externals: Record<string, Uint8Array>;
}

export type WorkerRequest = AnalyseChairRequest;

/** The analysed mesh: world space, metres, Y up; one part code per triangle (index into PART_NAMES). */
export interface ChairMeshData {
  positions: Float32Array;
  indices: Uint32Array;
  parts: Uint8Array;
}

export interface ResultResponse {
  type: 'result';
  id: number;
  report: ChairReport;
  mesh: ChairMeshData;
  /** time spent in the worker on this request, including the wait for the core to load */
  elapsed_ms: number;
}

export interface ErrorResponse {
  type: 'error';
  id: number;
  /** the core's status code name (e.g. "invalid-input", "no-seat"), or "core-load-failed", "invalid-request", "internal" */
  code: string;
  /** one readable sentence; for core errors it starts with the component ("chairfit chair: file.glb: ...") */
  message: string;
}

export type ProgressStage = 'loading-core' | 'decompressing' | 'analysing';

export interface ProgressResponse {
  type: 'progress';
  id: number;
  stage: ProgressStage;
  message: string;
}

export type WorkerResponse = ResultResponse | ErrorResponse | ProgressResponse;

/** Posts a response, optionally transferring buffers (the worker's `self.postMessage`, or a test's collector). */
export type PostResponse = (message: WorkerResponse, transfer?: Transferable[]) => void;

/** True when `data` looks like a request this protocol knows. */
export function isWorkerRequest(data: unknown): data is WorkerRequest {
  if (typeof data !== 'object' || data === null) return false;
  const d = data as Partial<AnalyseChairRequest>;
  return d.type === 'analyseChair' && typeof d.id === 'number' && d.bytes instanceof Uint8Array &&
    typeof d.fileName === 'string' && typeof d.externals === 'object' && d.externals !== null;
}

/**
 * A buffer that can be transferred without cutting anything else out: `view` must own all of it.
 * Otherwise (a view into a larger buffer) the bytes are copied into a buffer of their own first.
 */
export function ownBuffer<T extends Uint8Array | Float32Array | Uint32Array>(view: T): T {
  if (view.byteOffset === 0 && view.byteLength === view.buffer.byteLength && view.buffer instanceof ArrayBuffer) return view;
  return view.slice() as T;
}
