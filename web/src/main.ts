// chairfit web app. "Your body": a body built in the worker from the saved numbers (live, debounced) or
// read from the user's own avatar file, shown in a small preview with its measurements. "The chair": the
// first demo chair straight away, another from the catalogue or a file of the user's own, its measured
// design parameters listed. "Try it": the body seated on the chair in the worker (cancellable), drawn in
// the 3D view and told in words on the result card; the chairs tried for a body are compared. Beside it:
// every saved body on the chair shown, the catalogue ranked for the body, and designer mode (the
// generator's parameters as sliders, the fit rerun as they move, "Suggest" searching for a better design).
import './styles.css';
import './registerServiceWorker';  // offline use (dist/sw.js)
import calibration from '../../data/body-calibration.json';
import type { AvatarReport, ChairDesign, ChairReport } from '../../wasm/js/chairfit.js';
import { AnthropometryTable } from './AnthropometryTable';
import { AvatarDrop } from './AvatarDrop';
import { runBatch } from './batch';
import { BodyComparison, type BodyRow } from './BodyComparison';
import { BodyPanel } from './BodyPanel';
import { BodyPreview } from './BodyPreview';
import { BodyStore } from './BodyStore';
import { CatalogueList, loadCatalogue, type CatalogueEntry } from './CatalogueList';
import { CatalogueRanking, type RankedChair } from './CatalogueRanking';
import { ChairDrop, type ChairFile } from './ChairDrop';
import { ChairViewer } from './ChairViewer';
import { BODY_DEBOUNCE_MS, BODY_PACK_URL, CLEAR_COLOUR, DESIGN_DEBOUNCE_MS, SUGGEST_EVALUATIONS, SUGGEST_MAX_BODIES } from './constants';
import { CoreClient, isCancelled, type BodyResult, type FitResult, type GeneratedChair } from './CoreClient';
import { Debounce } from './Debounce';
import { designKey, designProblem, summariseSuggestion } from './design';
import { DesignerPanel } from './DesignerPanel';
import { FitBar } from './FitBar';
import { FitCard } from './FitCard';
import { FitComparison, type ComparisonEntry } from './FitComparison';
import { fitFacts, mainIssue, pressureOf, rankFits, scoresOf, type FitResultReport } from './fitReport';
import { pressureScaleTop } from './pressureColours';
import { LatestOnly } from './LatestOnly';
import { MEASUREMENTS, bodyParamsOf, sameBody, type BodyProfile, type BodyValues } from './bodyProfile';
import { avatarProblem, fitProblem, readableMessage, sentence } from './messages';
import type { ModelFile } from './modelFiles';
import type { FitBodyInput, ProgressResponse } from './protocol';
import { ParameterPanel } from './ParameterPanel';
import { Tabs } from './Tabs';
import { formatLength, formatMass, type UnitSystem } from './units';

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
}

/** "Compare my saved bodies", for the e2e tests. */
export interface FamilyState {
  state: 'idle' | 'running' | 'done' | 'cancelled' | 'failed';
  chair: string | null;
  rows: { name: string; feetOnFloor: boolean | null; backSupported: boolean | null; knees: string | null; score: number | null; issue: string | null; error: string | null }[];
  seconds: number | null;
}

