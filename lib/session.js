// A session: one wasm core (with the body data) and the models it has read, running fit requests. The CLI,
// the library functions, each batch worker thread and each queue worker hold one. `fitRequest` is the
// single place where a request meets the core.
import { loadChairfitNode, loadChairfitWithBodies } from '../wasm/js/node.js';
import { readModel, modelFromBytes } from './files.js';
import { describeError, inputError, isCoreFailure } from './errors.js';

const MODEL_CACHE = 8;
const CORE_MAX_MEMORY = 2 ** 31;  // -sMAXIMUM_MEMORY=2GB in CMakeLists.txt  // models kept read (a batch usually repeats chairs; each costs its file size)

/** How a model is named in messages: its path, or the fileName of bytes. */
function nameOf(ref) {
  return ref && typeof ref === 'object' ? String(ref.fileName ?? 'model.glb') : ref;
}

export class Session {
  /**
   * root: batch and queue jobs read files only under this folder (relative paths resolve against it);
   * null (the CLI's own commands) reads the paths as given.
   */
  constructor({ root = null } = {}) {
    this.root = root;
    this.models = new Map();
    this.corePromise = null;
  }

  /**
   * The core, loaded once (and again after a wasm failure); with the body data unless `bodies` is false
   * (commands that never build a body skip reading the 6 MB pack).
   */
  core({ bodies = true } = {}) {
    if (this.corePromise && (this.coreHasBodies || !bodies)) return this.corePromise;
    this.coreHasBodies = bodies;
    // The module's own messages (an abort's "Aborted()") are kept, not printed: the error says it in one line.
    const moduleOptions = { print: () => {}, printErr: (m) => { this.lastCoreMessage = String(m); } };
    this.corePromise = bodies ? loadChairfitWithBodies(moduleOptions) : loadChairfitNode(moduleOptions);
    this.corePromise.then((c) => { this.loadedCore = c; }, () => {});
    this.corePromise.catch(() => { this.corePromise = null; });
    return this.corePromise;
  }

  /** Drops the core after a wasm trap or out-of-memory: the next request loads a fresh instance. */
  reset() {
    this.corePromise = null;
    this.loadedCore = null;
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

  /** `chairfit chair`: the chair report of one model file (report.file is the path given). */
  analyse(chair) {
    return this.guard([nameOf(chair)], async () => {
      const core = await this.core({ bodies: false });
      const m = await this.model(chair, 'chair');
      const { report } = core.analyseChair(m.bytes, m.path, m.externals);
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

  /** A model: a path (read, checked and kept, most recently used last) or {bytes, fileName, externals}. */
  async model(path, component) {
    if (path && typeof path === 'object') return modelFromBytes(path, component);
    const key = `${component}\0${path}`;
    const hit = this.models.get(key);
    if (hit) {
      this.models.delete(key);
      this.models.set(key, hit);
      return hit;
    }
    const model = await readModel(path, { root: this.root, component });
    this.models.set(key, model);
    while (this.models.size > MODEL_CACHE) this.models.delete(this.models.keys().next().value);
    return model;
  }

  /**
   * Sits one body on one chair: request {chair: path, body?: BodyParams, avatar?: {file, stature_m},
   * options: {seat?, material?, optimizer?, scale?, pressureMap?}} -> the fit report (as `chairfit fit
   * --json` prints it: chair.file and avatar.file are the paths given) and, when asked, the pressure map
   * and the posed body (GLB).
   * Any failure is thrown as a ChairfitError whose message is one line naming the file.
   */
  fitRequest(request, { pressureMap = false, posed = false } = {}) {
    return this.guard([nameOf(request.chair), nameOf(request.avatar?.file)], async () => {
      const core = await this.core();
      const chair = await this.model(request.chair, 'chair');
      let body;
      if (request.avatar) {
        const a = await this.model(request.avatar.file, 'avatar');
        body = { bytes: a.bytes, fileName: a.path, externals: a.externals, stature_m: request.avatar.stature_m || 0 };
      } else {
        body = { params: request.body };
      }
      const options = { ...request.options };
      if (options.scale !== undefined && options.scale !== 1)
        throw inputError('unsupported', `${request.chair}: scale ${options.scale}: this core cannot rescale a chair yet`);
      delete options.scale;
      if (pressureMap) options.pressureMap = true;
      // The paths as given name the files in the report and in the core's messages.
      const out = core.fitChair(chair.bytes, chair.path, chair.externals, body, options);
      out.report.chair.file = chair.path;
      if (request.avatar) out.report.avatar.file = body.fileName;
      return { report: out.report, pressureMap: out.pressureMap, glb: posed ? out.glb : null };
    });
  }
}
