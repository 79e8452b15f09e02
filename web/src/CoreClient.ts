// Main-thread side of the core worker: numbered requests, a map of pending promises, buffers transferred,
// and cancelling (the worker is terminated and a fresh one started: a wasm call cannot be interrupted).
// One client per page (CoreClient.shared()): the app and every <chair-fit> element on the page talk to the
// same worker, so the wasm and the body model are loaded once.
import type { AvatarReport, BodyParams, ChairDesign, ChairReport, DesignSuggestion } from '../../wasm/js/chairfit.js';
import type { FitResultReport } from './fitReport';
import type { ScaleChoice } from './ScaleChoice';
import {
  ownBuffer,
  type ChairMeshData,
  type FitBodyInput,
  type ProgressResponse,
  type ResultResponse,
  type WorkerRequest,
  type WorkerResponse,
} from './protocol';

/**
 * A failed request; `code` is the worker's error code (e.g. "invalid-input", "no-seat", "core-load-failed"),
 * or "cancelled" (CoreClient.cancel), "worker-failed" (the worker crashed), "disposed".
 */
export class CoreError extends Error {
  readonly code: string;
  constructor(code: string, message: string) {
    super(message);
    this.name = 'CoreError';
    this.code = code;
  }
}

/** True for the rejection of a request stopped by CoreClient.cancel (or an aborted signal). */
export const isCancelled = (err: unknown): boolean => err instanceof CoreError && err.code === 'cancelled';

/**
 * Sends a request again while it is rejected as cancelled and `stillWanted()`: a cancel restarts the worker
 * for everyone on the page (a fit or a long job was stopped), so a chair, a body or a design that was in
 * the same worker is asked for again by whoever still needs it. `send` must make fresh copies of its buffers.
 */
export async function resendWhenCancelled<R>(send: () => Promise<R>, stillWanted: () => boolean): Promise<R> {
  for (;;) {
    try {
      return await send();
    } catch (err) {
      if (!isCancelled(err) || !stillWanted()) throw err;
    }
  }
}

/** The body data buildBody and the fits of bodies from numbers need (protocol.ts LoadBodyDataRequest). */
export interface BodyData {
  pack: Uint8Array;
  calibration: string | object;
}

/** Where the page's one client is kept: on globalThis, so that the app and the embed script share it. */
const PAGE_CLIENT = Symbol.for('chairfit.CoreClient');

export interface AnalysedChair {
  report: ChairReport;
  mesh: ChairMeshData;
  elapsed_ms: number;
}

/** A body built from numbers or imported from a file. */
export interface BodyResult {
  report: AvatarReport;
  /** skinned GLB over the 18 joints: feet on y = 0, facing +Z, metres */
  glb: Uint8Array;
  elapsed_ms: number;
}

/** A body seated on a chair (CoreClient.fitChair). */
export interface FitResult {
  report: FitResultReport;
  /** the posed, skinned body in the chair's world coordinates (GLTFLoader: a SkinnedMesh already seated) */
  glb: Uint8Array;
  /** the chair as the fit saw it, in the same coordinates */
  chairMesh: ChairMeshData;
  /** kPa per chair vertex and per body vertex, when the seat was deformed */
  pressure: { chair: Float32Array; body: Float32Array } | null;
  elapsed_ms: number;
}

/** The chair file of a fit, as for analyseChair. */
export interface FitChairFile {
  bytes: Uint8Array;
  fileName: string;
  externals?: Record<string, Uint8Array>;
}

/** A chair made from a design (CoreClient.generateChair). */
export interface GeneratedChair {
  /** a labelled GLB, to fit or analyse like any chair file */
  glb: Uint8Array;
  /** the design as the generator read it (every field) */
  design: ChairDesign;
  /** the parameters the chair should measure */
  expected: Record<string, unknown>;
  triangles: number;
  elapsed_ms: number;
}

/** What CoreClient needs of a Worker (so tests can pass a fake). */
export interface WorkerLike {
  postMessage(message: WorkerRequest, transfer: Transferable[]): void;
  onmessage: ((event: MessageEvent<WorkerResponse>) => void) | null;
  onerror: ((event: ErrorEvent) => void) | null;
  terminate(): void;
}

/** Options every request takes. */
export interface RequestOptions {
  onProgress?: (p: ProgressResponse) => void;
  /** aborting it cancels the request (and, as the worker is restarted, every other request in flight) */
  signal?: AbortSignal;
}

interface Pending {
  resolve: (value: ResultResponse) => void;
  reject: (reason: CoreError) => void;
  onProgress?: (p: ProgressResponse) => void;
}

