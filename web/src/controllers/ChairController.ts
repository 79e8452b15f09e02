// "The chair": the first demo chair straight away, another from the catalogue or a file of the user's own,
// analysed in the worker, drawn in the 3D view (ChairViewer, with its Reset view button) and its measured
// design parameters listed (ParameterPanel). Owns the chair shown; only the latest chair asked for is shown.
// A model that does not look drawn in metres (the core's suspectScale warning) is asked about (ScalePrompt:
// the suggested scale, as drawn, or the seat height the product page states) and analysed again at the
// size chosen; the fits use the same choice, and nothing is fitted before it is made.
import type { ChairDesign, ChairReport } from '../../../wasm/js/chairfit.js';
import type { AppState } from '../AppState';
import type { Catalogue } from '../Catalogue';
import { CatalogueList, type CatalogueEntry } from '../CatalogueList';
import { ChairDrop } from '../ChairDrop';
import { ChairViewer } from '../ChairViewer';
import { resendWhenCancelled, type AnalysedChair, type CoreClient } from '../CoreClient';
import { LatestOnly, type Ticket } from '../LatestOnly';
import { readableMessage } from '../messages';
import { copyModelFile, type ModelFile } from '../modelFiles';
import { BodyStore } from '../BodyStore';
import { ParameterPanel } from '../ParameterPanel';
import { scaleQuestion, type ScaleChoice } from '../ScaleChoice';
import { ScalePrompt } from '../ScalePrompt';
import '../ScalePrompt.css';
import { localUnits } from '../units';
import { Measures } from '../words/Measures';
import { wordsFor } from '../words/Words';
import '../words/en';
import type { ChairMeshData } from '../protocol';
import { Signal } from '../Signal';

/** The chair shown, with its file kept for the fits (the worker gets copies: buffers are transferred). */
export interface ChairSource extends ModelFile {
  /** "catalogue:<id>", "file:<name>:<bytes>" or "design:..." */
  key: string;
  title: string;
  catalogueId: string | null;
  report: ChairReport;
  /** the size chosen for a model not drawn in metres (null: as drawn, the model looked right) */
  scale: ScaleChoice | null;
  /** the design a designed chair was made from (a link can carry it) */
  design?: ChairDesign;
}

export interface ChairHosts {
  panel: HTMLElement;
  viewer: HTMLElement;
  legend: HTMLElement;
  resetView: HTMLElement;
  catalogue: HTMLElement;
  drop: HTMLElement;
}

interface Analysis { file: ModelFile; title: string; scale: ScaleChoice | null }

export class ChairController {
  /** dispatched when another chair is shown */
  readonly changed = new Signal();
  /** dispatched when reading a chair starts or ends */
  readonly activity = new Signal();
  /** the 3D view, or null without WebGL */
  readonly viewer: ChairViewer | null = null;
  private readonly panel: ParameterPanel;
  private readonly scalePrompt = new ScalePrompt();
  private readonly list: CatalogueList;
  private shown: ChairSource | null = null;
  private reading = false;
  private readonly analyses: LatestOnly<Analysis, AnalysedChair>;

  /** `isAvatarDrop(target)`: a drop there belongs to the avatar's drop zone, not to the chair's. */
  constructor(hosts: ChairHosts, private readonly client: CoreClient, private readonly app: AppState,
    private readonly catalogue: Catalogue, isAvatarDrop: (target: EventTarget | null) => boolean) {
    this.panel = new ParameterPanel(hosts.panel);
    hosts.panel.before(this.scalePrompt.box);
    try {
      this.viewer = new ChairViewer(hosts.viewer, hosts.legend);
      app.gpu = this.viewer.describeGpu();
    } catch (err) {
      hosts.viewer.textContent = `The 3D view needs WebGL, which this browser did not provide (${String(err)}). The measurements below still work.`;
      hosts.viewer.classList.add('no-webgl');
    }
    hosts.resetView.addEventListener('click', () => this.viewer?.resetView());
    this.list = new CatalogueList(hosts.catalogue, (entry) => { void this.openCatalogue(entry); });
    new ChairDrop(hosts.drop,
      (file) => { void this.open(file, file.fileName, null); },
      (fileName, message) => this.fail(`Could not open ${fileName}`, message.endsWith('.') ? message : `${message}.`),
      isAvatarDrop);
    this.analyses = new LatestOnly((a: Analysis, ticket: Ticket) => resendWhenCancelled(() => {
      const copy = copyModelFile(a.file);
      return this.client.analyseChair(copy.bytes, copy.fileName, copy.externals, {
        scale: a.scale, onProgress: (p) => { if (ticket()) this.panel.setStatus(p.message); },
      });
    }, ticket), { dropStale: true });
  }

  /** The chair shown (with its file), or null before the first. */
  get current(): ChairSource | null {
    return this.shown;
  }

