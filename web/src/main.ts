// chairfit web app. "Your body": a body built in the worker from the saved numbers (live, debounced) or
// read from the user's own avatar file, shown in a small preview with its measurements. "The chair": the
// first demo chair straight away, another from the catalogue or a file of the user's own, its measured
// design parameters listed. The fit of the two comes later; it will use the same worker (CoreClient).
import './styles.css';
import './registerServiceWorker';  // offline use (dist/sw.js)
import calibration from '../../data/body-calibration.json';
import type { AvatarReport, ChairReport } from '../../wasm/js/chairfit.js';
import { AnthropometryTable } from './AnthropometryTable';
import { AvatarDrop } from './AvatarDrop';
import { BodyPanel } from './BodyPanel';
import { BodyPreview } from './BodyPreview';
import { BodyStore } from './BodyStore';
import { CatalogueList, loadCatalogue, type CatalogueEntry } from './CatalogueList';
import { ChairDrop, type ChairFile } from './ChairDrop';
import { ChairViewer } from './ChairViewer';
import { BODY_DEBOUNCE_MS, BODY_PACK_URL, CLEAR_COLOUR } from './constants';
import { CoreClient, isCancelled, type BodyResult } from './CoreClient';
import { Debounce } from './Debounce';
import { LatestOnly } from './LatestOnly';
import { MEASUREMENTS, bodyParamsOf, sameBody, type BodyProfile, type BodyValues } from './bodyProfile';
import { avatarProblem, readableMessage, sentence } from './messages';
import type { ModelFile } from './modelFiles';
import { ParameterPanel } from './ParameterPanel';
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
}

declare global {
  interface Window { __app: AppState }
}

const app: AppState = {
  ready: false, busy: false, report: null, chair: null, error: null, lastError: null, clearColour: CLEAR_COLOUR, gpu: '',
  body: null, bodyBusy: false, bodyUpdates: 0, bodyError: null,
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

function fail(title: string, message: string): void {
  const detail = app.report ? `${message} The chair shown before is still displayed.` : message;
  panel.showError(title, detail);
  app.error = message;
  app.lastError = message;
}

async function analyse(bytes: Uint8Array, fileName: string, externals: Record<string, Uint8Array>,
  title: string, catalogueId: string | null): Promise<void> {
  const mine = ++sequence;
  app.busy = true;
  catalogue.setBusy(true);
  panel.setStatus(`Analysing ${title}…`);
  try {
    const result = await client.analyseChair(bytes, fileName, externals, (p) => {
      if (mine === sequence) panel.setStatus(p.message);
    });
    if (mine !== sequence) return;
    viewer?.showChair(result.mesh, result.report);
    panel.clearError();
    panel.showReport(result.report, title, result.elapsed_ms);
    catalogue.setSelected(catalogueId);
    app.report = result.report;
    app.chair = title;
    app.error = null;
  } catch (err) {
    if (mine !== sequence) return;
    if (isCancelled(err)) return;
    fail(`Could not open ${fileName}`, readableMessage(err, fileName));
  } finally {
    if (mine === sequence) {
      app.busy = false;
      catalogue.setBusy(false);
      panel.setStatus('');
    }
  }
}

async function pickCatalogueChair(entry: CatalogueEntry): Promise<void> {
  const fileName = entry.file.split('/').pop() || `${entry.id}.glb`;
  let bytes: Uint8Array;
  try {
    const res = await fetch(entry.file);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    bytes = new Uint8Array(await res.arrayBuffer());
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
let usingFile: { fileName: string; report: AvatarReport } | null = null;
let lastResult: { result: BodyResult; name: string; given: Set<string> } | null = null;

const bodyPanel = new BodyPanel(byId('body'), store, {
  onValues: (values, profile, immediate) => requestBody(values, profile, immediate),
  onInvalid: () => { debounce.cancel(); updateBusy(); },
  onUnits: () => { if (lastResult) anthropometry.show(lastResult.result.report, store.units, lastResult.given); updateCaption(); },
  onUseNumbers: () => {
    usingFile = null;
    bodyPanel.showAvatarInUse(null);
    avatarDrop.setStatus('');
    shown = null;  // the numbers' body is built again, even when it is the one shown before the file
    requestBody(store.selected, store.selected, true);
  },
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

function requestBody(values: BodyValues, profile: BodyProfile, immediate: boolean): void {
  if (usingFile) {
    // Editing the numbers means: use them again.
    usingFile = null;
    bodyPanel.showAvatarInUse(null);
    avatarDrop.setStatus('');
  }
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
  importing = true;
  updateBusy();
  avatarDrop.clearError();
  avatarDrop.setStatus(`Reading ${file.fileName}…`);
  try {
    const result = await client.importAvatar(file.bytes, file.fileName, file.externals, stature_m, {
      onProgress: (p) => { if (mine === importSequence) avatarDrop.setStatus(p.message); },
    });
    if (mine !== importSequence) return;
    await showBody(result, file.fileName, new Set());
    usingFile = { fileName: file.fileName, report: result.report };
    shown = { kind: 'file', fileName: file.fileName };
    debounce.cancel();
    builds.clear();
    const kind = result.report.source === 'rigged' ? 'rigged avatar' : 'scan';
    bodyPanel.showAvatarInUse(`Using your ${kind} ${file.fileName} for this visit; your saved bodies are kept.`);
    bodyPanel.setNote('');
    done = `Read ${file.fileName}: a ${kind}, ${formatLength(Number(result.report.anthropometry.stature_m), store.units)} tall. It is shown above.`;
    bodyPanel.revealPreview();
  } catch (err) {
    if (mine !== importSequence || isCancelled(err)) return;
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
    }
  }
}

new ChairDrop(byId('drop'),
  (file: ChairFile) => { void analyse(file.bytes, file.fileName, file.externals, file.fileName, null); },
  (fileName, message) => fail(`Could not open ${fileName}`, message.endsWith('.') ? message : `${message}.`),
  (target) => avatarDrop.contains(target));

// ---------------------------------------------------------------------------------------------------

async function start(): Promise<void> {
  bodyPanel.announce();  // the saved body: built once the worker has the body data
  try {
    const entries = await loadCatalogue();
    catalogue.setEntries(entries);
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