/** "Rank the catalogue for me", for the e2e tests. */
export interface RankingState {
  state: 'idle' | 'running' | 'done' | 'cancelled' | 'failed';
  body: string | null;
  /** best first, as listed */
  rows: { id: string; name: string; score: number | null; error: string | null }[];
  by: 'score' | 'support' | null;
  seconds: number | null;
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
  suggestion: { state: 'running' | 'done' | 'cancelled' | 'failed'; bodies: string[]; changed: string[]; before: number | null; after: number | null; seconds: number | null; error: string | null } | null;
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

const app: AppState = {
  ready: false, busy: false, report: null, chair: null, error: null, lastError: null, clearColour: CLEAR_COLOUR, gpu: '',
  body: null, bodyBusy: false, bodyUpdates: 0, bodyError: null,
  fit: { state: 'idle', stage: '', error: null, shown: null, report: null, stale: false, results: 0, roundTrip_ms: null, compared: 0 },
  family: { state: 'idle', chair: null, rows: [], seconds: null },
  ranking: { state: 'idle', body: null, rows: [], by: null, seconds: null },
  designer: { active: false, kind: null, design: null, state: 'idle', refits: 0, lastRefit_ms: null, measuredSeatHeight_m: null, error: null, suggestion: null, applied: 0 },
};
window.__app = app;

function byId(id: string): HTMLElement {
  const e = document.getElementById(id);
  if (!e) throw new Error(`chairfit page: element #${id} missing`);
  return e;
}

/** Imperial where people measure in feet and pounds; metric everywhere else. */
function localUnits(): UnitSystem {
  const lang = (navigator.language || '').toLowerCase();
  return /^en-(us|lr)$|^my\b/.test(lang) ? 'imperial' : 'metric';
}

const client = CoreClient.create();

// ---------------------------------------------------------------------------------------------------
// The chair
// ---------------------------------------------------------------------------------------------------

const panel = new ParameterPanel(byId('panel'));
let viewer: ChairViewer | null = null;
try {
  viewer = new ChairViewer(byId('viewer'), byId('legend'));
  app.gpu = viewer.describeGpu();
} catch (err) {
  byId('viewer').textContent = `The 3D view needs WebGL, which this browser did not provide (${String(err)}). The measurements below still work.`;
  byId('viewer').classList.add('no-webgl');
}
byId('reset-view').addEventListener('click', () => viewer?.resetView());

let sequence = 0;  // only the latest request may change what is shown

/** The chair shown, with its file kept for the fits (the worker gets copies: buffers are transferred). */
interface ChairSource {
  /** "catalogue:<id>" or "file:<name>:<bytes>" */
  key: string;
  title: string;
  fileName: string;
  bytes: Uint8Array;
  externals: Record<string, Uint8Array>;
  catalogueId: string | null;
  report: ChairReport;
}
let currentChair: ChairSource | null = null;

const copyExternals = (ext: Record<string, Uint8Array>): Record<string, Uint8Array> =>
  Object.fromEntries(Object.entries(ext).map(([k, v]) => [k, v.slice()]));

function fail(title: string, message: string): void {
  const detail = app.report ? `${message} The chair shown before is still displayed.` : message;
  panel.showError(title, detail);
  app.error = message;
  app.lastError = message;
}

async function analyse(bytes: Uint8Array, fileName: string, externals: Record<string, Uint8Array>,
  title: string, catalogueId: string | null): Promise<void> {
  const mine = ++sequence;
  const key = catalogueId !== null ? `catalogue:${catalogueId}` : `file:${fileName}:${bytes.byteLength}`;
  const kept = { bytes: bytes.slice(), externals: copyExternals(externals) };
  app.busy = true;
  catalogue.setBusy(true);
  panel.setStatus(`Analysing ${title}…`);
  updateFitTarget();
  try {
    const result = await client.analyseChair(bytes, fileName, externals, (p) => {
      if (mine === sequence) panel.setStatus(p.message);
    });
    if (mine !== sequence) return;
    viewer?.showChair(result.mesh, result.report, title);
    panel.clearError();
    panel.showReport(result.report, title, result.elapsed_ms);
    catalogue.setSelected(catalogueId);
    app.report = result.report;
    app.chair = title;
    app.error = null;
    currentChair = { key, title, fileName, bytes: kept.bytes, externals: kept.externals, catalogueId, report: result.report };
    void chairOrBodyChanged();
  } catch (err) {
    if (mine !== sequence) return;
    if (isCancelled(err)) {
      // The worker was restarted for something else (a cancelled fit): read the chair again.
      void analyse(kept.bytes, fileName, kept.externals, title, catalogueId);
      return;
    }
    fail(`Could not open ${fileName}`, readableMessage(err, fileName));
  } finally {
    if (mine === sequence) {
      app.busy = false;
      catalogue.setBusy(false);
      panel.setStatus('');
      updateFitTarget();
    }
  }
}

/** The demo catalogue (index.json), once read. */
let catalogueEntries: CatalogueEntry[] = [];
/** Catalogue files fetched so far (the ranking and the picks share them; the worker gets copies). */
const catalogueFiles = new Map<string, Uint8Array>();
const catalogueFileName = (entry: CatalogueEntry): string => entry.file.split('/').pop() || `${entry.id}.glb`;

async function catalogueBytes(entry: CatalogueEntry): Promise<Uint8Array> {
  const kept = catalogueFiles.get(entry.id);
  if (kept) return kept.slice();
  const res = await fetch(entry.file);
  if (!res.ok) throw new Error(`HTTP ${res.status}`);
  const bytes = new Uint8Array(await res.arrayBuffer());
  catalogueFiles.set(entry.id, bytes.slice());
  return bytes;
}

async function pickCatalogueChair(entry: CatalogueEntry): Promise<void> {
  const fileName = catalogueFileName(entry);
  let bytes: Uint8Array;
  try {
    bytes = await catalogueBytes(entry);
  } catch (err) {
    fail(`Could not load ${entry.name}`, `The demo file ${entry.file} did not load (${err instanceof Error ? err.message : String(err)}).`);
    return;
  }
  await analyse(bytes, fileName, {}, entry.name, entry.id);
}

const catalogue = new CatalogueList(byId('catalogue'), (entry) => { void pickCatalogueChair(entry); });

// ---------------------------------------------------------------------------------------------------
// The body
// ---------------------------------------------------------------------------------------------------

const store = new BodyStore(undefined, localUnits());

/** What the preview shows: the body from the numbers (with the values it was built from) or a file. */
let shown: { kind: 'numbers'; values: BodyValues } | { kind: 'file'; fileName: string } | null = null;
/** The body from a file replaces the numbers' body until the numbers are edited again. */
let usingFile: { fileName: string; report: AvatarReport; file: ModelFile & { stature_m: number } } | null = null;
let lastResult: { result: BodyResult; name: string; given: Set<string> } | null = null;

const bodyPanel = new BodyPanel(byId('body'), store, {
  onValues: (values, profile, immediate) => requestBody(values, profile, immediate),
  onInvalid: () => { debounce.cancel(); updateBusy(); },
  onUnits: () => { if (lastResult) anthropometry.show(lastResult.result.report, store.units, lastResult.given); updateCaption(); },
  onUseNumbers: () => useNumbers(),
});
const anthropometry = new AnthropometryTable(bodyPanel.anthropometryHost);
let preview: BodyPreview | null = null;
try {
  preview = new BodyPreview(bodyPanel.previewHost);
} catch {
  bodyPanel.previewHost.textContent = 'The preview needs WebGL. The measurements below still work.';
  bodyPanel.previewHost.classList.add('no-webgl');
}

// The body data (the MakeHuman pack and the ANSUR calibration) goes to the worker once; builds wait for it.
const bodyDataSent: Promise<void> = fetch(BODY_PACK_URL)
  .then((res) => {
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    return res.arrayBuffer();
  })
  .then((buffer) => {
    client.loadBodyData(new Uint8Array(buffer), calibration).catch((err: unknown) => {
      bodyFailed(`The body model did not load: ${readableMessage(err, '')}`);
    });
  });
bodyDataSent.catch((err: unknown) => {
  bodyFailed(`The body model's data (${BODY_PACK_URL}) did not load (${err instanceof Error ? err.message : String(err)}). Run "npm run setup" to make it.`);
});

interface BuildRequest { values: BodyValues; profile: BodyProfile }
const builds = new LatestOnly<BuildRequest, BodyResult>(async ({ values }) => {
  await bodyDataSent;
  return client.buildBody(bodyParamsOf(values));
});
const debounce = new Debounce<BuildRequest>(BODY_DEBOUNCE_MS, (r) => { void build(r); });
let latestRequest: BuildRequest | null = null;

function useNumbers(): void {
  usingFile = null;
  bodyPanel.showAvatarInUse(null);
  avatarDrop.setStatus('');
  shown = null;  // the numbers' body is built again, even when it is the one shown before the file
  requestBody(store.selected, store.selected, true);
}

function requestBody(values: BodyValues, profile: BodyProfile, immediate: boolean): void {
  if (usingFile) {
    // Editing the numbers means: use them again.
    usingFile = null;
    bodyPanel.showAvatarInUse(null);
    avatarDrop.setStatus('');
  }
  void chairOrBodyChanged();
  const req = { values: { ...values, measurements: { ...values.measurements } }, profile: { ...profile } };
  latestRequest = req;
  if (shown?.kind === 'numbers' && sameBody(shown.values, values) && !builds.busy) {
    // Nothing to build (a rename, or typing back the same number): the names may have changed.
    debounce.cancel();
    if (lastResult) lastResult.name = profile.name;
    updateCaption();
    updateBusy();
    return;
  }
  if (immediate) { debounce.cancel(); void build(req); }
  else debounce.push(req);
  updateBusy();
}

async function build(req: BuildRequest): Promise<void> {
  updateBusy(true);
  try {
    const outcome = await builds.run(req);
    if (outcome.status === 'superseded' || usingFile) return;
    const given = new Set(MEASUREMENTS.filter((m) => req.values.measurements[m.key] !== undefined).map((m) => m.reportKey));
    await showBody(outcome.result, req.profile.name, given);
    shown = { kind: 'numbers', values: req.values };
    bodyPanel.setNote('');
  } catch (err) {
    if (isCancelled(err)) {
      // The worker was restarted for something else (a cancelled fit): build the latest body again.
      if (req === latestRequest && !usingFile) void build(req);
      return;
    }
    if (req !== latestRequest) return;
    bodyFailed(`This body could not be made: ${readableMessage(err, '')}${lastResult ? ' The preview shows the last body made.' : ''}`);
  } finally {
    updateBusy();
  }
}

function bodyFailed(message: string): void {
  bodyPanel.setNote(message, true);
  app.bodyError = message;
  app.lastError = message;
  updateBusy();
}

async function showBody(result: BodyResult, name: string, given: Set<string>): Promise<void> {
  if (preview) await preview.show(result.glb, describeBody(result.report, name));
  lastResult = { result, name, given };
  anthropometry.show(result.report, store.units, given);
  const a = result.report.anthropometry;
  app.body = { name, source: result.report.source, stature_m: Number(a.stature_m), mass_kg: Number(a.mass_kg) };
  app.bodyUpdates++;
  app.bodyError = null;
  updateCaption();
}

function describeBody(report: AvatarReport, name: string): string {
  const a = report.anthropometry;
  return `${name}: ${formatLength(Number(a.stature_m), store.units)}, ${formatMass(Number(a.mass_kg), store.units)}.`;
}

function updateCaption(): void {
  if (!lastResult) { bodyPanel.setCaption(''); return; }
  const a = lastResult.result.report.anthropometry;
  bodyPanel.setCaption(`${lastResult.name} · ${formatLength(Number(a.stature_m), store.units)} · ${formatMass(Number(a.mass_kg), store.units)}`);
}

function updateBusy(force = false): void {
  const busy = force || builds.busy || debounce.pending || importing;
  app.bodyBusy = busy;
  bodyPanel.setBusy(busy);
}

// --- your own avatar ---

let importing = false;
let importSequence = 0;
const avatarDrop = new AvatarDrop(bodyPanel.avatarHost, (file, stature) => { void importAvatar(file, stature); },
  (fileName, message) => avatarFailed(`Could not use ${fileName}`, sentence(message)),
  () => store.units);

function avatarFailed(title: string, detail: string): void {
  const kept = lastResult ? ' The body shown before is still used.' : '';
  avatarDrop.showError(title, `${detail}${kept}`);
  app.bodyError = `${title}: ${detail}`;
  app.lastError = app.bodyError;
}

async function importAvatar(file: ModelFile, stature_m: number): Promise<void> {
  const mine = ++importSequence;
  let done = '';
  const kept = { fileName: file.fileName, bytes: file.bytes.slice(), externals: copyExternals(file.externals), stature_m };
  importing = true;
  updateBusy();
  updateFitTarget();
  avatarDrop.clearError();
  avatarDrop.setStatus(`Reading ${file.fileName}…`);
  try {
    const result = await client.importAvatar(file.bytes, file.fileName, file.externals, stature_m, {
      onProgress: (p) => { if (mine === importSequence) avatarDrop.setStatus(p.message); },
    });
    if (mine !== importSequence) return;
    await showBody(result, file.fileName, new Set());
    usingFile = { fileName: file.fileName, report: result.report, file: kept };
    shown = { kind: 'file', fileName: file.fileName };
    debounce.cancel();
    builds.clear();
    const kind = result.report.source === 'rigged' ? 'rigged avatar' : 'scan';
    bodyPanel.showAvatarInUse(`Using your ${kind} ${file.fileName} for this visit; your saved bodies are kept.`);
    bodyPanel.setNote('');
    done = `Read ${file.fileName}: a ${kind}, ${formatLength(Number(result.report.anthropometry.stature_m), store.units)} tall. It is shown above.`;
    bodyPanel.revealPreview();
    void chairOrBodyChanged();
  } catch (err) {
    if (mine !== importSequence) return;
    if (isCancelled(err)) {
      // The worker was restarted for something else (a cancelled fit): read the file again.
      void importAvatar({ fileName: kept.fileName, bytes: kept.bytes.slice(), externals: copyExternals(kept.externals) }, stature_m);
      return;
    }
    const problem = avatarProblem(err, file.fileName);
    if (problem.needsStature) {
      avatarDrop.askStature(problem.detail, store.selected.stature_m);
      app.bodyError = problem.detail;
    } else {
      avatarFailed(problem.title, problem.detail);
    }
  } finally {
    if (mine === importSequence) {
      importing = false;
      avatarDrop.setStatus(done);
      updateBusy();
      updateFitTarget();
    }
  }
}

new ChairDrop(byId('drop'),
  (file: ChairFile) => { void analyse(file.bytes, file.fileName, file.externals, file.fileName, null); },
  (fileName, message) => fail(`Could not open ${fileName}`, message.endsWith('.') ? message : `${message}.`),
  (target) => avatarDrop.contains(target));

// ---------------------------------------------------------------------------------------------------
// Try it
// ---------------------------------------------------------------------------------------------------

/** The body a fit would seat now: the avatar file in use, or the selected body's numbers. */
function currentBody(): { key: string; name: string; input: () => FitBodyInput } {
  if (usingFile) {
    const f = usingFile.file;
    return {
      key: `file:${f.fileName}:${f.bytes.byteLength}:${f.stature_m}`, name: f.fileName,
      input: () => ({ bytes: f.bytes.slice(), fileName: f.fileName, externals: copyExternals(f.externals), stature_m: f.stature_m }),
    };
  }
  const params = bodyParamsOf(store.selected);
  return { key: `numbers:${JSON.stringify(params)}`, name: store.selected.name, input: () => ({ params }) };
}

/** A fit made, kept for the comparison and to show it again when its chair and body are chosen again. */
interface TriedFit extends ComparisonEntry {
  /** "<chair key>#<seat>" (chairKey); the chair itself: */
  chair: ChairSource;
  seat: number;
  bodyKey: string;
  bodyName: string;
  glb: Uint8Array;
  /** the deformed chair and the pressure on it and on the body, when the fit deformed the seat */
  overlay: { positions: Float32Array; indices: Uint32Array; chairKpa: Float32Array; bodyKpa: Float32Array; top: number } | null;
}
/** body key -> the fits for that body, by "<chair key>#<seat>" */
const tried = new Map<string, Map<string, TriedFit>>();
/** At most this many fits are kept per body (each holds its posed GLB, about 1 MB). */
const MAX_TRIED_PER_BODY = 12;
let triedCounter = 0;
let shownFit: TriedFit | null = null;
let fitting = false;
let fitSequence = 0;
/** the seat to prefer when a chair is shown again from the comparison list */
let preferredSeat: number | null = null;

/** The long job running (one at a time), with the controller that cancels it. */
type JobKind = 'family' | 'ranking' | 'suggest';
let job: { kind: JobKind; controller: AbortController } | null = null;
const JOB_WAIT: Record<JobKind, string> = {
  family: 'Wait for the comparison of your bodies to finish.',
  ranking: 'Wait for the catalogue ranking to finish.',
  suggest: 'Wait for the design suggestion to finish.',
};

const fitBar = new FitBar(byId('fit-bar'), { onTry: (seat) => { void runFit(seat); }, onCancel: () => cancelFit() });
const fitCard = new FitCard(byId('fit'), () => { void runFit(fitBar.seat); });
const comparison = new FitComparison(fitCard.comparisonHost, (key) => pickTried(key));

function updateFitTarget(): void {
  const body = currentBody();
  const blocked = job ? JOB_WAIT[job.kind] : !currentChair ? (app.busy ? 'Reading the chair…' : 'Choose a chair first.')
    : app.busy ? 'Reading the chair…' : importing ? 'Reading your avatar…' : null;
  fitBar.setTarget(body.name, currentChair?.title ?? null, currentChair?.report.seats.length ?? 0, blocked);
  updateTools();
}

const STAGES: Partial<Record<ProgressResponse['stage'], string>> = {
  'loading-core': 'Starting the fitting engine…',
  'loading-body-data': 'Loading the body model…',
  decompressing: 'Decompressing the file…',
  fitting: 'Seating the body on the chair…',
};

async function runFit(seat: number): Promise<void> {
  const chair = currentChair;
  if (!chair || fitting || job) return;
  const body = currentBody();
  const mine = ++fitSequence;
  const t0 = performance.now();
  fitting = true;
  app.fit.state = 'running';
  app.fit.error = null;
  const stage = (text: string): void => { if (mine === fitSequence) { fitBar.setStage(text); app.fit.stage = text; } };
  fitBar.setRunning('Preparing the fit…');
  app.fit.stage = 'Preparing the fit…';
  fitCard.clearError();
  try {
    const input = body.input();
    if ('params' in input) {
      stage('Waiting for the body model…');
      await bodyDataSent;
    }
    stage('Seating the body on the chair…');
    const result = await client.fitChair({ bytes: chair.bytes.slice(), fileName: chair.fileName, externals: copyExternals(chair.externals) }, input, {
      seat, onProgress: (p) => stage(STAGES[p.stage] ?? p.message),
    });
    if (mine !== fitSequence) return;
    stage('Drawing the result…');
    const entry = rememberFit(chair, body.key, body.name, result, seat);
    await showFit(entry, t0);
    if (mine !== fitSequence) return;
    app.fit.state = 'done';
    fitCard.reveal();
  } catch (err) {
    if (mine !== fitSequence) return;
    if (isCancelled(err)) {
      app.fit.state = 'cancelled';
      fitBar.setNote(shownFit ? 'Fit cancelled. The result shown before stays.' : 'Fit cancelled.');
      return;
    }
    const avatarFile = usingFile && body.key.startsWith('file:') ? usingFile.fileName : null;
    const problem = fitProblem(err, chair.fileName, chair.title, avatarFile);
    const actions = problem.kind === 'avatar' ? [{ label: 'Use the body from my numbers', run: () => useNumbers() }]
      : problem.kind === 'stopped' || problem.kind === 'other' ? [{ label: 'Try it again', run: () => { void runFit(seat); } }] : [];
    fitCard.showError(problem.title, problem.detail, actions);
    app.fit.state = 'failed';
    app.fit.error = `${problem.title}: ${problem.detail}`;
    app.lastError = app.fit.error;
  } finally {
    if (mine === fitSequence) {
      fitting = false;
      app.fit.stage = '';
      fitBar.setIdle();
      updateFitTarget();
    }
  }
}

// ---- Pressure overlay: the deformed seat and the body coloured by pressure (legend on the fit card) ----
const pressureToggle = byId('pressure-toggle') as HTMLButtonElement;
let pressureWanted = false;

function overlayOf(result: { report: FitResultReport; chairMesh: { positions: Float32Array; indices: Uint32Array }; pressure?: { chair: Float32Array; body: Float32Array } | null }): TriedFit['overlay'] {
  const p = pressureOf(result.report);
  if (!result.pressure || !p) return null;
  // The colour map's top: the highest peak, rounded up to 5 kPa (the legend shows the same scale).
  const top = pressureScaleTop(p);
  return { positions: result.chairMesh.positions, indices: result.chairMesh.indices, chairKpa: result.pressure.chair, bodyKpa: result.pressure.body, top };
}

function updatePressureToggle(available: boolean): void {
  pressureToggle.hidden = !available;
  pressureToggle.setAttribute('aria-pressed', String(available && pressureWanted));
  pressureToggle.textContent = available && pressureWanted ? 'Hide pressure' : 'Show pressure';
  app.fit.pressureShown = Boolean(viewer?.pressureVisible);
}

pressureToggle.addEventListener('click', () => {
  pressureWanted = !pressureWanted;
  viewer?.showPressure(pressureWanted);
  updatePressureToggle(true);
});

function cancelFit(): void {
  if (!fitting) return;
  client.cancel();  // the worker is restarted; the chair, avatar or body it was also working on are sent again
}

function seatTitle(title: string, seat: number, seats: number): string {
  return seats > 1 ? `${title}, seat ${seat + 1}` : title;
}

/** Keeps a fit made for a body on a chair (Try it, the family table, the ranking, the designer). */
function rememberFit(chair: ChairSource, bodyKey: string, bodyName: string, result: FitResult, seat: number): TriedFit {
  const s = result.report.pose.seat ?? seat;
  const entry: TriedFit = {
    chairKey: `${chair.key}#${s}`, chairTitle: seatTitle(chair.title, s, chair.report.seats.length), report: result.report, order: ++triedCounter,
    chair, seat: s, bodyKey, bodyName, glb: result.glb, overlay: overlayOf(result),
  };
  remember(entry);
  return entry;
}

function remember(entry: TriedFit): void {
  let forBody = tried.get(entry.bodyKey);
  if (!forBody) { forBody = new Map(); tried.set(entry.bodyKey, forBody); }
  forBody.delete(entry.chairKey);
  forBody.set(entry.chairKey, entry);
  while (forBody.size > MAX_TRIED_PER_BODY) forBody.delete(forBody.keys().next().value as string);
}

/**
 * Draws a fit on the chair shown (when it is that chair) and shows it on the card; `t0` is when Try it
 * was pressed (null for a fit shown again).
 */
async function showFit(entry: TriedFit, t0: number | null, keepView = false): Promise<void> {
  let drawError: unknown = null;
  if (viewer && currentChair?.key === entry.chair.key) {
    await viewer.showSeatedBody(entry.glb, entry.bodyName, { keepView }).catch((err: unknown) => { drawError = err; });
    viewer.setPressureOverlay(entry.overlay, pressureWanted && entry.overlay !== null);
  }
  updatePressureToggle(entry.overlay !== null);
  const roundTrip_ms = t0 !== null ? performance.now() - t0 : null;
  if (roundTrip_ms !== null) app.fit.roundTrip_ms = roundTrip_ms;
  fitCard.show({ report: entry.report, bodyName: entry.bodyName, chairTitle: entry.chairTitle, roundTrip_ms });
  if (drawError) fitCard.showError('The seated body could not be drawn', `${readableMessage(drawError, '')} The numbers below are still right.`);
  shownFit = entry;
  fitBar.selectSeat(entry.seat);
  app.fit.shown = { chair: entry.chairTitle, body: entry.bodyName, seat: entry.seat };
  app.fit.report = entry.report;
  app.fit.results++;
  refreshStale();
}

/** After the chair or the body changed: show a fit already made for both, or mark the one shown as stale. */
async function chairOrBodyChanged(): Promise<void> {
  updateFitTarget();
  const body = currentBody();
  const chair = currentChair;
  if (chair && !fitting) {
    const forBody = tried.get(body.key);
    const candidates = forBody ? [...forBody.values()].filter((e) => e.chair.key === chair.key) : [];
    const best = candidates.find((e) => e.seat === preferredSeat) ?? candidates.sort((a, b) => b.order - a.order)[0];
    preferredSeat = null;
    if (best && !(shownFit === best && viewer?.hasBody)) {
      best.bodyName = body.name;
      await showFit(best, null);
      return;
    }
  }
  refreshStale();
}

function refreshStale(): void {
  const f = shownFit;
  if (!f) { app.fit.stale = false; return; }
  const body = currentBody();
  const sameBody = f.bodyKey === body.key;
  const sameChair = currentChair?.key === f.chair.key;
  let why: string | null = null;
  if (!sameBody && !sameChair) why = `This fit is for ${f.bodyName} on ${f.chairTitle}; you have chosen another body and chair since.`;
  else if (!sameBody) why = `This fit is for ${f.bodyName} as it was; you have changed the body since.`;
  else if (!sameChair) why = `This fit is for ${f.chairTitle}; the chair shown now is ${currentChair?.title ?? 'another'}.`;
  fitCard.setStale(why);
  viewer?.setBodyStale(why !== null);
  app.fit.stale = why !== null;
  const forBody = tried.get(f.bodyKey);
  const entries = forBody ? [...forBody.values()] : [];
  comparison.show(f.bodyName, entries, f.chairKey);
  app.fit.compared = entries.length;
}

/** A row of the comparison list: that chair again (its fit for the body shows once it is read). */
function pickTried(key: string): void {
  const entry = shownFit ? tried.get(shownFit.bodyKey)?.get(key) : undefined;
  if (!entry) return;
  preferredSeat = entry.seat;
  if (currentChair?.key === entry.chair.key) { void chairOrBodyChanged(); return; }
  const c = entry.chair;
  void analyse(c.bytes.slice(), c.fileName, copyExternals(c.externals), c.title, c.catalogueId);
}

// ---------------------------------------------------------------------------------------------------
// Long jobs beside Try it: the saved bodies on this chair, the catalogue ranked, a design suggested.
// One at a time (each is many fits, or one long search, in the same worker); Cancel restarts the worker,
// and whatever else it was doing (a body, a chair, a designer refit) is sent again by its owner.
// ---------------------------------------------------------------------------------------------------

function updateTools(): void {
  const blocked = (mine: JobKind): string | null => (job && job.kind !== mine ? JOB_WAIT[job.kind] : fitting ? 'Wait for the fit to finish.' : null);
  family.setTarget(currentChair?.title ?? null, store.bodies.length, blocked('family') ?? (app.busy ? 'Reading the chair…' : null));
  ranking.setTarget(currentBody().name, catalogueEntries.length, blocked('ranking') ?? (importing ? 'Reading your avatar…' : null));
  // The design search takes bodies from numbers: the saved body's, also while an avatar file is in use.
  designer.setSuggestTarget(store.selected.name, store.bodies.length, blocked('suggest'));
}

function startJob(kind: JobKind): AbortController {
  const controller = new AbortController();
  job = { kind, controller };
  updateFitTarget();
  return controller;
}

function endJob(controller: AbortController): void {
  if (job?.controller === controller) job = null;
  updateFitTarget();
}

function cancelJob(kind: JobKind): void {
  if (job?.kind === kind) job.controller.abort();  // the request's signal cancels it: the worker restarts
}

/** A list of names: "Me", "Me and Partner", "Me, Partner and Kid". */
function names(list: readonly string[]): string {
  return list.length <= 1 ? (list[0] ?? '') : `${list.slice(0, -1).join(', ')} and ${list[list.length - 1]}`;
}

const bodyKeyOf = (b: BodyProfile): string => `numbers:${JSON.stringify(bodyParamsOf(b))}`;

const family = new BodyComparison(byId('family'), {
  onCompare: () => { void compareBodies(); },
  onCancel: () => cancelJob('family'),
  onShow: (id) => bodyPanel.selectBody(id),
});

/** Seats every saved body on the chair shown, one after the other; a table of what each fit found. */
async function compareBodies(): Promise<void> {
  const chair = currentChair;
  if (!chair || job || fitting) return;
  const bodies = store.bodies.map((b) => ({ id: b.id, name: b.name, key: bodyKeyOf(b), params: bodyParamsOf(b) }));
  const controller = startJob('family');
  const seat = Math.min(fitBar.seat, Math.max(0, chair.report.seats.length - 1));
  const t0 = performance.now();
  app.family = { state: 'running', chair: chair.title, rows: [], seconds: null };
  family.setProgress(0, bodies.length, bodies[0]?.name ?? '');
  try {
    await bodyDataSent;
    const { outcomes, cancelled } = await runBatch(bodies, async (b) => {
      const result = await client.fitChair({ bytes: chair.bytes.slice(), fileName: chair.fileName, externals: copyExternals(chair.externals) },
        { params: b.params }, { seat, signal: controller.signal });
      rememberFit(chair, b.key, b.name, result, seat);
      return result;
    }, { signal: controller.signal, onStart: (i, n, b) => family.setProgress(i, n, b.name) });
    const rows: BodyRow[] = outcomes.map((o) => o.ok
      ? { bodyId: o.item.id, name: o.item.name, report: o.value.report, error: null }
      : { bodyId: o.item.id, name: o.item.name, report: null, error: problemText(o.error, chair) });
    family.show(chair.title, rows, cancelled, store.selected.id);
    app.family = {
      state: cancelled ? 'cancelled' : 'done', chair: chair.title, seconds: (performance.now() - t0) / 1000,
      rows: rows.map((r) => {
        const f = r.report ? fitFacts(r.report) : null;
        const s = r.report ? scoresOf(r.report) : null;
        return { name: r.name, feetOnFloor: f ? f.feet !== 'off' : null, backSupported: f ? f.backSupported : null, knees: f ? f.knees : null,
          score: s ? s.total : null, issue: r.report ? mainIssue(r.report) : null, error: r.error };
      }),
    };
  } catch (err) {
    family.showMessage(`The bodies could not be compared: ${readableMessage(err, '')}`);
    app.family.state = 'failed';
  } finally {
    endJob(controller);
    void chairOrBodyChanged();  // the selected body's fit on this chair is among them: show it
  }
}

function problemText(err: unknown, chair: { fileName: string; title: string }): string {
  const p = fitProblem(err, chair.fileName, chair.title, null);
  return `${p.title}. ${p.detail}`;
}

const ranking = new CatalogueRanking(byId('ranking'), {
  onRank: () => { void rankCatalogue(); },
  onCancel: () => cancelJob('ranking'),
  onPick: (id) => pickRanked(id),
});

/** Seats the current body on every catalogue chair (seat 1 of each), one after the other; the best first. */
async function rankCatalogue(): Promise<void> {
  const entries = catalogueEntries.slice();
  if (entries.length === 0 || job || fitting) return;
  const body = currentBody();
  const controller = startJob('ranking');
  const t0 = performance.now();
  app.ranking = { state: 'running', body: body.name, rows: [], by: null, seconds: null };
  ranking.setProgress(0, entries.length, entries[0].name);
  try {
    const input = body.input();
    if ('params' in input) await bodyDataSent;
    const { outcomes, cancelled } = await runBatch(entries, async (entry) => {
      const fileName = catalogueFileName(entry);
      const bytes = await catalogueBytes(entry);
      const result = await client.fitChair({ bytes: bytes.slice(), fileName }, body.input(), { seat: 0, signal: controller.signal });
      const source: ChairSource = { key: `catalogue:${entry.id}`, title: entry.name, fileName, bytes, externals: {}, catalogueId: entry.id, report: result.report.chair };
      rememberFit(source, body.key, body.name, result, 0);
      return result;
    }, { signal: controller.signal, onStart: (i, n, e) => ranking.setProgress(i, n, e.name) });
    const rows: RankedChair[] = outcomes.map((o) => o.ok
      ? { id: o.item.id, name: o.item.name, report: o.value.report, error: null }
      : { id: o.item.id, name: o.item.name, report: null, error: problemText(o.error, { fileName: catalogueFileName(o.item), title: o.item.name }) });
    ranking.show(body.name, rows, cancelled, entries.length, currentChair?.catalogueId ?? null);
    const { ranked, by } = rankFits(rows.filter((r) => r.report !== null) as (RankedChair & { report: FitResultReport })[]);
    app.ranking = {
      state: cancelled ? 'cancelled' : 'done', body: body.name, by, seconds: (performance.now() - t0) / 1000,
      rows: [...ranked, ...rows.filter((r) => r.report === null)].map((r) => ({ id: r.id, name: r.name, score: r.report ? scoresOf(r.report)?.total ?? null : null, error: r.error })),
    };
  } catch (err) {
    ranking.showMessage(`The catalogue could not be ranked: ${readableMessage(err, '')}`);
    app.ranking.state = 'failed';
  } finally {
    endJob(controller);
    refreshStale();
  }
}

/** A row of the ranking: that chair, with the body's fit on it (from memory once the chair is read). */
function pickRanked(id: string): void {
  const entry = catalogueEntries.find((e) => e.id === id);
  if (!entry) return;
  preferredSeat = 0;
  ranking.setCurrent(id);
  if (currentChair?.key === `catalogue:${id}`) { void chairOrBodyChanged(); return; }
  void pickCatalogueChair(entry);
}

// ---------------------------------------------------------------------------------------------------
// Designer mode: the generator's parameters as sliders; each pause remakes the chair and refits.
// ---------------------------------------------------------------------------------------------------

const designer = new DesignerPanel(byId('designer'), {
  onKind: (kind) => { void startDesign(kind, true); },
  onChange: (design, immediate) => designChanged(design, immediate),
  onSuggest: (forAll) => { void suggestDesign(forAll); },
  onCancelSuggest: () => cancelJob('suggest'),
});

const tabs = new Tabs(byId('picker-tabs'), (id) => { void designerToggled(id === 'tab-designer'); });
void tabs;

/** The catalogue chairs' kinds, each once ([kind, name]). */
function designKinds(): [string, string][] {
  const seen = new Map<string, string>();
  for (const e of catalogueEntries) if (e.kind && !seen.has(e.kind)) seen.set(e.kind, e.name);
  return [...seen];
}

async function designerToggled(on: boolean): Promise<void> {
  app.designer.active = on;
  document.querySelector('.chair-picker')?.classList.toggle('designing', on);
  if (!on) return;
  const chairKind = catalogueEntries.find((e) => e.id === currentChair?.catalogueId)?.kind ?? null;
  const showingDesign = currentChair?.key.startsWith('design:') ?? false;
  if (designer.design && (showingDesign || !chairKind)) return;  // go on with the design shown
  await startDesign(chairKind ?? 'office', false);
}

/** Loads a kind's design into the sliders (the catalogue's, else the generator's default); `show` picks its demo chair. */
async function startDesign(kind: string, show: boolean): Promise<void> {
  designer.setKinds(designKinds(), kind);
  const entry = catalogueEntries.find((e) => e.kind === kind);
  let design = entry?.design && typeof entry.design.kind === 'string' ? entry.design as ChairDesign : null;
  designDebounce.cancel();
  latestDesign = null;
  designer.clearError();
  try {
    design ??= await client.defaultChairDesign(kind);
  } catch (err) {
    designer.showError(`The ${kind} design did not load`, readableMessage(err, ''));
    return;
  }
  designer.setDesign(design);
  designer.clearSuggestion();
  app.designer = { ...app.designer, kind, design, state: 'idle', error: null, suggestion: null };
  designer.setStatus(`Move a slider to make this ${entry?.name.toLowerCase() ?? kind} again and seat ${currentBody().name} on it.`);
  if (show && entry && currentChair?.key !== `catalogue:${entry.id}`) await pickCatalogueChair(entry);
}

const designDebounce = new Debounce<{ design: ChairDesign; chairSequence: number }>(DESIGN_DEBOUNCE_MS, (d) => { void refitDesign(d.design, d.chairSequence); });
/** the design asked for last: only its run may change what is shown */
let latestDesign: ChairDesign | null = null;

function designChanged(design: ChairDesign, immediate: boolean): void {
  app.designer.design = design;
  app.designer.state = 'waiting';
  latestDesign = design;
  if (immediate) { designDebounce.cancel(); void refitDesign(design); } else designDebounce.push({ design, chairSequence: sequence });
}

interface DesignRun { made: GeneratedChair; fit: FitResult; bodyKey: string; bodyName: string; started: number }

// At most one design is made and fitted at a time; a newer one waits and replaces any waiting before it.
const designRuns = new LatestOnly<ChairDesign, DesignRun>(async (design) => {
  const started = performance.now();
  const body = currentBody();
  const made = await client.generateChair(design);
  const glb = made.glb.slice();  // the fit transfers its copy
  const input = body.input();
  if ('params' in input) await bodyDataSent;
  const fit = await client.fitChair({ bytes: made.glb, fileName: `${design.kind}-design.glb` }, input, { seat: 0 });
  return { made: { ...made, glb }, fit, bodyKey: body.key, bodyName: body.name, started };
});

/** `chairSequence`: the chair's sequence number when the design was asked for (a chair picked since wins). */
async function refitDesign(design: ChairDesign, chairSequence = sequence): Promise<void> {
  latestDesign = design;
  app.designer.state = 'running';
  designer.setStatus(job ? `${JOB_WAIT[job.kind].replace(/\.$/, '')}: then the chair is made and fitted…` : `Making the chair and seating ${currentBody().name} on it…`, true);
  try {
    const outcome = await designRuns.run(design);
    // A newer design waits (or is still being moved): this one is dropped, not drawn.
    if (outcome.status === 'superseded' || design !== latestDesign || designDebounce.pending) return;
    if (sequence !== chairSequence) {
      // Another chair was chosen while this design was being made: that choice stands.
      designer.setStatus('Not shown: another chair was chosen meanwhile. Move a slider to show your design again.');
      app.designer.state = 'idle';
      return;
    }
    await showDesign(design, outcome.result);
  } catch (err) {
    if (design !== latestDesign) return;
    if (isCancelled(err)) { void refitDesign(design, chairSequence); return; }  // the worker was restarted for something else
    const generator = err instanceof Error && /^chairfit generator: /.test(err.message);
    const title = generator ? 'This design cannot be made' : 'The designed chair could not be fitted';
    const detail = generator ? `${designProblem((err as Error).message)} Move the slider back a little; the chair shown is the last one made.` : problemText(err, { fileName: `${design.kind}-design.glb`, title: 'this design' });
    designer.showError(title, detail);
    designer.setStatus('');
    app.designer.state = 'failed';
    app.designer.error = `${title}: ${detail}`;
    app.lastError = app.designer.error;
  }
}

async function showDesign(design: ChairDesign, run: DesignRun): Promise<void> {
  const { made, fit } = run;
  const kindName = catalogueEntries.find((e) => e.kind === design.kind)?.name ?? design.kind;
  const title = `Your design (${kindName.toLowerCase()})`;
  const chair: ChairSource = {
    key: designKey(made.design), title, fileName: `${design.kind}-design.glb`, bytes: made.glb, externals: {}, catalogueId: null, report: fit.report.chair,
  };
  ++sequence;  // a chair still being read from the catalogue must not replace the design
  viewer?.showChair(fit.chairMesh, fit.report.chair, title, { keepView: true });
  panel.clearError();
  panel.showReport(fit.report.chair, title);
  catalogue.setSelected(null);
  ranking.setCurrent(null);
  app.report = fit.report.chair;
  app.chair = title;
  app.error = null;
  currentChair = chair;
  const entry = rememberFit(chair, run.bodyKey, run.bodyName, fit, 0);
  await showFit(entry, null, true);
  designer.clearError();
  const ms = performance.now() - run.started;
  const measured = fit.report.chair.seats[0]?.designParameters.seatHeight_m ?? null;
  designer.setStatus(`Made and fitted in ${(ms / 1000).toFixed(1)} s: ${run.bodyName} on a seat measured ${measured !== null ? `${(measured * 100).toFixed(1)} cm` : '–'} high.`);
  app.designer = { ...app.designer, state: 'done', refits: app.designer.refits + 1, lastRefit_ms: ms, measuredSeatHeight_m: measured, error: null };
  updateFitTarget();
}

/** "Suggest": the design search for the selected body, or every saved body (at most 8). */
async function suggestDesign(forAll: boolean): Promise<void> {
  const design = designer.design;
  if (!design || job || fitting) return;
  const bodies = (forAll ? store.bodies.slice(0, SUGGEST_MAX_BODIES) : [store.selected]).map((b) => ({ name: b.name, params: bodyParamsOf(b) }));
  const who = forAll && bodies.length > 1 ? `your ${bodies.length} bodies (${names(bodies.map((b) => b.name))})` : bodies[0].name;
  const controller = startJob('suggest');
  app.designer.suggestion = { state: 'running', bodies: bodies.map((b) => b.name), changed: [], before: null, after: null, seconds: null, error: null };
  designer.setSuggesting(`Trying up to ${SUGGEST_EVALUATIONS} designs for ${who}, each made and fitted…`);
  const t0 = performance.now();
  try {
    await bodyDataSent;
    const s = await client.suggestDesign(design, bodies.map((b) => b.params), { maxEvaluations: SUGGEST_EVALUATIONS, signal: controller.signal });
    const seconds = (performance.now() - t0) / 1000;
    const summary = summariseSuggestion(s);
    designer.showSuggestion(summary, who, seconds, () => applyDesign(s.best.design));
    app.designer.suggestion = { state: 'done', bodies: bodies.map((b) => b.name), changed: s.changed, before: summary.before, after: summary.after, seconds, error: null };
  } catch (err) {
    const cancelled = isCancelled(err) || controller.signal.aborted;
    const text = cancelled ? 'Suggestion cancelled: the sliders are as they were.' : `The search did not work: ${readableMessage(err, '')}`;
    designer.suggestStopped(text);
    if (app.designer.suggestion) Object.assign(app.designer.suggestion, { state: cancelled ? 'cancelled' : 'failed', error: cancelled ? null : text });
  } finally {
    endJob(controller);
  }
}

/** Puts a suggested design on the sliders and makes and fits it straight away. */
function applyDesign(design: ChairDesign): void {
  designer.setDesign(design);
  app.designer.applied++;
  designChanged(design, true);
}

// ---------------------------------------------------------------------------------------------------

async function start(): Promise<void> {
  bodyPanel.announce();  // the saved body: built once the worker has the body data
  try {
    const entries = await loadCatalogue();
    catalogueEntries = entries;
    catalogue.setEntries(entries);
    designer.setKinds(designKinds(), 'office');
    updateFitTarget();
    const first = entries.find((e) => e.id === 'office') ?? entries[0];
    if (first) await pickCatalogueChair(first);
    else fail('No demo chairs', 'The demo catalogue is empty.');
  } catch (err) {
    fail('Demo chairs unavailable', readableMessage(err, ''));
  } finally {
    app.ready = true;
  }
}

void start();