  /** True while a chair is being read. */
  get busy(): boolean {
    return this.reading;
  }

  /** Why nothing can be fitted on the chair shown yet (its size is asked about), or null. */
  get waitingFor(): string | null {
    return this.scalePrompt.shown ? 'Choose the size of the model first (under the chair).' : null;
  }

  /** A check that turns false as soon as another chair is asked for or shown. */
  mark(): Ticket {
    return this.analyses.mark();
  }

  /** Lists the catalogue and shows chair `firstId` (default its office chair, or the first); says why when there is none. */
  async start(firstId: string | null = null): Promise<void> {
    try {
      const entries = await this.catalogue.load();
      this.list.setEntries([...entries]);
      this.activity.dispatch();
      const first = entries.find((e) => e.id === firstId) ?? entries.find((e) => e.id === 'office') ?? entries[0];
      if (first) await this.openCatalogue(first);
      else this.fail('No demo chairs', 'The demo catalogue is empty.');
    } catch (err) {
      this.fail('Demo chairs unavailable', readableMessage(err, ''));
    }
  }

  /** Fetches a catalogue chair (once) and shows it. */
  async openCatalogue(entry: CatalogueEntry): Promise<void> {
    const fileName = this.catalogue.fileName(entry);
    let bytes: Uint8Array;
    try {
      bytes = await this.catalogue.bytes(entry);
    } catch (err) {
      this.fail(`Could not load ${entry.name}`, `The demo file ${entry.file} did not load (${err instanceof Error ? err.message : String(err)}).`);
      return;
    }
    await this.open({ fileName, bytes, externals: {} }, entry.name, entry.id);
  }

  /** Analyses a chair file and shows it, unless another chair is asked for or shown meanwhile. */
  async open(file: ModelFile, title: string, catalogueId: string | null, scale: ScaleChoice | null = null): Promise<void> {
    const key = catalogueId !== null ? `catalogue:${catalogueId}` : `file:${file.fileName}:${file.bytes.byteLength}`;
    const kept = copyModelFile(file);
    this.scalePrompt.hide();
    this.setReading(true);
    this.panel.setStatus(`Analysing ${title}…`);
    let outcome;
    try {
      outcome = await this.analyses.run({ file: kept, title, scale });
    } catch (err) {
      this.fail(`Could not open ${file.fileName}`, readableMessage(err, file.fileName));
      this.setReading(false);
      return;
    }
    if (outcome.status === 'superseded') {
      if (!this.analyses.busy) this.setReading(false);  // a designed chair was shown instead
      return;
    }
    const { report, mesh, elapsed_ms } = outcome.result;
    this.viewer?.showChair(mesh, report, title);
    this.panel.clearError();
    this.panel.showReport(report, title, elapsed_ms);
    this.list.setSelected(catalogueId);
    this.shown = { ...kept, key: scale ? `${key}:scale:${JSON.stringify(scale)}` : key, title, catalogueId, report, scale };
    this.app.report = report;
    this.app.chair = title;
    this.app.error = null;
    this.askScale(kept, title, catalogueId, report, scale);
    this.setReading(false);
    this.changed.dispatch();
  }

  /** The size question for a model analysed as drawn that does not look drawn in metres. */
  private askScale(file: ModelFile, title: string, catalogueId: string | null, report: ChairReport, scale: ScaleChoice | null): void {
    const question = scale ? null : scaleQuestion(report);
    if (!question) return;
    const units = new BodyStore(undefined, localUnits()).units;  // the app's saved choice, read now
    this.scalePrompt.show(question, wordsFor('en'), new Measures(navigator.language || 'en', units), (choice) => {
      void this.open(file, title, catalogueId, choice);
    });
  }

  /**
   * Shows a chair made and fitted elsewhere (the designer's), keeping a view the user moved; a chair still
   * being read is not shown when it arrives. `mesh` is the chair as the fit saw it.
   */
  showMade(source: ChairSource, mesh: ChairMeshData): void {
    this.analyses.supersede();
    this.scalePrompt.hide();
    this.viewer?.showChair(mesh, source.report, source.title, { keepView: true });
    this.panel.clearError();
    this.panel.showReport(source.report, source.title);
    this.list.setSelected(null);
    this.shown = source;
    this.app.report = source.report;
    this.app.chair = source.title;
    this.app.error = null;
    this.activity.dispatch();
  }

  /** Says why a chair could not be opened; the chair shown before stays. */
  fail(title: string, message: string): void {
    const detail = this.app.report ? `${message} The chair shown before is still displayed.` : message;
    this.panel.showError(title, detail);
    this.app.error = message;
    this.app.lastError = message;
  }

  private setReading(on: boolean): void {
    this.reading = on;
    this.app.busy = on;
    this.list.setBusy(on);
    if (!on) this.panel.setStatus('');
    this.activity.dispatch();
  }
}
