// The embed's side of its worker (chairfit-embed.worker.ts): numbered requests, a map of pending promises,
// buffers transferred, the body data sent once. One worker serves every <chair-fit> on a page (EmbedCore.shared):
// a second element costs no second copy of the wasm and the body model. Errors reject with CoreError, as
// in CoreClient; requests run one at a time in the worker, so callers drop answers they no longer need.
import type { BodyParams } from '../../../wasm/js/chairfit.js';
import { CoreError, type AnalysedChair } from '../CoreClient';
import { ownBuffer, type ChairMeshData } from '../protocol';
import type { EmbedRequest, EmbedResponse, FitResultReport, FitResultResponse } from './fitProtocol';
import type { ResultResponse } from '../protocol';

/** A body seated on a chair. */
export interface FitResult {
  report: FitResultReport;
  /** the posed, skinned body in the chair's world coordinates */
  glb: Uint8Array;
  /** the chair as the fit saw it, in the same coordinates */
  chairMesh: ChairMeshData;
  elapsed_ms: number;
}

/** What EmbedCore needs of a Worker (tests pass a fake). */
export interface EmbedWorkerLike {
  postMessage(message: EmbedRequest, transfer: Transferable[]): void;
  onmessage: ((event: MessageEvent<EmbedResponse>) => void) | null;
  onerror: ((event: ErrorEvent) => void) | null;
  terminate(): void;
}

interface Pending {
  resolve: (value: ResultResponse | FitResultResponse) => void;
  reject: (reason: CoreError) => void;
  onProgress?: (message: string) => void;
}

let shared: EmbedCore | null = null;

export class EmbedCore {
  private nextId = 1;
  private readonly pending = new Map<number, Pending>();
  private bodyData: Promise<void> | null = null;
  private failed: CoreError | null = null;

  constructor(private readonly worker: EmbedWorkerLike) {
    worker.onmessage = (event) => this.receive(event.data);
    worker.onerror = (event) => {
      event.preventDefault?.();
      this.failed = new CoreError('worker-failed', `chairfit worker stopped: ${event.message || 'it could not start'}`);
      for (const p of this.pending.values()) p.reject(this.failed);
      this.pending.clear();
    };
  }

  /** The page's one worker, started on first use. */
  static shared(): EmbedCore {
    if (!shared) {
      shared = new EmbedCore(new Worker(new URL('./chairfit-embed.worker.ts', import.meta.url),
        { type: 'module', name: 'chairfit-embed' }) as unknown as EmbedWorkerLike);
    }
    return shared;
  }

  /** Analyses a chair file; its bytes and the externals' (a .gltf's buffers by URI) are transferred. */
  analyseChair(bytes: Uint8Array, fileName: string, externals: Record<string, Uint8Array> = {},
    onProgress?: (message: string) => void): Promise<AnalysedChair> {
    const { own, ext, transfer } = owned(bytes, externals);
    return this.request((id) => ({ type: 'analyseChair', id, bytes: own, fileName, externals: ext }), transfer, onProgress)
      .then((r) => {
        if (r.request !== 'analyseChair') throw mismatch(r.request);
        return { report: r.report, mesh: r.mesh, elapsed_ms: r.elapsed_ms };
      });
  }

  /**
   * Loads the body data once per worker: `load` fetches it (the MakeHuman pack and the calibration) the
   * first time; later calls wait for the same promise. A failed load is tried again on the next call.
   */
  ensureBodyData(load: () => Promise<{ pack: Uint8Array; calibration: string | object }>): Promise<void> {
    if (!this.bodyData) {
      this.bodyData = load()
        .then(({ pack, calibration }) => this.request((id) => ({ type: 'loadBodyData', id, pack, calibration }), [pack.buffer]))
        .then(() => undefined);
      this.bodyData.catch(() => { this.bodyData = null; });
    }
    return this.bodyData;
  }

  /** Seats a body from numbers on a chair (the chair's buffers are transferred); needs ensureBodyData first. */
  fitChair(bytes: Uint8Array, fileName: string, params: BodyParams, externals: Record<string, Uint8Array> = {},
    onProgress?: (message: string) => void): Promise<FitResult> {
    const { own, ext, transfer } = owned(bytes, externals);
    return this.request((id) => ({ type: 'fitChair', id, bytes: own, fileName, externals: ext, body: { params } }), transfer, onProgress)
      .then((r) => {
        if (r.request !== 'fitChair') throw mismatch(r.request);
        return { report: r.report as FitResult['report'], glb: r.glb, chairMesh: r.chairMesh, elapsed_ms: r.elapsed_ms };
      });
  }

  private request(make: (id: number) => EmbedRequest, transfer: Transferable[], onProgress?: (message: string) => void):
    Promise<ResultResponse | FitResultResponse> {
    if (this.failed) return Promise.reject(this.failed);
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, onProgress });
      try {
        this.worker.postMessage(make(id), transfer);
      } catch (err) {
        this.pending.delete(id);
        reject(new CoreError('internal', `chairfit: could not send the request to the worker: ${String(err)}`));
      }
    });
  }

  private receive(msg: EmbedResponse): void {
    const p = this.pending.get(msg.id);
    if (!p) return;
    if (msg.type === 'progress') { p.onProgress?.(msg.message); return; }
    this.pending.delete(msg.id);
    if (msg.type === 'result') p.resolve(msg);
    else p.reject(new CoreError(msg.code, msg.message));
  }
}

/** The file and its externals in buffers of their own, and the list to transfer. */
function owned(bytes: Uint8Array, externals: Record<string, Uint8Array>): { own: Uint8Array; ext: Record<string, Uint8Array>; transfer: Transferable[] } {
  const own = ownBuffer(bytes);
  const transfer: Transferable[] = [own.buffer];
  const ext: Record<string, Uint8Array> = {};
  for (const [uri, data] of Object.entries(externals)) {
    const e = ownBuffer(data);
    ext[uri] = e;
    if (!transfer.includes(e.buffer)) transfer.push(e.buffer);
  }
  return { own, ext, transfer };
}

function mismatch(request: string): CoreError {
  return new CoreError('internal', `chairfit worker answered a ${request} result to another request`);
}
