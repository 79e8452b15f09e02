// Messages between the main thread (CoreClient) and the core's worker (chairfit.worker.ts).
// Every request carries an id; the worker answers it with zero or more `progress` messages and then
// exactly one `result` or `error` with the same id. A `result` names the request it answers in `request`.
// Typed-array buffers travel in transfer lists. Requests are handled one at a time, in the order sent.
import type { AvatarReport, BodyParams, ChairDesign, ChairReport, DesignSuggestion } from '../../wasm/js/chairfit.js';
import type { FitResultReport } from './fitReport';

/**
 * The chair's scale, for a model drawn at another scale (a report's suspectScale warning): `scale` a
 * factor or "auto" (the warning's suggested factor), or `realSeatHeight_m` (the seat height a product
 * page states). Neither: the model as drawn. The report's `scale` says what was applied.
 */
export interface ChairScaleChoice {
  scale?: number | 'auto';
  realSeatHeight_m?: number;
}

/** Analyse a .glb or .gltf held in memory. `externals` maps a buffer URI, as written in the .gltf, to its bytes. */
export interface AnalyseChairRequest extends ChairScaleChoice {
  type: 'analyseChair';
  id: number;
  bytes: Uint8Array;
  fileName: string;
  externals: Record<string, Uint8Array>;
}

/**
 * Load the body data buildBody needs: the MakeHuman pack (public/data/body-pack.bin) and the ANSUR II
 * calibration (data/body-calibration.json, as text or parsed). Once per worker; CoreClient sends it again
 * to a respawned worker.
 */
export interface LoadBodyDataRequest {
  type: 'loadBodyData';
  id: number;
  pack: Uint8Array;
  calibration: string | object;
}

/** A body from sex, stature, mass, age and optional measurements (metres, kg, years). */
export interface BuildBodyRequest {
  type: 'buildBody';
  id: number;
  params: BodyParams;
}

/**
 * Read, rig and measure the user's own avatar file (rigged GLB/glTF, or an OBJ/PLY/glTF scan). `stature_m`
 * is the user's stature for a scan normalised to height 1 or in unknown units; 0 = let the file's units decide.
 */
export interface ImportAvatarRequest {
  type: 'importAvatar';
  id: number;
  bytes: Uint8Array;
  fileName: string;
  externals: Record<string, Uint8Array>;
  stature_m: number;
}

/**
 * The body a fit seats: one from numbers (metres, kg, years; the worker must have the body data, as for
 * buildBody), or the user's own avatar file (as for importAvatar; `stature_m` 0 = let the file decide).
 */
export type FitBodyInput =
  | { params: BodyParams }
  | { bytes: Uint8Array; fileName: string; externals: Record<string, Uint8Array>; stature_m: number };

/**
 * Seat a body on a chair (the core's fitChair): the chair file as for analyseChair, the body, and the seat
 * to sit on (default 0; sofas and benches have several). The chair is analysed again in the same call.
 */
export interface FitChairRequest extends ChairScaleChoice {
  type: 'fitChair';
  id: number;
  bytes: Uint8Array;
  fileName: string;
  externals: Record<string, Uint8Array>;
  body: FitBodyInput;
  seat?: number;
  /** the units of the rating's sentences (the form's units); default metric */
  units?: 'metric' | 'imperial';
}

/** The generator's default design of a chair kind ("office", "dining", "armchair", ..., "child"). */
export interface DefaultChairDesignRequest {
  type: 'defaultChairDesign';
  id: number;
  kind: string;
}

/**
 * Make a chair from a design (the core's generateChair): a labelled GLB, the design as the generator read
 * it (every field) and the parameters the chair should measure. An invalid design is an error reply whose
 * message says which value is out of range.
 */
export interface GenerateChairRequest {
  type: 'generateChair';
  id: number;
  design: Partial<ChairDesign> & { kind: string };
}

/**
 * Search a generated chair's parameters for a better score for 1 to 8 bodies from numbers (the core's
 * suggestDesign, paper Sec 6.3; the worker must have the body data). One blocking call: a few hundred ms
 * per body and design, so `maxEvaluations` (default 12 here, 1-200) sets the time; cancel stops the worker.
 */
export interface SuggestDesignRequest {
  type: 'suggestDesign';
  id: number;
  design: Partial<ChairDesign> & { kind: string };
  bodies: BodyParams[];
  maxEvaluations?: number;
}

export type WorkerRequest = AnalyseChairRequest | LoadBodyDataRequest | BuildBodyRequest | ImportAvatarRequest | FitChairRequest |
  DefaultChairDesignRequest | GenerateChairRequest | SuggestDesignRequest;
export type RequestType = WorkerRequest['type'];

/** The analysed mesh: world space, metres, Y up; one part code per triangle (index into PART_NAMES). */
export interface ChairMeshData {
  positions: Float32Array;
  indices: Uint32Array;
  parts: Uint8Array;
}

interface ResultBase {
  type: 'result';
  id: number;
  /** time spent in the worker on this request, including the wait for the core to load */
  elapsed_ms: number;
}

export interface ChairResultResponse extends ResultBase {
  request: 'analyseChair';
  report: ChairReport;
  mesh: ChairMeshData;
}

export interface BodyDataResultResponse extends ResultBase {
  request: 'loadBodyData';
}

/**
 * A body, built or imported: the avatar report (joints, anthropometry, warnings) and a skinned GLB over the
 * 18 joints (feet on y = 0, facing +Z, metres) that three.js GLTFLoader loads as a SkinnedMesh.
 */
