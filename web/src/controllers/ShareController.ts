// Results that travel: the fit shown as a link (shareLink.ts: the body's numbers and the chair in the URL's
// fragment), a picture (snapshot.ts), the printable report (PrintReport, shown alone by the print
// stylesheet), the seated body as GLB and the result as JSON; and a link opened: its body adopted, its chair
// shown (a catalogue chair, or the design made again in designer mode) and the same fit made again.
import type { AppState } from '../AppState';
import { valuesOfBodyKey, type BodyValues } from '../bodyProfile';
import type { Catalogue } from '../Catalogue';
import { scoresOf, describeFit, mainIssue } from '../fitReport';
import { PrintReport } from '../PrintReport';
import { drawPressureMap } from '../pressureMap';
import { ResultActions, type ResultActionState } from '../ResultActions';
import { readShareFragment, shareUrl, type SharedFit } from '../shareLink';
import { drawSnapshot, saveBlob, snapshotFileName, snapshotPng, type SnapshotCaption } from '../snapshot';
import type { TriedFit } from '../TriedFits';
import type { BodyController } from './BodyController';
import type { ChairController } from './ChairController';
import type { DesignerController } from './DesignerController';
import type { FitController } from './FitController';

export interface ShareHosts {
  /** the "Keep or share this fit" section */
  actions: HTMLElement;
  /** the report the print stylesheet shows */
  report: HTMLElement;
  /** where a link that could not be opened is explained */
  notice: HTMLElement;
}

/** The name a body from a link is saved under. */
export const SHARED_BODY_NAME = 'From a link';

export class ShareController {
  private readonly actions: ResultActions;
  private readonly printReport: PrintReport;
  /** the fit the print report holds */
  private reportFor: TriedFit | null = null;

  constructor(private readonly hosts: ShareHosts, private readonly app: AppState, private readonly chair: ChairController,
    private readonly body: BodyController, private readonly fit: FitController, private readonly designer: DesignerController,
    private readonly catalogue: Catalogue) {
    this.actions = new ResultActions(hosts.actions, {
      onLink: () => { void this.copyLink(); },
      onPicture: () => { void this.savePicture(); },
      onPrint: () => this.print(),
      onGlb: () => this.saveGlb(),
      onJson: () => this.saveJson(),
    });
    this.printReport = new PrintReport(hosts.report);
    fit.shownChanged.add(() => this.update());
    chair.changed.add(() => this.update());
    // Ctrl+P (or the browser's menu) prints the report of the fit shown: made now unless it is made already
    // (the print layout may have hidden the 3D view by then, so a picture made now could be empty).
    window.addEventListener('beforeprint', () => { if (this.fit.shown !== this.reportFor) this.fillReport(); });
    window.addEventListener('hashchange', () => { void this.openLink(location.hash); });
  }

  /** The catalogue chair a link in `hash` names, so the page can show it first (null: none). */
  static catalogueOfLink(hash: string): string | null {
    const r = readShareFragment(hash);
    return r && 'fit' in r && 'catalogue' in r.fit.chair ? r.fit.chair.catalogue : null;
  }

  /**
   * Opens the fit a link names (the page's own fragment at start, or a new one): its body becomes the body
   * in use, its chair is shown and the fit is made again. A fragment that is not a fit is left alone; one
   * that cannot be read is said in words.
   */
  async openLink(hash: string): Promise<void> {
    const reading = readShareFragment(hash);
    if (reading === null) return;
    this.app.share.opened = { state: 'opening', error: null, body: null, chair: null };
    if ('error' in reading) { this.linkFailed(reading.error); return; }
    const { fit } = reading;
    // The fragment has done its job: a reload or a bookmark of the page should not add the body again.
    history.replaceState(null, '', location.pathname + location.search);
    const bodyName = this.body.adopt(fit.body, SHARED_BODY_NAME);
    this.app.share.opened.body = bodyName;
    if ('catalogue' in fit.chair) {
      const entry = this.catalogue.byId(fit.chair.catalogue);
      if (!entry) { this.linkFailed(`The link names the demo chair “${fit.chair.catalogue}”, which this site does not have.`); return; }
      this.app.share.opened.chair = entry.name;
      if (this.chair.current?.key !== `catalogue:${entry.id}`) await this.chair.openCatalogue(entry);
      if (this.chair.current?.key !== `catalogue:${entry.id}`) { this.linkFailed(`${entry.name} could not be shown.`); return; }
      const seats = this.chair.current.report.seats.length;
      await this.fit.run(Math.min(fit.seat, Math.max(0, seats - 1)));
    } else {
      this.app.share.opened.chair = `a ${fit.chair.design.kind} design`;
      await this.designer.openDesign(fit.chair.design);
    }
    this.hosts.notice.hidden = true;
    this.app.share.opened.state = this.app.fit.state === 'done' || this.app.designer.state === 'done' ? 'done' : 'failed';
  }

