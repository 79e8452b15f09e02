// Types for wasm/js/chairfit.js.
export type PartName = 'unknown' | 'seat' | 'back' | 'arm' | 'headrest' | 'footrest' | 'other';
export const PART_NAMES: PartName[];

export interface DesignParameters {
  seatHeight_m: number;
  seatWidth_m: number;
  seatDepth_m: number;
  seatAngle_deg: number;
  seatToBackAngle_deg: number | null;
  backrestTop_m: number | null;
  lumbarHeight_m: number | null;
  armrestHeight_m: number | null;
}

export interface SeatReport {
  /** centre of the seat's top surface (world, metres) */
  centre: [number, number, number];
  /** foremost top point of the seat pan */
  frontPoint: [number, number, number];
  /** seat reference point (SRP): the seat top at its rear edge; heights of back, lumbar and arms are above it */
  referencePoint: [number, number, number];
  designParameters: DesignParameters;
}

export interface ChairReport {
  file: string;
  labelsFrom: 'extras' | 'OMI_seat' | 'names' | 'auto';
  /** the sitter's facing direction (horizontal unit vector) */
  forward: [number, number, number];
  seats: SeatReport[];
  seatCount: number;
  /** triangle counts per part group */
  parts: { seat: number; back: number; arm: number; other: number };
  /** bounding-box size in metres */
  size_m: [number, number, number];
  triangles: number;
  upholstered: boolean;
  upholsteredFrom: 'names' | 'geometry' | null;
  /** e.g. {code: "suspectScale", message, suggestedFactor} */
  warnings: { code: string; message: string; suggestedFactor?: number }[];
  timings_ms: { load: number; segment: number; measure: number; total: number };
}

export interface ChairMesh {
  positions: Float32Array;
  indices: Uint32Array;
  /** one part code per triangle, index into PART_NAMES */
  parts: Uint8Array;
}

export class ChairfitError extends Error {
  code: string;
  constructor(code: string, message: string);
}

export interface GeneratedChairResult {
  glb: Uint8Array;
  design: Record<string, unknown>;
  expected: Record<string, unknown>;
  triangles: number;
}

export class Chairfit {
  version(): string;
  externalBufferUris(bytes: Uint8Array | ArrayBuffer): string[];
  analyseChair(bytes: Uint8Array | ArrayBuffer, fileName?: string, externals?: Record<string, Uint8Array>): { report: ChairReport; mesh: ChairMesh };
  defaultChairDesign(kind: string): Record<string, unknown>;
  generateChair(design: Record<string, unknown>, options?: { labelled?: boolean; zUpRoot?: boolean; centimetres?: boolean; useMatrix?: boolean }): GeneratedChairResult;
}

export interface BodyParams {
  sex: 'female' | 'male';
  stature_m: number;
  mass_kg: number;
  age_years?: number;
  poplitealHeight_m?: number;
  buttockPoplitealLength_m?: number;
  hipBreadthSitting_m?: number;
  elbowRestHeight_m?: number;
}

export interface AvatarReport {
  source: 'parametric' | 'rigged' | 'scan';
  joints: Record<string, [number, number, number]>;
  anthropometry: Record<string, number | string>;
  rig: { mappedFrom: string | null; unmapped: string[] };
  parts: Record<string, number>;
  vertices: number;
  triangles: number;
  warnings: string[];
  timings_ms?: Record<string, number>;
}

/** The fitted pose (`chairfit fit --json` "pose"; names fixed by issue #4). Positions in chair world metres. */
export interface PoseReport {
  joints: Record<string, [number, number, number]>;
  angles_deg: { l_knee: number; r_knee: number; l_hipFlexion: number; r_hipFlexion: number; l_elbow: number; r_elbow: number; trunkRecline: number; thighSpread: number };
  contacts_m2: { 'buttocks-seat': number; 'thighs-seat': number; 'back-backrest': number; 'feet-floor': number; 'forearms-armrest': number };
  maxPenetration_m: number;
  energy: { contact: number; collision: number; joint: number; total: number };
  iterations: number;
  resolvedIterations: number;
  converged: boolean;
  seat: number;
  optimizer: string;
  support: { feetOnFloor: boolean; feetOnFootrest: boolean; backOnBackrest: boolean; forearmsOnArmrests: boolean; handsOnThighs: boolean };
  steps: { name: string; iterations: number; resolvedIterations: number; converged: boolean; ms: number }[];
}

export interface FitReport {
  chair: ChairReport;
  avatar: AvatarReport;
  pose: PoseReport;
  /** the seat's deformation (issue #5): peaks and means in kPa, contact areas in m2, load shares */
  pressure?: unknown;
  /** the ergonomic rating (issue #5): position, pressure, support, total 0-100, verdict, paper, checklist */
  scores?: unknown;
  timings_ms: Record<string, number>;
}

export type FitBody = { params: BodyParams } | { bytes: Uint8Array | ArrayBuffer; fileName: string; externals?: Record<string, Uint8Array>; stature_m?: number };

export interface Chairfit {
  fitChair(chairBytes: Uint8Array | ArrayBuffer, chairFile: string, chairExternals: Record<string, Uint8Array>, body: FitBody,
    options?: { seat?: number; material?: string; deform?: boolean; solver?: 'static' | 'midpoint'; load?: 'contact' | 'paper'; pressureMap?: boolean }): {
    report: FitReport; glb: Uint8Array;
    /** the chair as the body leaves it (deformed), with kPa per vertex when the seat was deformed */
    chairMesh: { positions: Float32Array; indices: Uint32Array; parts: Uint8Array; pressure_kPa: Float32Array | null };
    /** kPa per body vertex (the GLB's order), null without a deformation */
    bodyPressure_kPa: Float32Array | null;
    pressureMap: unknown | null;
  };
  mpjpe(jointsA: Record<string, [number, number, number]>, jointsB: Record<string, [number, number, number]>): number;
  loadBodyData(packBytes: Uint8Array | ArrayBuffer, calibrationJson: string | object): void;
  buildBody(params: BodyParams): { report: AvatarReport; glb: Uint8Array };
  importAvatar(bytes: Uint8Array | ArrayBuffer, fileName?: string, externals?: Record<string, Uint8Array>, stature_m?: number): { report: AvatarReport; glb: Uint8Array };
}

export function loadChairfit(moduleOptions?: { wasmBinary?: ArrayBuffer | Uint8Array; locateFile?: (path: string) => string }): Promise<Chairfit>;
