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
  /** the scale applied: every position of the file times `factor` (about the glTF origin) */
  scale: { factor: number; from: 'as-drawn' | 'factor' | 'auto' | 'real-seat-height'; seatHeightAsDrawn_m: number };
  /** the KHR_materials_variants variant whose materials were read (null: the file's own) */
  materialVariant?: string | null;
  /** the file's KHR_materials_variants variant names, in file order */
  materialVariants?: string[];
  /** the seat material the deformation uses without an override, and why (null without a seat) */
  seatMaterial?: SeatMaterialReport | null;
  timings_ms: { load: number; segment: number; measure: number; total: number };
}

/** The seat's material preset and where it came from (a fit report's with the `material` override). */
export interface SeatMaterialReport {
  preset: string;
  from: 'override' | 'material' | 'node' | 'upholstered' | 'default';
  /** the override, or the glTF material / node name the preset was read from */
  name: string | null;
  /** the KHR_materials_variants variant chosen, or null */
  variant: string | null;
  why: string;
}

/**
 * The model's scale: `scale` a factor or "auto" (the suspectScale warning's suggested factor, 1 without
 * one), or `realSeatHeight_m` (the seat height a product page states); `requireScale` refuses a
 * suspect-scale model given neither (ChairfitError code "suspect-scale", its message naming the factor).
 */
/** `chairfit furniture --json` (paper Sec 6.4): the kind of one piece, why, its front and what is measured, in metres. */
export interface FurnitureReport {
  file: string;
  kind: 'chair' | 'stool' | 'bench' | 'sofa' | 'chaise' | 'desk' | 'table' | 'bed' | 'cabinet' | 'shelf' | 'unknown';
  evidence: string[];
  /** horizontal unit vector: the side a person uses (a bed: towards its foot end) */
  forward: [number, number, number];
  size_m: [number, number, number];
  warnings: { code: string; message: string; suggestedFactor?: number }[];
  scale: { factor: number; from: string; classifiedAtFactor: number };
  /** by kind: desk/table topHeight_m, topThickness_m, topWidth_m, topDepth_m, kneeClearanceHeight_m, kneeClearanceDepth_m,
   * kneeClearanceWidth_m, kneeBlockedBy, frontEdge; bed mattressTopHeight_m, length_m, width_m, mattressThickness_m, headEnd;
   * cabinet/shelf topHeight_m, handles [{position, height_m, opens}], shelfHeights_m, drawerFronts; seating seats */
  parameters: Record<string, unknown>;
  seats?: unknown[];
}