export class CoreClient {
  private nextId = 1;
  private readonly pending = new Map<number, Pending>();
  private worker: WorkerLike;
  /** the body data, kept to send it again to a respawned worker */
  private bodyData: BodyData | null = null;
  /** settles when the body data is in the current worker */
  private bodyDataLoaded: Promise<void> | null = null;
  /** ensureBodyData's load (the fetch, then the first worker's copy); null before it, or after it failed */
  private bodyDataEnsured: Promise<void> | null = null;
  /** set when workers keep failing to start: every request then fails at once with this */
  private broken: CoreError | null = null;
  /** whether the current worker has answered anything (a worker that fails before that is not restarted twice) */
  private answered = false;
  private failedStarts = 0;
  /** how many workers were started (1 + the restarts after cancel or a crash); for tests and diagnostics */
  workersStarted = 0;

  /** `spawn` starts a worker; it is called again after every cancel. */
  constructor(private readonly spawn: () => WorkerLike) {
    this.worker = this.start();
  }

  /** Starts the real worker (Vite bundles chairfit.worker.ts and the wasm it imports). */
  static create(): CoreClient {
    return new CoreClient(() =>
      new Worker(new URL('./chairfit.worker.ts', import.meta.url), { type: 'module', name: 'chairfit-core' }) as unknown as WorkerLike);
  }

  /** The page's one client (and worker), started on first use; the app and every <chair-fit> share it. */
  static shared(): CoreClient {
    const page = globalThis as { [PAGE_CLIENT]?: CoreClient };
    page[PAGE_CLIENT] ??= CoreClient.create();
    return page[PAGE_CLIENT];
  }

  /** Number of requests waiting for an answer. */
  get pendingCount(): number {
    return this.pending.size;
  }

  /**
   * Analyses a chair file in the worker. The bytes' buffers are transferred (the caller must not use them
   * afterwards); a view into a larger buffer is copied first. `scale` (ScaleChoice.ts) sizes a model not
   * drawn in metres; without it the model is analysed as drawn.
   */
  analyseChair(bytes: Uint8Array, fileName: string, externals: Record<string, Uint8Array> = {},
    options: (RequestOptions & { scale?: ScaleChoice | null }) | ((p: ProgressResponse) => void) = {}): Promise<AnalysedChair> {
    const opts = typeof options === 'function' ? { onProgress: options } : options;
    const own = ownBuffer(bytes);
    const { ext, transfer } = ownExternals(externals, [own.buffer]);
    const scale = scaleFields('scale' in opts ? opts.scale : null);
    return this.request((id) => ({ type: 'analyseChair', id, bytes: own, fileName, externals: ext, ...scale }), transfer, opts)
      .then((r) => {
        if (r.request !== 'analyseChair') throw mismatch(r);
        return { report: r.report, mesh: r.mesh, elapsed_ms: r.elapsed_ms };
      });
  }

  /**
   * Sends the body data buildBody needs (once; it is sent again after a restart). `pack` is copied, not
   * transferred, because a respawned worker needs it too.
   */
  loadBodyData(pack: Uint8Array, calibration: string | object): Promise<void> {
    this.bodyData = { pack, calibration };
    this.bodyDataLoaded = this.sendBodyData();
    return this.bodyDataLoaded;
  }

  /**
   * Loads the body data once for the page: `load` fetches it the first time (whoever asks first: the app or
   * an element); later calls wait for the same load. A load that fails (the fetch or the worker) is tried
   * again by the next call. Resolves once the current worker has the data.
   */
  ensureBodyData(load: () => Promise<BodyData>): Promise<void> {
    if (!this.bodyDataEnsured) {
      const ensured = load().then(({ pack, calibration }) => this.loadBodyData(pack, calibration));
      this.bodyDataEnsured = ensured;
      ensured.catch(() => { if (this.bodyDataEnsured === ensured) this.bodyDataEnsured = null; });
    }
    // After a restart the data is on its way to the new worker: wait for that copy.
    return this.bodyDataEnsured.then(() => this.bodyDataLoaded ?? undefined);
  }

  /** Builds a body from its parameters (metres, kg, years). */
  buildBody(params: BodyParams, options: RequestOptions = {}): Promise<BodyResult> {
    return this.request((id) => ({ type: 'buildBody', id, params }), [], options).then(bodyResult);
  }

  /**
   * Reads an avatar file (rigged GLB/glTF, or an OBJ/PLY/glTF scan). The bytes are transferred.
   * `stature_m` (0 = unknown) scales a scan normalised to height 1 or in unknown units.
   */
  importAvatar(bytes: Uint8Array, fileName: string, externals: Record<string, Uint8Array> = {}, stature_m = 0,
    options: RequestOptions = {}): Promise<BodyResult> {
    const own = ownBuffer(bytes);
    const { ext, transfer } = ownExternals(externals, [own.buffer]);
    return this.request((id) => ({ type: 'importAvatar', id, bytes: own, fileName, externals: ext, stature_m }), transfer, options)
      .then(bodyResult);
  }

