// A session: one wasm core (with the body data) and what it has analysed and built, running fit requests. The
// CLI, the library's shared core, each batch worker thread and each queue worker hold one. `fitRequest` is the
// single place where a request meets the core: a chair is analysed once and a body built once (core handles,
// kept most-recently-used), then tried on as often as asked; nothing is built that the caller did not ask for
// (no posed GLB, no pressure map unless requested).
import { readFileSync, statSync } from 'node:fs';
import { resolve } from 'node:path';
import { loadChairfitNode, BODY_PACK_URL, BODY_CALIBRATION_URL } from '../wasm/js/node.js';
import { readModel, modelFromBytes } from './files.js';
import { describeError, inputError, isCoreFailure } from './errors.js';

const CHAIRS_KEPT = 4;    // analysed chairs (a large chair holds tens of MB of the 2 GB wasm heap)
const BODIES_KEPT = 16;   // built bodies (a few MB each)
const CORE_MAX_MEMORY = 2 ** 31;  // -sMAXIMUM_MEMORY=2GB in CMakeLists.txt

/** How a model is named in messages: its path, or the fileName of bytes. */
function nameOf(ref) {
  return ref && typeof ref === 'object' ? String(ref.fileName ?? 'model.glb') : ref;
}

/** A small most-recently-used map whose evicted values are disposed. */
class Kept {
  constructor(size) {
    this.size = size;
    this.map = new Map();
  }

  get(key) {
    const v = this.map.get(key);
    if (v !== undefined) {
      this.map.delete(key);
      this.map.set(key, v);
    }
    return v;
  }

  set(key, value) {
    this.map.set(key, value);
    while (this.map.size > this.size) {
      const [k, old] = this.map.entries().next().value;
      this.map.delete(k);
      old?.handle?.dispose();
    }
  }

  /** Forgets everything without disposing (after the core died, its handles died with it). */
  clear() {
    this.map.clear();
  }
}

export class Session {
  /**
   * root: batch and queue jobs read files only under this folder (relative paths resolve against it);
   * null (the CLI's own commands) reads the paths as given.
   */
  constructor({ root = null } = {}) {
    this.root = root;
    this.chairs = new Kept(CHAIRS_KEPT);
    this.bodies = new Kept(BODIES_KEPT);
    this.corePromise = null;
    this.bodyDataLoaded = false;
  }

  /**
   * The core, loaded once (and again after a wasm failure); the body data is loaded into it when first
   * needed (commands that never build a body skip reading the pack).
   */
  async core({ bodies = true } = {}) {
    if (!this.corePromise) {
      // The module's own messages (an abort's "Aborted()") are kept, not printed: the error says it in one line.
      const moduleOptions = { print: () => {}, printErr: (m) => { this.lastCoreMessage = String(m); } };
      this.corePromise = loadChairfitNode(moduleOptions);
      this.corePromise.then((c) => { this.loadedCore = c; }, () => { this.corePromise = null; });
      this.bodyDataLoaded = false;
    }
    const core = await this.corePromise;
    if (bodies && !this.bodyDataLoaded) {
      core.loadBodyData(readFileSync(BODY_PACK_URL), readFileSync(BODY_CALIBRATION_URL, 'utf8'));
      this.bodyDataLoaded = true;
    }
    return core;
  }

  /** Drops the core after a wasm trap or out-of-memory (and the handles it held): the next request loads a fresh one. */
  reset() {
    this.corePromise = null;
    this.loadedCore = null;
    this.chairs.clear();
    this.bodies.clear();
  }

  /** Runs `fn`, turning whatever it throws into a one-line ChairfitError naming `files`. */
  async guard(files, fn) {
    try {
      return await fn();
    } catch (e) {
      if (isCoreFailure(e)) {
        // An abort with the heap at the module's 2 GB limit is an allocation that failed.
        const heap = this.loadedCore?.core?.HEAPU8?.length ?? 0;
        if (heap > 0.9 * CORE_MAX_MEMORY) e = new RangeError(`out of memory (${(heap / 2 ** 30).toFixed(1)} GB wasm heap)`);
        this.reset();
      }
      const d = describeError(e, files);
      throw inputError(d.code, d.message);
    }
  }

  /** A model read and checked: a path (resolved against the root, if any) or {bytes, fileName, externals}. */
  model(ref, component) {
    if (ref && typeof ref === 'object') return modelFromBytes(ref, component);
    return readModel(ref, { root: this.root, component });
  }

  /** What identifies a file's contents for the handles kept: its path, size and modification time. */
  fileKey(path) {
    try {
      const st = statSync(this.root ? resolve(this.root, path) : path);
      return `${path}\0${st.size}\0${st.mtimeMs}`;
    } catch {
      return null;  // not there (or not readable): read it, and let the read say why
    }
  }

