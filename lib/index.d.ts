// Types of the chairfit node library (lib/index.js).
import type { BodyParams, ChairReport, FitReport } from '../wasm/js/chairfit.js';

export type { BodyParams, ChairReport, FitReport };

/** Raised for every failure, with a one-line message naming the file and the problem. */
export class ChairfitError extends Error {
  /** e.g. "invalid-input", "no-seat", "too-large", "unsupported", "file-not-found", "unsafe-uri", "bad-job" */
  code: string;
  constructor(code: string, message: string);
}

/** A model: a path, or bytes (e.g. an upload) with the file name used in messages and their external buffers. */
export type Model = string | { bytes: Uint8Array | ArrayBuffer; fileName?: string; externals?: Record<string, Uint8Array> };

export interface FitOptions {
  /** the seat to sit on, from 0 (sofas and benches have several) */
  seat?: number;
  /** seat material preset: soft-foam, medium-foam, firm-foam, upholstery, mesh, wood, plastic, metal */
  material?: string;
  /** 'hill-climbing' (the paper's solver, default) or 'pattern-search' (Hooke-Jeeves) */
  optimizer?: 'hill-climbing' | 'pattern-search';
  /** the rating's sentences in cm and kg ('metric', default) or inches and pounds ('imperial') */
  units?: 'metric' | 'imperial';
  /** a chair drawn at another scale: 'auto' (the factor the analysis suggests) or a factor; a chair the analysis
   * flags suspectScale is refused (code 'suspect-scale') without this or realSeatHeight_m */
  scale?: number | 'auto';
  /** the seat height the product states, in metres: the scale that gives it */
  realSeatHeight_m?: number;
  /** an adjustable seat [low, high] in metres: rated at the setting best for the body (the report's `setting`) */
  seatHeightRange_m?: [number, number];
}

/** A body from numbers, or the user's own avatar file (with their stature in metres when known). */
export type Sitter = { body: BodyParams; avatar?: undefined } | { avatar: Model; stature_m?: number; body?: undefined };

export type FitRequest = { chair: Model; posed?: boolean; pressureMap?: boolean } & Sitter & FitOptions;

export interface FitResult extends FitReport {
  /** the seated, skinned body (GLB), when posed: true */
  glb?: Uint8Array;
  /** kPa per chair vertex and per body vertex, when pressureMap: true */
  pressureMap?: unknown;
}

/** One line of a ranking (as `chairfit rank --json`); a pair that could not be fitted has `error` and null scores. */
export interface RankRow {
  rank: number;
  name: string;
  total: number | null;
  verdict: string | null;
  position: number | null;
  pressure: number | null;
  support: number | null;
  seatPeak_kPa: number | null;
  worstIssue: string | null;
  error?: { code: string; message: string };
}

export type RankRequest =
  | ({ chairs: Model[] } & Sitter & FitOptions)
  | ({ chair: Model; family: ({ name?: string } & Sitter)[] } & FitOptions);

/** A batch job, one line of JOBS.ndjson. */
export interface Job extends FitOptions {
  id: string | number;
  chair: string;
  body?: BodyParams;
  avatar?: string | { file: string; stature_m?: number };
  seatHeight_m?: number;
  seatHeightRange_m?: [number, number];
}

/** One result line: scores, pressure and the pose (without per-step timings) as `chairfit fit --json` gives them. */
export type JobResult =
  | { id: string | number; ok: true; scores: unknown; pressure: unknown; pose: Record<string, unknown> }
  | { id: string | number | null; ok: false; error: { code: string; message: string } };

export interface BatchOptions {
  /** called as each job finishes */
  onResult?: (result: JobResult) => void;
  /** worker threads, one wasm core each (default: the cores, at most 8) */
  workers?: number;
  /** the folder jobs may read; relative paths resolve against it (default: the current folder) */
  root?: string;
}

export interface AccommodateRequest {
  /** the chair: a path */
  chair: string;
  /** 'ansur-women', 'ansur-men' or 'ansur' (half and half; default) */
  population?: string;
  /** bodies drawn (default 100) */
  sample?: number;
  /** the sample's seed (default 1): the same seed, the same answer */
  seed?: number;
  seatHeightRange_m?: [number, number];
  material?: string;
  seat?: number;
  workers?: number;
  onProgress?: (done: number, total: number) => void;
}

export interface Accommodation {
  population: string;
  sample: number;
  seed: number;
  chair: string;
  /** share of the bodies fitted with a verdict of good or excellent */
  accommodated: number;
  /** per checklist id: share of the bodies fitted that fail it (score -10) */
  items: Record<string, number>;
  /** lowest and highest stature accommodated, null when nobody is */
  statureRange_m: [number, number] | null;
  fitted: number;
  notFitted: { code: string; message: string; bodies: number }[];
  seatHeightRange_m?: [number, number];
  /** the settings an adjustable seat was rated at */
  settings_m?: { low: number; median: number; high: number };
}

export interface Chairfit {
  analyse(chair: Model): Promise<ChairReport>;
  fit(request: FitRequest): Promise<FitResult>;
  rank(request: RankRequest): Promise<RankRow[]>;
  batch(jobs: Job[], options?: BatchOptions): Promise<JobResult[]>;
  accommodate(request: AccommodateRequest): Promise<Accommodation>;
  close(): Promise<void>;
}

/** A separate instance (its own core thread); `root` confines its files, `workers` sizes its batch pool. */
export function createChairfit(options?: { root?: string | null; workers?: number }): Chairfit;

export function analyse(chair: Model): Promise<ChairReport>;
export function fit(request: FitRequest): Promise<FitResult>;
export function rank(request: RankRequest): Promise<RankRow[]>;
export function batch(jobs: Job[], options?: BatchOptions): Promise<JobResult[]>;
export function accommodate(request: AccommodateRequest): Promise<Accommodation>;
/** Ends the shared core's thread. */
export function close(): Promise<void>;
/** The result line a batch writes for a fit report. */
export function resultOf(id: string | number, report: FitReport): JobResult;
