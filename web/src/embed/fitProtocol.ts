// The fit request of the embed's worker, beside the app's protocol (protocol.ts): the same message
// shapes as the app's `fitChair` request (a chair file, a body from numbers, the seat), so that once
// protocol.ts carries it this file can go and the embed talk to CoreClient.fitChair instead.
// Every other request (analyseChair, loadBodyData) is the app's own, answered by workerHandlers.ts.
import type { BodyParams, FitReport } from '../../../wasm/js/chairfit.js';
import {
  isWorkerRequest,
  type ChairMeshData,
  type ErrorResponse,
  type ProgressResponse,
  type ResultResponse,
  type WorkerRequest,
} from '../protocol';

/** The fit report; `scores` is there once the core rates the fit (Sec 5.4), and absent before. */
export type FitResultReport = FitReport;

/** Seat a body made from numbers (the worker must have the body data) on seat `seat` (default 0) of a chair. */
export interface FitChairRequest {
  type: 'fitChair';
  id: number;
  bytes: Uint8Array;
  fileName: string;
  externals: Record<string, Uint8Array>;
  body: { params: BodyParams };
  seat?: number;
}

/** A fit: the report, the posed skinned body (chair world coordinates) and the chair's mesh, all transferred. */
export interface FitResultResponse {
  type: 'result';
  request: 'fitChair';
  id: number;
  elapsed_ms: number;
  report: FitResultReport;
  glb: Uint8Array;
  chairMesh: ChairMeshData;
}

/** The embed's progress stages: the app's, and the fit. */
export interface FitProgressResponse {
  type: 'progress';
  id: number;
  stage: ProgressResponse['stage'] | 'fitting';
  message: string;
}

export type EmbedRequest = WorkerRequest | FitChairRequest;
export type EmbedResponse = ResultResponse | FitResultResponse | ErrorResponse | ProgressResponse | FitProgressResponse;

const isObject = (x: unknown): x is Record<string, unknown> => typeof x === 'object' && x !== null;

/** True when `data` is a well-formed fitChair request. */
export function isFitChairRequest(data: unknown): data is FitChairRequest {
  if (!isObject(data) || data.type !== 'fitChair' || typeof data.id !== 'number') return false;
  return data.bytes instanceof Uint8Array && typeof data.fileName === 'string' && isObject(data.externals) &&
    Object.values(data.externals).every((v) => v instanceof Uint8Array) &&
    isObject(data.body) && isObject(data.body.params) &&
    (data.seat === undefined || (Number.isInteger(data.seat) && (data.seat as number) >= 0));
}

/** True for any request the embed's worker answers. */
export function isEmbedRequest(data: unknown): data is EmbedRequest {
  return isFitChairRequest(data) || isWorkerRequest(data);
}
