// "Your body": a body built in the worker from the saved numbers (live, debounced) or read from the user's own
// avatar file, shown in a small preview (BodyPreview) with its measurements (AnthropometryTable). Owns the
// saved bodies (BodyStore), the body data sent to the worker once for the page, and which body a fit seats.
import calibration from '../../../data/body-calibration.json';
import type { AvatarReport } from '../../../wasm/js/chairfit.js';
import type { AppState } from '../AppState';
import { AnthropometryTable } from '../AnthropometryTable';
import { AvatarDrop } from '../AvatarDrop';
import { BodyPanel } from '../BodyPanel';
import { BodyPreview } from '../BodyPreview';
import { BodyStore } from '../BodyStore';
import { MEASUREMENTS, bodyKeyOf, bodyParamsOf, sameBody, type BodyProfile, type BodyValues } from '../bodyProfile';
import { BODY_DEBOUNCE_MS, BODY_PACK_URL } from '../constants';
import { CoreError, isCancelled, resendWhenCancelled, type BodyData, type BodyResult, type CoreClient } from '../CoreClient';
import { Debounce } from '../Debounce';
import { Latest, LatestOnly, type Ticket } from '../LatestOnly';
import { avatarProblem, readableMessage, sentence } from '../messages';
import { copyExternals, copyModelFile, type ModelFile } from '../modelFiles';
import type { FitBodyInput } from '../protocol';
import { Signal } from '../Signal';
import { formatLength, formatMass, localUnits } from '../units';

/** The body a fit would seat: its identity, its name, and a fresh copy of it for each request. */
export interface FitBody {
  /** "numbers:<params>" or "file:<name>:<bytes>:<stature>" */
  key: string;
  name: string;
  /** the avatar file's name when the body is the user's own file, else null */
  fileName: string | null;
  input: () => FitBodyInput;
}

interface BuildRequest { values: BodyValues; profile: BodyProfile; ticket: Ticket }
interface AvatarFile extends ModelFile { stature_m: number }

/** The app's body data: the MakeHuman pack beside the page, the ANSUR II calibration bundled. */
async function fetchBodyData(): Promise<BodyData> {
  let res: Response;
  try {
    res = await fetch(BODY_PACK_URL);
  } catch (err) {
    throw new CoreError('body-data', err instanceof Error ? err.message : String(err));
  }
  if (!res.ok) throw new CoreError('body-data', `HTTP ${res.status}`);
  return { pack: new Uint8Array(await res.arrayBuffer()), calibration };
}

export class BodyController {
  /** dispatched when the body a fit would seat changed (numbers edited, another body, a file) */
  readonly changed = new Signal();
  /** dispatched when reading an avatar file starts or ends */
  readonly activity = new Signal();
  readonly store = new BodyStore(undefined, localUnits());
  private readonly panel: BodyPanel;
  private readonly anthropometry: AnthropometryTable;
  private readonly preview: BodyPreview | null = null;
  private readonly avatarDrop: AvatarDrop;
  /** what the preview shows: the body from the numbers (with the values it was built from) or a file */
  private shown: { kind: 'numbers'; values: BodyValues } | { kind: 'file'; fileName: string } | null = null;
  /** the body from a file replaces the numbers' body until the numbers are edited again */
  private usingFile: { fileName: string; report: AvatarReport; file: AvatarFile } | null = null;
  private lastResult: { result: BodyResult; name: string; given: Set<string> } | null = null;
  /** the numbers asked for: only the latest one's failure is said */
  private readonly requests = new Latest();
  private readonly builds: LatestOnly<BuildRequest, BodyResult>;
  private readonly debounce = new Debounce<BuildRequest>(BODY_DEBOUNCE_MS, (r) => { void this.build(r); });
  private readonly imports: LatestOnly<AvatarFile, BodyResult>;
  private importing = false;