  private linkFailed(message: string): void {
    this.hosts.notice.textContent = `This link could not be opened: ${message}`;
    this.hosts.notice.hidden = false;
    this.app.share.opened = { ...this.app.share.opened ?? { body: null, chair: null }, state: 'failed', error: message };
    this.app.lastError = message;
  }

  /** What each action can do for the fit shown. */
  private update(): void {
    const f = this.fit.shown;
    this.actions.setState(f ? this.stateFor(f) : null);
  }

  private stateFor(f: TriedFit): ResultActionState {
    return { linkBlocked: this.linkBlocked(f), viewBlocked: this.viewBlocked(f) };
  }

  /** Why a link cannot carry this fit, or null. */
  private linkBlocked(f: TriedFit): string | null {
    const file = f.chair.catalogueId === null && !f.chair.design;
    const avatar = valuesOfBodyKey(f.bodyKey) === null;
    if (file && avatar) return `A link cannot carry your own files (the chair ${f.chair.fileName} and the avatar ${f.bodyName}): they never leave this device. The picture, the report and the downloads below still work.`;
    if (file) return `A link cannot carry your own chair file (${f.chair.fileName}): it never leaves this device. The picture, the report and the downloads below still work.`;
    if (avatar) return `A link cannot carry your own avatar file (${f.bodyName}): it never leaves this device. Use the body from your numbers for a link; the picture, the report and the downloads below still work.`;
    return null;
  }

  /** Why the 3D view does not show this fit (a picture needs it), or null. */
  private viewBlocked(f: TriedFit): string | null {
    if (!this.chair.viewer) return 'The picture and the report need the 3D view, which this browser cannot show.';
    if (this.chair.viewer.canvas.clientWidth === 0) return 'The picture and the report need the 3D view on the screen.';
    if (this.chair.current?.key !== f.chair.key || !this.chair.viewer.hasBody) return `The picture and the report are of the fit in the 3D view: pick ${f.chairTitle} again (in the chairs tried) to make them.`;
    return null;
  }

  private sharedFit(f: TriedFit): SharedFit | null {
    const values = valuesOfBodyKey(f.bodyKey);
    if (!values || this.linkBlocked(f) !== null) return null;
    const chair = f.chair.catalogueId !== null ? { catalogue: f.chair.catalogueId } : f.chair.design ? { design: f.chair.design } : null;
    return chair ? { body: values, chair, seat: f.seat } : null;
  }

  private linkOf(f: TriedFit): string | null {
    const shared = this.sharedFit(f);
    return shared ? shareUrl(location.href, shared) : null;
  }

  private async copyLink(): Promise<void> {
    const f = this.fit.shown;
    const url = f ? this.linkOf(f) : null;
    if (!f || !url) return;
    this.actions.showLink(url);
    this.app.share.link = url;
    let copied = false;
    try {
      await navigator.clipboard.writeText(url);
      copied = true;
    } catch { /* no clipboard (permission, an old browser): the box holds it */ }
    this.actions.say(copied ? 'Link copied. It opens this fit for whoever you send it to.' : 'Copy the link from the box above (the browser did not let the page copy it).');
  }

  /** The caption of a fit's picture: the score and verdict when rated, who sat on what, the main facts. */
  private captionOf(f: TriedFit): SnapshotCaption {
    const s = scoresOf(f.report);
    const d = describeFit(f.report);
    const lines = d.support.map((x) => x.text);
    const issue = mainIssue(f.report);
    if (issue) lines.unshift(`Main issue: ${issue}`);
    return {
      title: `${f.bodyName} on ${f.chairTitle}`, score: s ? s.total : null, verdict: s ? s.verdict : null, lines,
      footer: `chairfit · made on this device, ${new Date().toLocaleDateString()}`,
    };
  }