  /**
   * Seats `body` (numbers, or an avatar file) on seat `seat` (default 0) of the chair. The chair's and the
   * avatar's buffers are transferred (pass copies to keep them). A body from numbers needs loadBodyData
   * first. `scale` as for analyseChair. Progress: "loading-core", "decompressing", "fitting".
   */
  fitChair(chair: FitChairFile, body: FitBodyInput, options: RequestOptions & { seat?: number; scale?: ScaleChoice | null } = {}): Promise<FitResult> {
    const own = ownBuffer(chair.bytes);
    const { ext, transfer } = ownExternals(chair.externals ?? {}, [own.buffer]);
    let sentBody: FitBodyInput = body;
    if ('bytes' in body) {
      const bytes = ownBuffer(body.bytes);
      if (!transfer.includes(bytes.buffer)) transfer.push(bytes.buffer);
      sentBody = { ...body, bytes, externals: ownExternals(body.externals, transfer).ext };
    }
    const seat = options.seat;
    const scale = scaleFields(options.scale ?? null);
    return this.request((id) => ({ type: 'fitChair', id, bytes: own, fileName: chair.fileName, externals: ext, body: sentBody,
      ...(seat !== undefined ? { seat } : {}), ...scale }), transfer, options)
      .then((r) => {
        if (r.request !== 'fitChair') throw mismatch(r);
        return { report: r.report, glb: r.glb, chairMesh: r.chairMesh, pressure: r.pressure ?? null, elapsed_ms: r.elapsed_ms };
      });
  }

  /** The generator's default design of a chair kind ("office", "dining", ...). */
  defaultChairDesign(kind: string, options: RequestOptions = {}): Promise<ChairDesign> {
    return this.request((id) => ({ type: 'defaultChairDesign', id, kind }), [], options).then((r) => {
      if (r.request !== 'defaultChairDesign') throw mismatch(r);
      return r.design;
    });
  }

  /** Makes a chair from a design (its GLB is labelled). An invalid design rejects with the value at fault. */
  generateChair(design: Partial<ChairDesign> & { kind: string }, options: RequestOptions = {}): Promise<GeneratedChair> {
    return this.request((id) => ({ type: 'generateChair', id, design }), [], options).then((r) => {
      if (r.request !== 'generateChair') throw mismatch(r);
      return { glb: r.glb, design: r.design, expected: r.expected, triangles: r.triangles, elapsed_ms: r.elapsed_ms };
    });
  }

  /**
   * Searches the design for a better score for 1 to 8 bodies from numbers (needs loadBodyData first). One
   * long call in the worker (about 0.4 s per body and design tried): cancel (or the signal) stops it.
   */
  suggestDesign(design: Partial<ChairDesign> & { kind: string }, bodies: BodyParams[],
    options: RequestOptions & { maxEvaluations?: number } = {}): Promise<DesignSuggestion & { elapsed_ms: number }> {
    const n = options.maxEvaluations;
    return this.request((id) => ({ type: 'suggestDesign', id, design, bodies, ...(n !== undefined ? { maxEvaluations: n } : {}) }), [], options)
      .then((r) => {
        if (r.request !== 'suggestDesign') throw mismatch(r);
        return { ...r.suggestion, elapsed_ms: r.elapsed_ms };
      });
  }

  /**
   * Cancels every request in flight: the worker is terminated (a running wasm call cannot be stopped
   * otherwise) and a new one started, with the body data sent again. The pending promises reject with a
   * CoreError whose code is "cancelled". Returns how many requests were cancelled.
   */
  cancel(): number {
    const n = this.pending.size;
    this.restart(new CoreError('cancelled', 'chairfit: cancelled'));
    return n;
  }

  /** Stops the worker; pending requests are rejected. */
  dispose(): void {
    this.rejectAll(new CoreError('disposed', 'chairfit worker was stopped'));
    this.detach(this.worker);
    this.worker.terminate();
  }