  /**
   * `chairfit chair`: the chair report of one model (report.file is the path given); scale: {scale?: number |
   * 'auto', realSeatHeight_m?, variant?} (as drawn, in the file's own materials, without them).
   */
  analyse(chair, scale = {}) {
    return this.guard([nameOf(chair)], async () => {
      const core = await this.core({ bodies: false });
      const m = await this.model(chair, 'chair');
      const { report } = core.analyseChair(m.bytes, m.path, m.externals, scale);
      report.file = m.path;
      return report;
    });
  }

  /** `chairfit furniture`: the furniture report of one model (report.file is the path given); options {scale?: number | 'auto'}. */
  analyseFurniture(piece, options = {}) {
    return this.guard([nameOf(piece)], async () => {
      const core = await this.core({ bodies: false });
      const m = await this.model(piece, 'furniture');
      const report = core.analyseFurniture(m.bytes, m.path, m.externals, options);
      report.file = m.path;
      return report;
    });
  }

  /** `chairfit avatar FILE`: {report, glb} of the user's own avatar (stature_m 0 = unknown). */
  importAvatar(avatar, stature_m = 0) {
    return this.guard([nameOf(avatar)], async () => {
      const core = await this.core({ bodies: false });
      const m = await this.model(avatar, 'avatar');
      const out = core.importAvatar(m.bytes, m.path, m.externals, stature_m);
      out.report.file = m.path;
      return out;
    });
  }

  /** `chairfit avatar --sex ...`: {report, glb} of a body from numbers (BodyParams). */
  buildBody(params) {
    return this.guard([], async () => (await this.core()).buildBody(params));
  }

  /**
   * The chair analysed once (a ChairHandle) at the scale asked ({scale?, realSeatHeight_m?, requireScale?}),
   * or the reason it cannot be, kept by its file's contents and that scale.
   */
  async chairHandle(core, chair, scale = {}) {
    const fileKey = typeof chair === 'string' ? this.fileKey(chair) : null;
    const key = fileKey && `${fileKey}\0${JSON.stringify(scale)}`;
    const kept = key && this.chairs.get(key);
    if (kept) {
      if (kept.error) throw kept.error;
      return kept.handle;
    }
    try {
      const m = await this.model(chair, 'chair');
      const handle = core.analyseChairHandle(m.bytes, m.path, m.externals, scale);
      if (key) this.chairs.set(key, { handle });
      return handle;
    } catch (e) {
      // What the file's contents decide (no seat, bad geometry) stays so until the file changes.
      if (key && e?.name === 'ChairfitError' && !['file-error', 'file-not-found'].includes(e.code)) this.chairs.set(key, { error: e });
      throw e;
    }
  }

  /** The body built once (a BodyHandle): from numbers, or the user's avatar file. */
  async bodyHandle(core, request) {
    if (request.avatar) {
      const a = request.avatar;
      const key = typeof a.file === 'string' ? `avatar\0${this.fileKey(a.file)}\0${a.stature_m || 0}` : null;
      const kept = key && this.bodies.get(key);
      if (kept) return kept.handle;
      const m = await this.model(a.file, 'avatar');
      const handle = core.importAvatarHandle(m.bytes, m.path, m.externals, a.stature_m || 0);
      if (key) this.bodies.set(key, { handle });
      return handle;
    }
    const key = `params\0${JSON.stringify(request.body)}`;
    const kept = this.bodies.get(key);
    if (kept) return kept.handle;
    const handle = core.buildBodyHandle(request.body);
    this.bodies.set(key, { handle });
    return handle;
  }

  /**
   * Sits one body on one chair: request {chair: path | bytes model, body?: BodyParams, avatar?: {file,
   * stature_m}, options: {seat?, material?, optimizer?, units?, scale?: number | 'auto', realSeatHeight_m?, requireScale?,
   * variant? (KHR_materials_variants name or index),
   * seatHeight_m?, seatHeightRange_m?}} -> the fit
   * report (as `chairfit fit --json` prints it: chair.file and avatar.file are the paths given) and, when
   * asked, the pressure map and the posed body (GLB). Any failure is thrown as a ChairfitError whose message
   * is one line naming the file.
   */
  fitRequest(request, { pressureMap = false, posed = false } = {}) {
    return this.guard([nameOf(request.chair), nameOf(request.avatar?.file)], async () => {
      const { scale, realSeatHeight_m, requireScale, variant, ...options } = request.options;
      const chairScale = Object.fromEntries(Object.entries({ scale, realSeatHeight_m, requireScale, variant }).filter(([, v]) => v !== undefined));
      const core = await this.core();
      const chair = await this.chairHandle(core, request.chair, chairScale);
      const body = await this.bodyHandle(core, request);
      const out = core.tryOn(chair, body, { ...options, posedGlb: posed, pressureMap });
      out.report.chair.file = nameOf(request.chair);
      if (request.avatar) out.report.avatar.file = nameOf(request.avatar.file);
      return { report: out.report, pressureMap: out.pressureMap, glb: posed ? out.glb : null };
    });
  }
}