export interface AvatarResultResponse extends ResultBase {
  request: 'buildBody' | 'importAvatar';
  report: AvatarReport;
  glb: Uint8Array;
}

/**
 * A fit: the report (chair, avatar, pose, timings_ms; later also scores and pressure), the posed body as a
 * skinned GLB in the chair's world coordinates (the pose is in its joint nodes: GLTFLoader gives a
 * SkinnedMesh already seated), and the chair's mesh in the same coordinates.
 */
export interface FitResultResponse extends ResultBase {
  request: 'fitChair';
  report: FitResultReport;
  glb: Uint8Array;
  /** the chair as the body leaves it: deformed by the seat's give when the fit deformed it */
  chairMesh: ChairMeshData;
  /** kPa per chair vertex (chairMesh order) and per body vertex (the GLB's order); null without a deformation */
  pressure?: { chair: Float32Array; body: Float32Array } | null;
}

export interface ChairDesignResultResponse extends ResultBase {
  request: 'defaultChairDesign';
  design: ChairDesign;
}

/** A generated chair: its GLB (transferred), the design as generated, and what it should measure. */
export interface GeneratedChairResultResponse extends ResultBase {
  request: 'generateChair';
  glb: Uint8Array;
  design: ChairDesign;
  expected: Record<string, unknown>;
  triangles: number;
}

/** The design search's answer: the start and best designs with their scores, what changed, the history. */
export interface SuggestDesignResultResponse extends ResultBase {
  request: 'suggestDesign';
  suggestion: DesignSuggestion;
}

export type ResultResponse = ChairResultResponse | BodyDataResultResponse | AvatarResultResponse | FitResultResponse |
  ChairDesignResultResponse | GeneratedChairResultResponse | SuggestDesignResultResponse;

export interface ErrorResponse {
  type: 'error';
  id: number;
  /** the core's status code name (e.g. "invalid-input", "no-seat"), or "core-load-failed", "invalid-request", "internal" */
  code: string;
  /** one readable sentence; for core errors it starts with the component ("chairfit chair: file.glb: ...") */
  message: string;
}

export type ProgressStage = 'loading-core' | 'decompressing' | 'analysing' | 'loading-body-data' | 'building-body' | 'importing-avatar' | 'fitting' |
  'designing' | 'generating' | 'suggesting';

export interface ProgressResponse {
  type: 'progress';
  id: number;
  stage: ProgressStage;
  message: string;
}

export type WorkerResponse = ResultResponse | ErrorResponse | ProgressResponse;

/** Posts a response, optionally transferring buffers (the worker's `self.postMessage`, or a test's collector). */
export type PostResponse = (message: WorkerResponse, transfer?: Transferable[]) => void;

const isObject = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null;
const isExternals = (x: unknown): x is Record<string, Uint8Array> =>
  isObject(x) && Object.values(x).every((v) => v instanceof Uint8Array);

const isFitBody = (x: unknown): x is FitBodyInput =>
  isObject(x) && (isObject(x.params) ||
    (x.bytes instanceof Uint8Array && typeof x.fileName === 'string' && isExternals(x.externals) && typeof x.stature_m === 'number'));

const isDesign = (x: unknown): boolean => isObject(x) && typeof x.kind === 'string';

/** True when `data` looks like a request this protocol knows. */
/** A scale choice's fields, when present, have their types (the core checks the ranges and names a bad value). */
function isScaleChoice(data: Record<string, unknown>): boolean {
  return (data.scale === undefined || data.scale === 'auto' || typeof data.scale === 'number') &&
    (data.realSeatHeight_m === undefined || typeof data.realSeatHeight_m === 'number');
}

export function isWorkerRequest(data: unknown): data is WorkerRequest {
  if (!isObject(data) || typeof data.id !== 'number') return false;
  switch (data.type) {
    case 'analyseChair':
      return data.bytes instanceof Uint8Array && typeof data.fileName === 'string' && isExternals(data.externals) && isScaleChoice(data);
    case 'loadBodyData':
      return data.pack instanceof Uint8Array && (typeof data.calibration === 'string' || isObject(data.calibration));
    case 'buildBody':
      return isObject(data.params);
    case 'importAvatar':
      return data.bytes instanceof Uint8Array && typeof data.fileName === 'string' && isExternals(data.externals) &&
        typeof data.stature_m === 'number';
    case 'fitChair':
      return data.bytes instanceof Uint8Array && typeof data.fileName === 'string' && isExternals(data.externals) &&
        isFitBody(data.body) && (data.seat === undefined || (Number.isInteger(data.seat) && (data.seat as number) >= 0)) &&
        (data.units === undefined || data.units === 'metric' || data.units === 'imperial') && isScaleChoice(data);
    case 'defaultChairDesign':
      return typeof data.kind === 'string' && data.kind !== '';
    case 'generateChair':
      return isDesign(data.design);
    case 'suggestDesign':
      return isDesign(data.design) && Array.isArray(data.bodies) && data.bodies.length > 0 && data.bodies.every(isObject) &&
        (data.maxEvaluations === undefined || (Number.isInteger(data.maxEvaluations) && (data.maxEvaluations as number) >= 1));
    default:
      return false;
  }
}

/**
 * A buffer that can be transferred without cutting anything else out: `view` must own all of it.
 * Otherwise (a view into a larger buffer) the bytes are copied into a buffer of their own first.
 */
export function ownBuffer<T extends Uint8Array | Float32Array | Uint32Array>(view: T): T {
  if (view.byteOffset === 0 && view.byteLength === view.buffer.byteLength && view.buffer instanceof ArrayBuffer) return view;
  return view.slice() as T;
}
