// The core worker's request handlers, as plain functions of a Chairfit instance: no `self`, no DOM, so
// the unit tests call them in node with the real wasm (tests/unit/workerHandlers.test.ts).
import type { Chairfit } from '../../wasm/js/chairfit.js';
import { SUGGEST_EVALUATIONS } from './constants';
import { decompressGltf, needsDecompression, type DecompressOptions } from '../../wasm/js/decompress.js';
import {
  isWorkerRequest,
  ownBuffer,
  type AnalyseChairRequest,
  type BuildBodyRequest,
  type ChairScaleChoice,
  type DefaultChairDesignRequest,
  type ErrorResponse,
  type FitChairRequest,
  type GenerateChairRequest,
  type ImportAvatarRequest,
  type LoadBodyDataRequest,
  type PostResponse,
  type ProgressStage,
  type ResultResponse,
  type SuggestDesignRequest,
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

/** The core's scale options for a request's scale choice (only the fields it sets). */
function scaleOptions(request: ChairScaleChoice): ChairScaleChoice {
  const o: ChairScaleChoice = {};
  if (request.scale !== undefined) o.scale = request.scale;
  if (request.realSeatHeight_m !== undefined) o.realSeatHeight_m = request.realSeatHeight_m;
  return o;
}

/** Analyses one chair. Never throws: a bad file becomes an `error` reply. */
export function handleAnalyseChair(core: Chairfit, request: AnalyseChairRequest, startedAt = now()): Reply {
  try {
    const { report, mesh } = core.analyseChair(request.bytes, request.fileName, request.externals, scaleOptions(request));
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

/**
 * Seats a body on a chair. Never throws: a chair without a seat, an unreadable avatar or numbers the body
 * model cannot make become an `error` reply (the core's message names the file). The posed GLB and the
 * chair's mesh buffers are transferred.
 */
export function handleFitChair(core: Chairfit, request: FitChairRequest, startedAt = now()): Reply {
  try {
    const b = request.body;
    const body = 'params' in b ? { params: b.params } : { bytes: b.bytes, fileName: b.fileName, externals: b.externals, stature_m: b.stature_m };
    const options = { ...(request.seat !== undefined ? { seat: request.seat } : {}), ...(request.units ? { units: request.units } : {}),
      ...scaleOptions(request) };
    const { report, glb, chairMesh, bodyPressure_kPa } = core.fitChair(request.bytes, request.fileName, request.externals, body, options);
    const own = ownBuffer(glb);
    const positions = ownBuffer(chairMesh.positions);
    const indices = ownBuffer(chairMesh.indices);
    const parts = ownBuffer(chairMesh.parts);
    const pressure = chairMesh.pressure_kPa && bodyPressure_kPa
      ? { chair: ownBuffer(chairMesh.pressure_kPa), body: ownBuffer(bodyPressure_kPa) } : null;
    return {
      message: {
        type: 'result', request: 'fitChair', id: request.id, report, glb: own,
        chairMesh: { positions, indices, parts }, pressure, elapsed_ms: now() - startedAt,
      },
      transfer: [own.buffer, positions.buffer, indices.buffer, parts.buffer, ...(pressure ? [pressure.chair.buffer, pressure.body.buffer] : [])],
    };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}

/** The generator's default design of a kind. Never throws: an unknown kind becomes an `error` reply. */
export function handleDefaultChairDesign(core: Chairfit, request: DefaultChairDesignRequest, startedAt = now()): Reply {
  try {
    const design = core.defaultChairDesign(request.kind);
    return { message: { type: 'result', request: 'defaultChairDesign', id: request.id, design, elapsed_ms: now() - startedAt }, transfer: [] };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}

/**
 * Makes a chair from a design: a labelled GLB (transferred) the fit and the viewer read like any chair file.
 * Never throws: an invalid design becomes an `error` reply naming the value ("chairfit generator: ...").
 */
export function handleGenerateChair(core: Chairfit, request: GenerateChairRequest, startedAt = now()): Reply {
  try {
    const { glb, design, expected, triangles } = core.generateChair(request.design, { labelled: true });
    const own = ownBuffer(glb);
    return {
      message: { type: 'result', request: 'generateChair', id: request.id, glb: own, design, expected, triangles, elapsed_ms: now() - startedAt },
      transfer: [own.buffer],
    };
  } catch (err) {
    return { message: errorResponse(request.id, err), transfer: [] };
  }
}


/**
 * Searches the design for a better score for the bodies (one blocking call). Never throws: no body data,
 * an invalid design or impossible numbers become an `error` reply.
 */
export function handleSuggestDesign(core: Chairfit, request: SuggestDesignRequest, startedAt = now()): Reply {
  try {
    const suggestion = core.suggestDesign(request.design, request.bodies, { maxEvaluations: request.maxEvaluations ?? SUGGEST_EVALUATIONS });
    return { message: { type: 'result', request: 'suggestDesign', id: request.id, suggestion, elapsed_ms: now() - startedAt }, transfer: [] };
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
    case 'fitChair': return handleFitChair(core, request, startedAt);
    case 'defaultChairDesign': return handleDefaultChairDesign(core, request, startedAt);
    case 'generateChair': return handleGenerateChair(core, request, startedAt);
    case 'suggestDesign': return handleSuggestDesign(core, request, startedAt);
  }
}

/** The progress line posted before a request runs. */
export function progressFor(request: WorkerRequest): { stage: ProgressStage; message: string } {
  switch (request.type) {
    case 'analyseChair': return { stage: 'analysing', message: `Analysing ${request.fileName}…` };
    case 'loadBodyData': return { stage: 'loading-body-data', message: 'Loading the body model…' };
    case 'buildBody': return { stage: 'building-body', message: 'Building the body…' };
    case 'importAvatar': return { stage: 'importing-avatar', message: `Reading ${request.fileName}…` };
    case 'fitChair': return { stage: 'fitting', message: `Seating the body on ${request.fileName}…` };
    case 'defaultChairDesign': return { stage: 'designing', message: `Reading the ${request.kind} design…` };
    case 'generateChair': return { stage: 'generating', message: `Making the ${request.design.kind} chair…` };
    case 'suggestDesign': {
      const n = request.bodies.length;
      const evaluations = request.maxEvaluations ?? SUGGEST_EVALUATIONS;
      return { stage: 'suggesting', message: `Trying up to ${evaluations} designs for ${n === 1 ? 'one body' : `${n} bodies`}…` };
    }
  }
}

/** True when a request carries a file (the chair, or the avatar of a fit) with Draco or meshopt geometry. */
export function requestNeedsDecompression(request: WorkerRequest): boolean {
  switch (request.type) {
    case 'analyseChair':
    case 'importAvatar':
      return needsDecompression(request.bytes);
    case 'fitChair':
      return needsDecompression(request.bytes) || ('bytes' in request.body && needsDecompression(request.body.bytes));
    default:
      return false;
  }
}

/**
 * A request whose files use Draco or meshopt compression, made plain for the core (which refuses
 * compressed geometry); other requests are returned as they are. A fit's chair and avatar are each
 * decompressed when they need it. Throws a ChairfitError naming the file.
 */
export async function decompressRequest<R extends AnalyseChairRequest | ImportAvatarRequest | FitChairRequest>(request: R, decoders: DecoderOptions = {}): Promise<R> {
  let out: R = request;
  if (needsDecompression(request.bytes)) {
    const component = request.type === 'importAvatar' ? 'avatar' : 'chair';
    const bytes = await decompressGltf(request.bytes, request.externals, { ...decoders, fileName: request.fileName, component });
    out = { ...out, bytes, externals: {} };
  }
  if (out.type === 'fitChair' && 'bytes' in out.body && needsDecompression(out.body.bytes)) {
    const b = out.body;
    const bytes = await decompressGltf(b.bytes, b.externals, { ...decoders, fileName: b.fileName, component: 'avatar' });
    out = { ...out, body: { ...b, bytes, externals: {} } };
  }
  return out;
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
  if ((data.type === 'analyseChair' || data.type === 'importAvatar' || data.type === 'fitChair') && requestNeedsDecompression(data)) {
    const name = needsDecompression(data.bytes) || data.type !== 'fitChair' || !('bytes' in data.body) ? data.fileName : data.body.fileName;
    post({ type: 'progress', id: data.id, stage: 'decompressing', message: `Decompressing ${name}…` });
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
