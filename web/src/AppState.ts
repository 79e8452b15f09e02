// What the page shows, as plain data for the end-to-end tests (window.__app, read by tests/e2e/*.mjs):
// each controller keeps its part up to date.
import type { AvatarReport, ChairDesign, ChairReport } from '../../wasm/js/chairfit.js';
import { CLEAR_COLOUR } from './constants';
import type { FitResultReport } from './fitReport';
import type { PressureMapPanel } from './pressureMap';
import type { SnapshotCaption } from './snapshot';

/** The body shown, for the e2e tests. */
export interface BodyState {
  /** the saved body's name, or the avatar's file name */
  name: string;
  source: AvatarReport['source'];
  /** as measured on the body by the core */
  stature_m: number;
  mass_kg: number;
}

/** State the end-to-end tests read (tests/e2e/run.mjs). */
export interface AppState {
  /** true once the first demo chair was analysed and drawn (or failed, then `error` says why) */
  ready: boolean;
  /** true while an analysis is running */
  busy: boolean;
  /** report of the chair shown */
  report: ChairReport | null;
  /** title of the chair shown (catalogue name or file name) */
  chair: string | null;
  /** error of the latest action, null when it succeeded */
  error: string | null;
  /** the most recent error, kept after later successes */
  lastError: string | null;
  /** the viewer's clear colour, for counting drawn pixels */
  clearColour: string;
  /** WebGL renderer string, or "" without WebGL */
  gpu: string;
  /** the body shown in the preview, null before the first */
  body: BodyState | null;
  /** true while a body is being built or read (or waits for the debounce) */
  bodyBusy: boolean;
  /** bodies shown so far (increases with every preview update) */
  bodyUpdates: number;
  /** error of the latest body action, null when it succeeded */
  bodyError: string | null;
  fit: FitState;
  family: FamilyState;
  ranking: RankingState;
  designer: DesignerState;
  share: ShareState;
}

/** Results that travel (links, pictures, the report, downloads), for the e2e tests. */
export interface ShareState {
  /** the link the page was opened with (or a new fragment), once read */
  opened: { state: 'opening' | 'done' | 'failed'; error: string | null; body: string | null; chair: string | null } | null;
  /** the last link made with "Copy a link" */
  link: string | null;
  pictures: number;
  lastPicture: { fileName: string; width: number; height: number; bytes: number; caption: SnapshotCaption } | null;
  /** times "Print the report" was used */
  printed: number;
  /** what the print report holds now */
  report: { title: string; picture: boolean; pressureMap: PressureMapPanel[] | null } | null;
  /** files offered for download, by name */
  downloads: string[];
}

/** "Compare my saved bodies", for the e2e tests. */
export interface FamilyState {
  state: 'idle' | 'running' | 'done' | 'cancelled' | 'failed';
  chair: string | null;
  rows: { name: string; feetOnFloor: boolean | null; backSupported: boolean | null; knees: string | null; score: number | null; issue: string | null; error: string | null }[];
  seconds: number | null;
  /** workers the fits were spread over */
  workers: number | null;
}

/** "Rank the catalogue for me", for the e2e tests. */
export interface RankingState {
  state: 'idle' | 'running' | 'done' | 'cancelled' | 'failed';
  body: string | null;
  /** best first, as listed */
  rows: { id: string; name: string; score: number | null; error: string | null }[];
  by: 'score' | 'support' | null;
  seconds: number | null;
  /** workers the fits were spread over */
  workers: number | null;
}

/** Designer mode, for the e2e tests. */
export interface DesignerState {
  active: boolean;
  kind: string | null;
  /** the design the sliders show */
  design: ChairDesign | null;
  /** idle; waiting (the debounce); running (made and fitted in the worker); done; failed */
  state: 'idle' | 'waiting' | 'running' | 'done' | 'failed';
  /** designs made and fitted so far */
  refits: number;
  /** from the end of the debounce to the seated body drawn, ms (the latest refit) */
  lastRefit_ms: number | null;
  /** the seat height the core measured on the design shown, m */
  measuredSeatHeight_m: number | null;
  error: string | null;
  suggestion: { state: 'running' | 'done' | 'cancelled' | 'failed'; bodies: string[]; changed: string[]; before: number | null; after: number | null; seconds: number | null; error: string | null;
    /** designs searched from (in parallel); which one gave the suggestion (0: the sliders') */
    starts?: number; from?: number } | null;
  /** suggestions applied to the sliders */
  applied: number;
}

/** "Try it", for the e2e tests. */
export interface FitState {
  /** idle before the first fit; running; done (the result is drawn); failed; cancelled */
  state: 'idle' | 'running' | 'done' | 'failed' | 'cancelled';
  /** the stage shown while running */
  stage: string;
  /** the latest fit's error ("title: detail"), null when it succeeded */
  error: string | null;
  /** the fit shown on the card and in the 3D view */
  shown: { chair: string; body: string; seat: number } | null;
  report: FitResultReport | null;
  /** true when the shown fit is for another body or chair than those chosen now */
  stale: boolean;
  /** fits shown so far (increases with every result drawn) */
  results: number;
  /** from the click on Try it to the seated body drawn, ms (the latest fit) */
  roundTrip_ms: number | null;
  /** chairs in the comparison list */
  compared: number;
  /** true while the pressure overlay is drawn */
  pressureShown?: boolean;
}

declare global {
  interface Window { __app: AppState }
}

/** The state before anything is shown. */
export function initialAppState(): AppState {
  return {
    ready: false, busy: false, report: null, chair: null, error: null, lastError: null, clearColour: CLEAR_COLOUR, gpu: '',
    body: null, bodyBusy: false, bodyUpdates: 0, bodyError: null,
    fit: { state: 'idle', stage: '', error: null, shown: null, report: null, stale: false, results: 0, roundTrip_ms: null, compared: 0 },
    family: { state: 'idle', chair: null, rows: [], seconds: null, workers: null },
    ranking: { state: 'idle', body: null, rows: [], by: null, seconds: null, workers: null },
    designer: { active: false, kind: null, design: null, state: 'idle', refits: 0, lastRefit_ms: null, measuredSeatHeight_m: null, error: null, suggestion: null, applied: 0 },
    share: { opened: null, link: null, pictures: 0, lastPicture: null, printed: 0, report: null, downloads: [] },
  };
}