  private request(make: (id: number) => WorkerRequest, transfer: Transferable[], options: RequestOptions): Promise<ResultResponse> {
    const id = this.nextId++;
    const message = make(id);
    const { signal, onProgress } = options;
    if (signal?.aborted) return Promise.reject(new CoreError('cancelled', 'chairfit: cancelled'));
    if (this.broken) return Promise.reject(this.broken);
    return new Promise<ResultResponse>((resolve, reject) => {
      const onAbort = (): void => { if (this.pending.has(id)) this.cancel(); };
      const cleanup = (): void => signal?.removeEventListener('abort', onAbort);
      this.pending.set(id, {
        resolve: (v) => { cleanup(); resolve(v); },
        reject: (e) => { cleanup(); reject(e); },
        onProgress,
      });
      signal?.addEventListener('abort', onAbort);
      try {
        this.worker.postMessage(message, transfer);
      } catch (err) {
        this.pending.delete(id);
        cleanup();
        const what = 'fileName' in message ? message.fileName : message.type;
        reject(new CoreError('internal', `chairfit: could not send ${what} to the worker: ${String(err)}`));
      }
    });
  }

  private start(): WorkerLike {
    const worker = this.spawn();
    this.workersStarted++;
    worker.onmessage = (event) => this.receive(event.data);
    this.answered = false;
    worker.onerror = (event) => {
      event.preventDefault?.();
      // A crashed worker answers nothing more: reject what waits and start a fresh one, unless workers
      // keep failing before their first answer (a missing script would restart forever).
      const reason = new CoreError('worker-failed', `chairfit worker stopped: ${event.message || 'it could not start'}`);
      this.failedStarts = this.answered ? 0 : this.failedStarts + 1;
      if (this.failedStarts >= 2) {
        this.broken = reason;
        this.rejectAll(reason);
        return;
      }
      this.restart(reason);
    };
    return worker;
  }

  private restart(reason: CoreError): void {
    const old = this.worker;
    this.detach(old);
    old.terminate();
    this.rejectAll(reason);
    this.worker = this.start();
    if (this.bodyData) this.bodyDataLoaded = this.sendBodyData();
  }

  private detach(worker: WorkerLike): void {
    worker.onmessage = null;
    worker.onerror = null;
  }

  /**
   * Posts the body data to the current worker. Not transferred: structured clone copies the pack and
   * this.bodyData keeps the original. When a cancel stops it, the promise follows the copy sent to the
   * next worker instead, so whoever awaits loadBodyData hears only of real failures.
   */
  private sendBodyData(): Promise<void> {
    const data = this.bodyData;
    if (!data) return Promise.resolve();
    const sent: Promise<void> = this.request((id) => ({ type: 'loadBodyData', id, pack: data.pack, calibration: data.calibration }), [], {})
      .then(() => undefined, (err: unknown): Promise<void> => {
        if (err instanceof CoreError && (err.code === 'cancelled' || err.code === 'worker-failed') && this.bodyData === data && this.bodyDataLoaded && this.bodyDataLoaded !== sent) return this.bodyDataLoaded;
        throw err;
      });
    return sent;
  }

  private receive(msg: WorkerResponse): void {
    this.answered = true;
    this.failedStarts = 0;
    const p = this.pending.get(msg.id);
    if (!p) return;  // a late answer to a request nobody waits for
    switch (msg.type) {
      case 'progress':
        p.onProgress?.(msg);
        return;
      case 'result':
        this.pending.delete(msg.id);
        p.resolve(msg);
        return;
      case 'error':
        this.pending.delete(msg.id);
        p.reject(new CoreError(msg.code, msg.message));
        return;
    }
  }

  private rejectAll(err: CoreError): void {
    const all = [...this.pending.values()];
    this.pending.clear();
    for (const p of all) p.reject(err);
  }
}

/** The request fields of a scale choice (only those it sets; none for null: the model as drawn). */
function scaleFields(choice: ScaleChoice | null | undefined): ScaleChoice {
  const out: ScaleChoice = {};
  if (choice?.scale !== undefined) out.scale = choice.scale;
  if (choice?.realSeatHeight_m !== undefined) out.realSeatHeight_m = choice.realSeatHeight_m;
  return out;
}

function ownExternals(externals: Record<string, Uint8Array>, transfer: Transferable[]): { ext: Record<string, Uint8Array>; transfer: Transferable[] } {
  const ext: Record<string, Uint8Array> = {};
  for (const [uri, data] of Object.entries(externals)) {
    const e = ownBuffer(data);
    ext[uri] = e;
    if (!transfer.includes(e.buffer)) transfer.push(e.buffer);
  }
  return { ext, transfer };
}

function mismatch(r: ResultResponse): CoreError {
  return new CoreError('internal', `chairfit worker answered a ${r.request} result to another request`);
}

function bodyResult(r: ResultResponse): BodyResult {
  if (r.request !== 'buildBody' && r.request !== 'importAvatar') throw mismatch(r);
  return { report: r.report, glb: r.glb, elapsed_ms: r.elapsed_ms };
}