export interface ChairScaleOptions {
  scale?: number | 'auto';
  realSeatHeight_m?: number;
  requireScale?: boolean;
  /** a KHR_materials_variants variant (name, any case, or 0-based index) whose materials are read */
  variant?: string;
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

/**
 * A generated chair's design (chair_generator.h ChairDesign; chairDesignToJson writes every field). Metres
 * and degrees; 0 (or less) for backrestTop_m, lumbarHeight_m or armrestHeight_m means "none".
 */
export interface ChairDesign {
  kind: string;
  seatHeight_m: number;
  seatWidth_m: number;
  seatDepth_m: number;
  seatAngle_deg: number;
  seatToBackAngle_deg: number;
  backrestTop_m: number;
  lumbarHeight_m: number;
  lumbarDepth_m: number;
  armrestHeight_m: number;
  armSides: number;
  cushionThickness_m: number;
  cushionGap_m: number;
  backWrap_m: number;
  backStyle: string;
  backSlats: number;
  seatSlats: number;
  seatCount: number;
  roundSeat: boolean;
  detail: number;
  /** seat material: "medium-foam", "fabric", ... or hard "wood", "plastic", "metal" */
  material: string;
  backMaterial: string;
  frameMaterial: string;
  [key: string]: unknown;
}

export interface GeneratedChairResult {
  glb: Uint8Array;
  design: ChairDesign;
  expected: Record<string, unknown>;
  triangles: number;
}

/** A body for suggestDesign: numbers only (the body data must be loaded). */
export type DesignBody = BodyParams;

/** One design the search evaluated (design_search.h DesignCandidate). */
export interface DesignCandidate {
  design: ChairDesign;
  /** the search's objective: mean over the bodies of (score - checklist deviation), one decimal */
  meanScore: number;
  /** per body, in the order given: E without the pressure term (position and support), 0-100 */
  scores: number[];
}

/** suggestDesign's answer (design_search.h designSearchJson). */
export interface DesignSuggestion {
  start: DesignCandidate;
  best: DesignCandidate;
  evaluations: number;
  /** the parameters that changed, e.g. "seatHeight_m 0.46 -> 0.43" */
  changed: string[];
  /** the best objective after each evaluation */
  history: number[];
}

export class Chairfit {
  version(): string;
  externalBufferUris(bytes: Uint8Array | ArrayBuffer): string[];
  analyseChair(bytes: Uint8Array | ArrayBuffer, fileName?: string, externals?: Record<string, Uint8Array>, options?: ChairScaleOptions): { report: ChairReport; mesh: ChairMesh };
  analyseFurniture(bytes: Uint8Array | ArrayBuffer, fileName?: string, externals?: Record<string, Uint8Array>, options?: { scale?: number | 'auto' }): FurnitureReport;
  defaultChairDesign(kind: string): ChairDesign;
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

/** The fitted pose (`chairfit fit --json` "pose"; names as documented in the README). Positions in chair world metres. */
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
  /** 'hill-climbing' (the paper's solver) or 'pattern-search' (Hooke-Jeeves) */
  optimizer: string;
  /** energy evaluations over all steps */
  evaluations: number;
  support: { feetOnFloor: boolean; feetOnFootrest: boolean; backOnBackrest: boolean; forearmsOnArmrests: boolean; handsOnThighs: boolean };
  /** the Fig 13 behaviours the fit chose: feet reach the floor (else hang, or rest on a rung), the deep-seat rule lets the trunk incline to the backrest, the legs lie along a chaise */
  rules?: { feetReachFloor: boolean; feetOnRung: boolean; trunkLeansToBackrest: boolean; legsOnSeat: boolean };
  /** the chair carries a suspectScale warning: fitted as it is */
  scale?: { suspect: boolean; suggestedFactor: number | null };
  steps: { name: string; iterations: number; resolvedIterations: number; converged: boolean; ms: number }[];
}

export interface FitReport {
  chair: ChairReport;
  avatar: AvatarReport;
  pose: PoseReport;
  /** the seat's deformation: peaks and means in kPa, contact areas in m2, load shares */
  pressure?: unknown;
  /** the ergonomic rating: position, pressure, support, total 0-100, verdict, paper, checklist */
  scores?: unknown;
  timings_ms: Record<string, number>;
}

export type FitBody = { params: BodyParams } | { bytes: Uint8Array | ArrayBuffer; fileName: string; externals?: Record<string, Uint8Array>; stature_m?: number };

export interface Chairfit {
  fitChair(chairBytes: Uint8Array | ArrayBuffer, chairFile: string, chairExternals: Record<string, Uint8Array>, body: FitBody,
    options?: { seat?: number; material?: string; deform?: boolean; solver?: 'static' | 'midpoint'; load?: 'contact' | 'paper'; pressureMap?: boolean;
      optimizer?: 'hill-climbing' | 'pattern-search';
      /** the rating's sentences in cm or in (default 'metric') */
      units?: 'metric' | 'imperial' } & ChairScaleOptions): {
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
  /**
   * Searches a generated chair's parameters for a better score for 1 to 8 bodies (paper Sec 6.3): a
   * pattern search of at most `maxEvaluations` designs (default 40, 1-200), each generated, analysed and
   * fitted for every body. Needs loadBodyData. Throws ChairfitError ("chairfit design: ...").
   */
  suggestDesign(design: Record<string, unknown>, bodies: DesignBody[], options?: { maxEvaluations?: number }): DesignSuggestion;
  /** Kendall's tau-b between two lists of scores for the same items (higher = better), in [-1, 1]. */
  kendallTau(a: number[], b: number[]): number;
}

/** Options of a try-on (fitChair's, and tryOn's). */
export interface TrialOptions {
  seat?: number;
  /** a seat material preset for the seat and back (soft-foam, medium-foam, firm-foam, upholstery, mesh, wood, plastic, metal) */
  material?: string;
  /** deform the seat under the body (default true) */
  deform?: boolean;
  solver?: 'static' | 'midpoint';
  load?: 'contact' | 'paper';
  optimizer?: 'hill-climbing' | 'pattern-search';
}

/** tryOn's options: the try-on's, and which outputs to build besides the report (each default false). */
export interface TryOnOptions extends TrialOptions {
  /** the seated, skinned body as GLB */
  posedGlb?: boolean;
  /** the chair as the body leaves it (deformed), with kPa per vertex */
  chairMesh?: boolean;
  /** kPa per body vertex */
  bodyPressure?: boolean;
  /** the `--pressure-map` JSON */
  pressureMap?: boolean;
}

export interface TryOnResult {
  /** fitChair's report: chair, avatar, pose, pressure, scores, timings_ms */
  report: FitReport;
  glb: Uint8Array | null;
  chairMesh: { positions: Float32Array; indices: Uint32Array; parts: Uint8Array; pressure_kPa: Float32Array | null } | null;
  bodyPressure_kPa: Float32Array | null;
  pressureMap: unknown | null;
}

/** An analysed chair kept in the core: analyse once, try on many bodies. Holds wasm memory until dispose(). */
export class ChairHandle {
  readonly fileName: string;
  readonly disposed: boolean;
  /** the `chairfit chair --json` report */
  readonly report: ChairReport;
  readonly seatCount: number;
  readonly triangles: number;
  /** copies of the chair's mesh */
  mesh(): ChairMesh;
  /** frees the chair in the core; calling it twice is harmless, using the handle afterwards throws */
  dispose(): void;
}

/** A built or imported body kept in the core (with its skinner, built on the first try-on). */
export class BodyHandle {
  readonly disposed: boolean;
  /** the `chairfit avatar --json` report */
  readonly report: AvatarReport;
  readonly vertices: number;
  /** the skinned GLB in its rest pose, written on each call */
  restGlb(): Uint8Array;
  dispose(): void;
}

export interface Chairfit {
  /** Loads, segments and measures a chair once: a handle for tryOn. Throws ChairfitError ("chairfit chair: FILE: ..."). */
  analyseChairHandle(bytes: Uint8Array | ArrayBuffer, fileName?: string, externals?: Record<string, Uint8Array>, options?: ChairScaleOptions): ChairHandle;
  /** Builds a body from measurements once (needs loadBodyData): a handle for tryOn. */
  buildBodyHandle(params: BodyParams): BodyHandle;
  /** Reads, rigs and measures an avatar file once: a handle for tryOn. */
  importAvatarHandle(bytes: Uint8Array | ArrayBuffer, fileName?: string, externals?: Record<string, Uint8Array>, stature_m?: number): BodyHandle;
  /** fitChair on handles: the same report; the GLB, meshes and pressure arrays only when asked for. */
  tryOn(chair: ChairHandle, body: BodyHandle, options?: TryOnOptions): TryOnResult;
  /** The core's memory: bytes malloc holds now and the wasm memory's size. */
  heapStats(): { usedBytes: number; heapBytes: number };
}

export function loadChairfit(moduleOptions?: { wasmBinary?: ArrayBuffer | Uint8Array; locateFile?: (path: string) => string }): Promise<Chairfit>;