  /**
   * `firstChair` settles once the page's first chair is shown: the body data (a 2.7 MB pack the worker reads
   * for about a second) is fetched at once but sent to the worker only then, so that the first view waits
   * for the chair's analysis alone.
   */
  constructor(host: HTMLElement, private readonly client: CoreClient, private readonly app: AppState,
    private readonly firstChair: Promise<unknown> = Promise.resolve()) {
    this.panel = new BodyPanel(host, this.store, {
      onValues: (values, profile, immediate) => this.request(values, profile, immediate),
      onInvalid: () => { this.debounce.cancel(); this.updateBusy(); },
      onUnits: () => { if (this.lastResult) this.anthropometry.show(this.lastResult.result.report, this.store.units, this.lastResult.given); this.updateCaption(); },
      onUseNumbers: () => this.useNumbers(),
    });
    this.anthropometry = new AnthropometryTable(this.panel.anthropometryHost);
    try {
      this.preview = new BodyPreview(this.panel.previewHost);
    } catch {
      this.panel.previewHost.textContent = 'The preview needs WebGL. The measurements below still work.';
      this.panel.previewHost.classList.add('no-webgl');
    }
    this.avatarDrop = new AvatarDrop(this.panel.avatarHost, (file, stature) => { void this.importAvatar(file, stature); },
      (fileName, message) => this.avatarFailed(`Could not use ${fileName}`, sentence(message)),
      () => this.store.units);
    this.builds = new LatestOnly(async ({ values, ticket }: BuildRequest) => {
      await this.bodyData();
      return resendWhenCancelled(() => this.client.buildBody(bodyParamsOf(values)), () => ticket() && !this.usingFile);
    });
    this.imports = new LatestOnly((file: AvatarFile, ticket: Ticket) => resendWhenCancelled(() => {
      const copy = copyModelFile(file);
      return this.client.importAvatar(copy.bytes, copy.fileName, copy.externals, file.stature_m, {
        onProgress: (p) => { if (ticket()) this.avatarDrop.setStatus(p.message); },
      });
    }, ticket), { dropStale: true });
    // The body data (the MakeHuman pack and the ANSUR calibration) goes to the worker once; builds wait for it.
    this.bodyData().catch((err: unknown) => {
      this.failed(err instanceof CoreError && err.code === 'body-data'
        ? `The body model's data (${BODY_PACK_URL}) did not load (${err.message}). Run "npm run setup" to make it.`
        : `The body model did not load: ${readableMessage(err, '')}`);
    });
  }

  /** Builds the saved body once the worker has the body data. */
  start(): void {
    this.panel.announce();
  }

  /** Resolves once the worker has the body data (a body from numbers needs it). */
  bodyData(): Promise<void> {
    return this.client.ensureBodyData(async () => {
      const data = await this.fetchedBodyData();
      await this.firstChair.catch(() => undefined);
      return data;
    });
  }

  /** The body data, fetched once for the page (the pool's workers get it from here); a failed fetch is tried again. */
  readonly fetchedBodyData = (): Promise<BodyData> => {
    this.bodyDataFetch ??= fetchBodyData();
    this.bodyDataFetch.catch(() => { this.bodyDataFetch = null; });
    return this.bodyDataFetch;
  };
  private bodyDataFetch: Promise<BodyData> | null = null;

  /** The body a fit would seat now: the avatar file in use, or the selected body's numbers. */
  current(): FitBody {
    if (this.usingFile) {
      const f = this.usingFile.file;
      return {
        key: `file:${f.fileName}:${f.bytes.byteLength}:${f.stature_m}`, name: f.fileName, fileName: f.fileName,
        input: () => ({ bytes: f.bytes.slice(), fileName: f.fileName, externals: copyExternals(f.externals), stature_m: f.stature_m }),
      };
    }
    const params = bodyParamsOf(this.store.selected);
    return { key: bodyKeyOf(params), name: this.store.selected.name, fileName: null, input: () => ({ params }) };
  }

  /** True while an avatar file is being read. */
  get readingFile(): boolean {
    return this.importing;
  }

  /** Selects a saved body (as if picked in the list). */
  select(id: string): void {
    this.panel.selectBody(id);
  }

  /**
   * Makes `values` the body in use (a body from a shared link): the saved body with the same numbers when
   * there is one, otherwise a new saved body named `name` (or "name 2", ...). Returns its name.
   */
  adopt(values: BodyValues, name: string): string {
    if (this.usingFile) this.useNumbers();
    const same = this.store.bodies.find((b) => sameBody(b, values));
    if (same) {
      if (same.id !== this.store.selected.id) this.panel.selectBody(same.id);
      return same.name;
    }
    const names = new Set(this.store.bodies.map((b) => b.name));
    let free = name;
    for (let n = 2; names.has(free); n++) free = `${name} ${n}`;
    const added = this.store.add(free);
    this.store.update(added.id, values);
    this.panel.selectBody(added.id);
    return added.name;
  }

  /** True when `target` is in the avatar's drop zone (a drop there is not a chair). */
  ownsDrop(target: EventTarget | null): boolean {
    return this.avatarDrop.contains(target);
  }

  /** Goes back from the avatar file to the body from the numbers. */
  useNumbers(): void {
    this.usingFile = null;
    this.panel.showAvatarInUse(null);
    this.avatarDrop.setStatus('');
    this.shown = null;  // the numbers' body is built again, even when it is the one shown before the file
    this.request(this.store.selected, this.store.selected, true);
  }