  /** The picture of the fit shown, or null when the 3D view does not show it. */
  private picture(f: TriedFit): HTMLCanvasElement | OffscreenCanvas | null {
    const viewer = this.chair.viewer;
    if (!viewer || this.viewBlocked(f) !== null) return null;
    return drawSnapshot(viewer.capture(), this.captionOf(f));
  }

  private async savePicture(): Promise<void> {
    const f = this.fit.shown;
    const canvas = f ? this.picture(f) : null;
    if (!f || !canvas) return;
    const blob = await snapshotPng(canvas);
    const name = snapshotFileName(`${f.bodyName} on ${f.chairTitle}`);
    saveBlob(blob, name);
    this.app.share.pictures++;
    this.app.share.lastPicture = { fileName: name, width: canvas.width, height: canvas.height, bytes: blob.size, caption: this.captionOf(f) };
    this.actions.say(`Picture saved as ${name} (${canvas.width} × ${canvas.height} pixels).`);
  }

  /** Fills the print report with the fit shown (the picture and the pressure map drawn now). */
  private fillReport(): boolean {
    const f = this.fit.shown;
    if (!f) return false;
    const pictureCanvas = this.picture(f);
    const picture = pictureCanvas && 'toDataURL' in pictureCanvas ? pictureCanvas.toDataURL('image/png') : null;
    const map = f.overlay ? drawPressureMap({
      positions: f.overlay.positions, indices: f.overlay.indices, parts: f.overlay.parts, kPa: f.overlay.chairKpa, top: f.overlay.top,
      forward: f.report.chair.forward,
    }) : null;
    const values: BodyValues | null = valuesOfBodyKey(f.bodyKey);
    const url = this.linkOf(f);
    this.printReport.fill({
      title: `${f.bodyName} on ${f.chairTitle}`, bodyName: f.bodyName, chairTitle: f.chairTitle, report: f.report, values,
      avatarFile: values ? null : f.bodyName, units: this.body.store.units, picture, pressureMap: map ? map.canvas.toDataURL('image/png') : null,
      link: url ? { url } : { why: this.linkBlocked(f) ?? '' }, made: new Date(),
    });
    this.reportFor = f;
    this.app.share.report = { title: `${f.bodyName} on ${f.chairTitle}`, picture: picture !== null, pressureMap: map?.panels ?? null };
    return true;
  }

  private print(): void {
    if (!this.fillReport()) return;
    this.app.share.printed++;
    window.print();
  }

  private saveGlb(): void {
    const f = this.fit.shown;
    if (!f) return;
    const name = snapshotFileName(`${f.bodyName} on ${f.chairTitle} seated body`, 'glb');
    saveBlob(new Blob([f.glb.slice().buffer as ArrayBuffer], { type: 'model/gltf-binary' }), name);
    this.app.share.downloads.push(name);
    this.actions.say(`The seated body saved as ${name}: a skinned glTF in the chair’s coordinates (metres, Y up), posed as fitted.`);
  }

  private saveJson(): void {
    const f = this.fit.shown;
    if (!f) return;
    const name = snapshotFileName(`${f.bodyName} on ${f.chairTitle}`, 'json');
    const result = {
      chairfit: 'fit-result', version: 1, made: new Date().toISOString(), units: 'metres, kilograms, seconds, kilopascals',
      body: { name: f.bodyName, numbers: valuesOfBodyKey(f.bodyKey) },
      chair: { title: f.chairTitle, file: f.chair.fileName, catalogueId: f.chair.catalogueId, design: f.chair.design ?? null, seat: f.seat },
      link: this.linkOf(f), report: f.report,
    };
    saveBlob(new Blob([JSON.stringify(result, null, 2)], { type: 'application/json' }), name);
    this.app.share.downloads.push(name);
    this.actions.say(`The result saved as ${name}: the fit report (pose, scores, pressure) with the body and the chair it is for.`);
  }
}
