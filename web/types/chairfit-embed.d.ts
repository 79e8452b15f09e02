// Types of chairfit-embed.js for the pages and apps that use <chair-fit> and <chair-fit-body> (copied into
// the built site beside the script, with custom-elements.json). Self-contained: metres, kilograms,
// degrees, kilopascals; glTF Y up; a chair's sitter faces +Z. Checked against the element's own table
// (web/src/embed/elementSpec.ts) by tests/unit/elementSpec.test.ts.

export type ChairFitState = 'idle' | 'loading' | 'ready' | 'fitting' | 'fitted' | 'error';

/** A body from numbers (the body attribute's JSON; the score event's body). */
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

/** A seat's design parameters as chairfit measured them (paper Sec 5.1). */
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

/** chairfit's analysis of a chair file (the element's `report`, the load event's detail.report). */
export interface ChairReport {
  file: string;
  forward: [number, number, number];
  seats: { centre: [number, number, number]; frontPoint: [number, number, number]; referencePoint: [number, number, number]; designParameters: DesignParameters }[];
  seatCount: number;
  parts: { seat: number; back: number; arm: number; other: number };
  size_m: [number, number, number];
  triangles: number;
  upholstered: boolean;
  /** e.g. {code: "suspectScale", message, suggestedFactor} */
  warnings: { code: string; message: string; suggestedFactor?: number }[];
  /** the scale applied to the file (when the core reports it) */
  scale?: { factor: number; from: 'as-drawn' | 'factor' | 'auto' | 'real-seat-height'; seatHeightAsDrawn_m: number };
  [key: string]: unknown;
}

/** `load`: the chair is analysed and drawn. */
export interface LoadDetail { url: string; report: ChairReport }
/** `error`: the sentence shown in the card and a code (a file problem's kind, or the core's error code). */
export interface ErrorDetail { message: string; code: string }
/** `progress`: a stage began (fetching, analysing, loading-body-data, fitting, ...). */
export interface ProgressDetail { stage: string; message: string }

/** `score`: a fit finished. */
export interface ScoreDetail {
  chair: { url: string; file: string; seat: number; seatCount: number; designParameters: DesignParameters | null };
  body: { sex: 'female' | 'male'; stature_m: number; mass_kg: number };
  pose: {
    /** the 18 joints, chair coordinates, metres */
    joints: Record<string, [number, number, number]>;
    angles_deg: Record<string, number>;
    support: { feetOnFloor: boolean; feetOnFootrest: boolean; backOnBackrest: boolean; forearmsOnArmrests: boolean; handsOnThighs: boolean };
    contacts_m2: Record<string, number>;
    converged: boolean;
    seat: number;
    maxPenetration_m: number;
  };
  /** the core's ergonomic scores (total E 0-100, position, pressure, support, verdict, checklist), or null */
  scores: ({ total: number; position: number; pressure: number; support: number; verdict: string; checklist: unknown[] } & Record<string, unknown>) | null;
  /** the sentences shown in the card */
  summary: string[];
  elapsed_ms: number;
}

export interface ChairFitElementEventMap extends Omit<HTMLElementEventMap, 'load' | 'error' | 'progress'> {
  load: CustomEvent<LoadDetail>;
  error: CustomEvent<ErrorDetail>;
  progress: CustomEvent<ProgressDetail>;
  score: CustomEvent<ScoreDetail>;
}

export interface ChairFitElement extends HTMLElement {
  /** attribute chair */
  chair: string | null;
  /** attribute body: JSON BodyParams */
  body: string | null;
  /** attribute units */
  units: 'metric' | 'imperial' | null;
  /** attribute loading (default "lazy") */
  loading: 'lazy' | 'eager';
  /** attribute poster */
  poster: string | null;
  /** attribute alt */
  alt: string | null;
  /** attribute product-name */
  productName: string | null;
  /** attribute variant */
  variant: string | null;
  /** attribute parts */
  parts: boolean;
  /** attribute scale: "auto" or a factor */
  scale: 'auto' | `${number}` | null;
  /** attribute real-seat-height-cm */
  realSeatHeightCm: number | null;
  /** attribute crossorigin */
  crossOrigin: 'anonymous' | 'use-credentials' | null;
  /** attribute lang (HTMLElement's own) */
  lang: string;
  readonly state: ChairFitState;
  readonly error: string | null;
  readonly report: ChairReport | null;
  readonly variants: readonly string[];
  readonly lastScore: ScoreDetail | null;
  tryIt(): Promise<void>;
  toBlob(): Promise<Blob>;
  savePicture(): Promise<void>;
  reportHtml(): Promise<string>;
  printReport(): Promise<void>;
  addEventListener<K extends keyof ChairFitElementEventMap>(type: K, listener: (this: ChairFitElement, ev: ChairFitElementEventMap[K]) => unknown, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof ChairFitElementEventMap>(type: K, listener: (this: ChairFitElement, ev: ChairFitElementEventMap[K]) => unknown, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | EventListenerOptions): void;
}

export interface ChairFitBodyElementEventMap extends Omit<HTMLElementEventMap, 'change'> {
  change: CustomEvent<BodyParams>;
}

export interface ChairFitBodyElement extends HTMLElement {
  /** attribute units */
  units: 'metric' | 'imperial' | null;
  /** attribute lang (HTMLElement's own) */
  lang: string;
  readonly value: BodyParams;
  addEventListener<K extends keyof ChairFitBodyElementEventMap>(type: K, listener: (this: ChairFitBodyElement, ev: ChairFitBodyElementEventMap[K]) => unknown, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
}

export declare const ChairFitElement: { prototype: ChairFitElement; new (): ChairFitElement; readonly observedAttributes: string[] };
export declare const ChairFitBodyElement: { prototype: ChairFitBodyElement; new (): ChairFitBodyElement; readonly observedAttributes: string[] };

declare global {
  interface HTMLElementTagNameMap {
    'chair-fit': ChairFitElement;
    'chair-fit-body': ChairFitBodyElement;
  }
}