  private request(values: BodyValues, profile: BodyProfile, immediate: boolean): void {
    if (this.usingFile) {
      // Editing the numbers means: use them again.
      this.usingFile = null;
      this.panel.showAvatarInUse(null);
      this.avatarDrop.setStatus('');
    }
    this.changed.dispatch();
    const req = { values: { ...values, measurements: { ...values.measurements } }, profile: { ...profile }, ticket: this.requests.take() };
    if (this.shown?.kind === 'numbers' && sameBody(this.shown.values, values) && !this.builds.busy) {
      // Nothing to build (a rename, or typing back the same number): the names may have changed.
      this.debounce.cancel();
      if (this.lastResult) this.lastResult.name = profile.name;
      this.updateCaption();
      this.updateBusy();
      return;
    }
    if (immediate) { this.debounce.cancel(); void this.build(req); }
    else this.debounce.push(req);
    this.updateBusy();
  }

  private async build(req: BuildRequest): Promise<void> {
    this.updateBusy(true);
    try {
      const outcome = await this.builds.run(req);
      if (outcome.status === 'superseded' || this.usingFile) return;
      const given = new Set(MEASUREMENTS.filter((m) => req.values.measurements[m.key] !== undefined).map((m) => m.reportKey));
      await this.showBody(outcome.result, req.profile.name, given);
      this.shown = { kind: 'numbers', values: req.values };
      this.panel.setNote('');
    } catch (err) {
      // A cancel restarted the worker: the build was sent again unless a newer body or a file took its place.
      if (!req.ticket() || isCancelled(err)) return;
      this.failed(`This body could not be made: ${readableMessage(err, '')}${this.lastResult ? ' The preview shows the last body made.' : ''}`);
    } finally {
      this.updateBusy();
    }
  }

  private failed(message: string): void {
    this.panel.setNote(message, true);
    this.app.bodyError = message;
    this.app.lastError = message;
    this.updateBusy();
  }

  private async showBody(result: BodyResult, name: string, given: Set<string>): Promise<void> {
    const a = result.report.anthropometry;
    if (this.preview) await this.preview.show(result.glb, `${name}: ${formatLength(Number(a.stature_m), this.store.units)}, ${formatMass(Number(a.mass_kg), this.store.units)}.`);
    this.lastResult = { result, name, given };
    this.anthropometry.show(result.report, this.store.units, given);
    this.app.body = { name, source: result.report.source, stature_m: Number(a.stature_m), mass_kg: Number(a.mass_kg) };
    this.app.bodyUpdates++;
    this.app.bodyError = null;
    this.updateCaption();
  }

  private updateCaption(): void {
    if (!this.lastResult) { this.panel.setCaption(''); return; }
    const a = this.lastResult.result.report.anthropometry;
    this.panel.setCaption(`${this.lastResult.name} · ${formatLength(Number(a.stature_m), this.store.units)} · ${formatMass(Number(a.mass_kg), this.store.units)}`);
  }

  private updateBusy(force = false): void {
    const busy = force || this.builds.busy || this.debounce.pending || this.importing;
    this.app.bodyBusy = busy;
    this.panel.setBusy(busy);
  }

  // ---- the user's own avatar file ----

  private avatarFailed(title: string, detail: string): void {
    const kept = this.lastResult ? ' The body shown before is still used.' : '';
    this.avatarDrop.showError(title, `${detail}${kept}`);
    this.app.bodyError = `${title}: ${detail}`;
    this.app.lastError = this.app.bodyError;
  }

  private setImporting(on: boolean): void {
    this.importing = on;
    this.updateBusy();
    this.activity.dispatch();
  }

  private async importAvatar(file: ModelFile, stature_m: number): Promise<void> {
    const kept: AvatarFile = { ...copyModelFile(file), stature_m };
    this.setImporting(true);
    this.avatarDrop.clearError();
    this.avatarDrop.setStatus(`Reading ${file.fileName}…`);
    let outcome;
    try {
      outcome = await this.imports.run(kept);
    } catch (err) {
      const problem = avatarProblem(err, file.fileName);
      if (problem.needsStature) {
        this.avatarDrop.askStature(problem.detail, this.store.selected.stature_m);
        this.app.bodyError = problem.detail;
      } else {
        this.avatarFailed(problem.title, problem.detail);
      }
      this.avatarDrop.setStatus('');
      this.setImporting(false);
      return;
    }
    if (outcome.status === 'superseded') return;  // a newer file is being read
    const result = outcome.result;
    await this.showBody(result, file.fileName, new Set());
    this.usingFile = { fileName: file.fileName, report: result.report, file: kept };
    this.shown = { kind: 'file', fileName: file.fileName };
    this.debounce.cancel();
    this.builds.clear();
    const kind = result.report.source === 'rigged' ? 'rigged avatar' : 'scan';
    this.panel.showAvatarInUse(`Using your ${kind} ${file.fileName} for this visit; your saved bodies are kept.`);
    this.panel.setNote('');
    this.panel.revealPreview();
    this.changed.dispatch();
    this.avatarDrop.setStatus(`Read ${file.fileName}: a ${kind}, ${formatLength(Number(result.report.anthropometry.stature_m), this.store.units)} tall. It is shown above.`);
    this.setImporting(false);
  }
}
