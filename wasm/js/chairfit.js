// JavaScript face of the chairfit core (the wasm module built from wasm/bindings/bindings.cpp).
// Shared by the browser worker, the node CLI and the tests. Checks arguments before calling wasm and turns
// a failed status into a ChairfitError whose message starts with the component and names the problem.
import createChairfitCore from '../dist/chairfit_core.mjs';

/** Error raised by the core wrapper; `code` is the core's status code name (e.g. "invalid-input", "no-seat"). */
export class ChairfitError extends Error {
  constructor(code, message) {
    super(message);
    this.name = 'ChairfitError';
    this.code = code;
  }
}

function asBytes(data, what) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  throw new ChairfitError('invalid-input', `${what}: expected bytes (Uint8Array or ArrayBuffer)`);
}

/**
 * Loads the wasm module. In node pass `wasmBinary` (node cannot fetch file: URLs); in a bundler pass
 * `locateFile` returning the .wasm URL.
 */
export async function loadChairfit(moduleOptions = {}) {
  const core = await createChairfitCore(moduleOptions);
  return new Chairfit(core);
}

export class Chairfit {
  constructor(core) {
    this.core = core;
  }

  version() {
    return this.core.version();
  }

  /** URIs of external buffers a .gltf needs (empty for GLB). */
  externalBufferUris(bytes) {
    return this.core.externalBufferUris(asBytes(bytes, 'chair'));
  }

  /**
   * Segments and measures a chair. Returns {report, mesh: {positions, indices, parts}}; throws ChairfitError.
   * `externals` maps a buffer URI (as written in the .gltf) to its bytes. options: {scale?: number | 'auto',
   * realSeatHeight_m?, requireScale?} (the model's scale; positions come back scaled).
   */
  analyseChair(bytes, fileName = 'chair.glb', externals = {}, options = {}) {
    const data = asBytes(bytes, fileName);
    const ext = {};
    for (const [k, v] of Object.entries(externals)) ext[k] = asBytes(v, `${fileName}: buffer '${k}'`);
    const r = this.core.analyseChair(data, String(fileName), ext, JSON.stringify(options ?? {}));
    if (!r.ok) throw new ChairfitError(r.code, `chairfit chair: ${fileName}: ${r.error}`);
    return {
      report: JSON.parse(r.report),
      mesh: { positions: r.positions, indices: r.indices, parts: r.parts },
    };
  }

  /**
   * Names the kind of one piece of furniture and measures it (paper Sec 6.4): the report of `chairfit
   * furniture --json` ({file, kind, evidence, forward, size_m, warnings, scale, parameters}); throws
   * ChairfitError. options: {scale?: number | 'auto'} (as drawn unless asked).
   */
  analyseFurniture(bytes, fileName = 'furniture.glb', externals = {}, options = {}) {
    const data = asBytes(bytes, fileName);
    const ext = {};
    for (const [k, v] of Object.entries(externals)) ext[k] = asBytes(v, `${fileName}: buffer '${k}'`);
    const r = this.core.analyseFurniture(data, String(fileName), ext, JSON.stringify(options ?? {}));
    if (!r.ok) throw new ChairfitError(r.code, `chairfit furniture: ${fileName}: ${r.error}`);
    return JSON.parse(r.report);
  }

  /** Default design (plain object) of a generator kind: office, dining, armchair, lounge, stool, bench, sofa2, sofa3, chaise, child. */
  defaultChairDesign(kind) {
    const s = this.core.defaultChairDesign(String(kind));
    if (!s) throw new ChairfitError('invalid-input', `chairfit generator: unknown chair kind '${kind}'`);
    return JSON.parse(s);
  }

  /** Generates a chair GLB from a design; options {labelled, zUpRoot, centimetres, useMatrix}. */
  generateChair(design, options = {}) {
    const r = this.core.generateChair(JSON.stringify(design), JSON.stringify(options));
    if (!r.ok) throw new ChairfitError(r.code, `chairfit generator: ${r.error}`);
    return { glb: r.glb, design: JSON.parse(r.design), expected: JSON.parse(r.expected), triangles: r.triangles };
  }
}

/** Body data (the MakeHuman pack and the ANSUR calibration) for buildBody; call once. */
Chairfit.prototype.loadBodyData = function loadBodyData(packBytes, calibrationJson) {
  const r = this.core.loadBodyData(asBytes(packBytes, 'body pack'), typeof calibrationJson === 'string' ? calibrationJson : JSON.stringify(calibrationJson));
  if (!r.ok) throw new ChairfitError(r.code, `chairfit body: ${r.error}`);
};

/**
 * A body from sex, stature and mass (and optional age and measurements, metres): {report, glb}.
 * params: {sex: 'female'|'male', stature_m, mass_kg, age_years?, poplitealHeight_m?,
 *          buttockPoplitealLength_m?, hipBreadthSitting_m?, elbowRestHeight_m?}
 */
Chairfit.prototype.buildBody = function buildBody(params) {
  const r = this.core.buildBody(JSON.stringify(params));
  if (!r.ok) throw new ChairfitError(r.code, `chairfit avatar: ${r.error}`);
  return { report: JSON.parse(r.report), glb: r.glb };
};

/** Reads, rigs and measures an avatar file (rigged glTF/GLB, or an OBJ/PLY/glTF scan): {report, glb}. */
Chairfit.prototype.importAvatar = function importAvatar(bytes, fileName = 'avatar.glb', externals = {}, stature_m = 0) {
  const ext = {};
  for (const [k, v] of Object.entries(externals)) ext[k] = asBytes(v, `${fileName}: buffer '${k}'`);
  const r = this.core.importAvatar(asBytes(bytes, fileName), String(fileName), ext, Number(stature_m) || 0);
  if (!r.ok) throw new ChairfitError(r.code, `chairfit avatar: ${fileName}: ${r.error}`);
  return { report: JSON.parse(r.report), glb: r.glb };
};

/** Part codes in `mesh.parts` (mirrors chairfit::Part in wasm/include/chairfit/core/mesh.h). */
export const PART_NAMES = ['unknown', 'seat', 'back', 'arm', 'headrest', 'footrest', 'other'];

/**
 * Sits a body on a chair (paper Sec 5.2): {report: {chair, avatar, pose, timings_ms}, glb (posed body), chairMesh}.
 * body: {params: {sex, stature_m, mass_kg, ...}} (needs loadBodyData) or {bytes, fileName, externals?, stature_m?}.
 * options: {seat?: number, material?: string (seat material preset), deform?: boolean (default true),
 *           solver?: 'static'|'midpoint', load?: 'contact'|'paper', pressureMap?: boolean,
 *           optimizer?: 'hill-climbing' (the paper's, default) | 'pattern-search' (Hooke-Jeeves),
 *           units?: 'metric' (default) | 'imperial' (the rating's sentences),
 *           scale?: number | 'auto', realSeatHeight_m?: number, requireScale?: boolean (as for analyseChair)}
 */
Chairfit.prototype.fitChair = function fitChair(chairBytes, chairFile = 'chair.glb', chairExternals = {}, body = {}, options = {}) {
  const ext = {};
  for (const [k, v] of Object.entries(chairExternals)) ext[k] = asBytes(v, `${chairFile}: buffer '${k}'`);
  let b;
  if (body && body.params) b = { params: JSON.stringify(body.params) };
  else if (body && body.bytes) {
    const be = {};
    for (const [k, v] of Object.entries(body.externals || {})) be[k] = asBytes(v, `${body.fileName}: buffer '${k}'`);
    b = { bytes: asBytes(body.bytes, body.fileName || 'avatar'), fileName: String(body.fileName || 'avatar'), externals: be, stature_m: Number(body.stature_m) || 0 };
  } else throw new ChairfitError('invalid-input', 'chairfit fit: give a body ({params}) or an avatar file ({bytes, fileName})');
  const r = this.core.fitChair(asBytes(chairBytes, chairFile), String(chairFile), ext, b, JSON.stringify(options));
  if (!r.ok) throw new ChairfitError(r.code, `chairfit fit: ${r.error}`);
  return {
    report: JSON.parse(r.report), glb: r.glb,
    chairMesh: { positions: r.positions, indices: r.indices, parts: r.parts, pressure_kPa: r.chairPressure ?? null },
    bodyPressure_kPa: r.bodyPressure ?? null,
    pressureMap: r.pressureMap ? JSON.parse(r.pressureMap) : null,
  };
};

/** Kendall's tau-b between two lists of scores for the same items (higher = better), in [-1, 1]. */
Chairfit.prototype.kendallTau = function kendallTau(a, b) {
  if (!Array.isArray(a) || !Array.isArray(b) || a.length !== b.length) throw new ChairfitError('invalid-input', 'chairfit kendall: two lists of equal length');
  return this.core.kendallTau(JSON.stringify(a.map(Number)), JSON.stringify(b.map(Number)));
};

/** Mean per-joint position error (paper eq. 8) between two joint maps {name: [x,y,z]} of the 18 joints, metres. */
Chairfit.prototype.mpjpe = function mpjpe(jointsA, jointsB) {
  const v = this.core.mpjpe(JSON.stringify(jointsA), JSON.stringify(jointsB));
  if (v < 0) throw new ChairfitError('invalid-input', 'chairfit mpjpe: each pose needs the 18 joints as {name: [x, y, z]}');
  return v;
};

/**
 * Searches a generated chair design for a better score for one or more bodies (paper Sec 6.3):
 * {start: {design, meanScore, scores}, best: {...}, evaluations, changed: string[], history: number[]}.
 */
Chairfit.prototype.suggestDesign = function suggestDesign(design, bodies, options = {}) {
  const r = this.core.suggestDesign(JSON.stringify(design), JSON.stringify(bodies), JSON.stringify(options));
  if (!r.ok) throw new ChairfitError(r.code, `chairfit design: ${r.error}`);
  return JSON.parse(r.result);
};

// ---- Handles: analyse a chair once and build a body once, then try them on as often as needed. Each
// handle holds wasm memory until dispose() (a disposed handle refuses every call).

function liveHandle(handle, Type, what) {
  if (!(handle instanceof Type)) throw new ChairfitError('invalid-input', `chairfit try-on: ${what} must be a ${Type.name} (from Chairfit.${Type === ChairHandle ? 'analyseChairHandle' : 'buildBodyHandle or importAvatarHandle'})`);
  if (handle.disposed) throw new ChairfitError('invalid-input', `chairfit try-on: the ${what} handle was disposed`);
  return handle._native;
}

/** An analysed chair kept in the core (Chairfit.analyseChairHandle). */
export class ChairHandle {
  constructor(native, fileName) {
    this._native = native;
    this.fileName = fileName;
    this._report = null;
  }

  /** True once dispose() has freed the chair. */
  get disposed() { return this._native === null; }

  /** The `chairfit chair --json` report (parsed once). */
  get report() {
    if (!this._report) this._report = JSON.parse(liveHandle(this, ChairHandle, 'chair').report());
    return this._report;
  }

  get seatCount() { return liveHandle(this, ChairHandle, 'chair').seatCount(); }

  get triangles() { return liveHandle(this, ChairHandle, 'chair').triangleCount(); }

  /** Copies of the chair's mesh: {positions, indices, parts}, as analyseChair's `mesh`. */
  mesh() { return liveHandle(this, ChairHandle, 'chair').mesh(); }

  /** Frees the chair's memory in the core; safe to call twice. */
  dispose() {
    if (this._native) this._native.delete();
    this._native = null;
  }
}

/** A built or imported body kept in the core (Chairfit.buildBodyHandle, Chairfit.importAvatarHandle). */
export class BodyHandle {
  constructor(native) {
    this._native = native;
    this._report = null;
  }

  get disposed() { return this._native === null; }

  /** The `chairfit avatar --json` report (parsed once). */
  get report() {
    if (!this._report) this._report = JSON.parse(liveHandle(this, BodyHandle, 'body').report());
    return this._report;
  }

  get vertices() { return liveHandle(this, BodyHandle, 'body').vertexCount(); }

  /** The skinned GLB in its rest pose, written on each call (as buildBody's `glb`). */
  restGlb() {
    const r = liveHandle(this, BodyHandle, 'body').restGlb();
    if (!r.ok) throw new ChairfitError(r.code, `chairfit avatar: ${r.error}`);
    return r.glb;
  }

  /** Frees the body's memory in the core; safe to call twice. */
  dispose() {
    if (this._native) this._native.delete();
    this._native = null;
  }
}

if (typeof Symbol.dispose === 'symbol') {
  ChairHandle.prototype[Symbol.dispose] = ChairHandle.prototype.dispose;
  BodyHandle.prototype[Symbol.dispose] = BodyHandle.prototype.dispose;
}

/**
 * Loads, segments and measures a chair once and keeps it: a ChairHandle for tryOn. options: the chair's scale
 * as for analyseChair ({scale?: number | 'auto', realSeatHeight_m?, requireScale?}). Throws ChairfitError.
 */
Chairfit.prototype.analyseChairHandle = function analyseChairHandle(bytes, fileName = 'chair.glb', externals = {}, options = {}) {
  const data = asBytes(bytes, fileName);
  const ext = {};
  for (const [k, v] of Object.entries(externals)) ext[k] = asBytes(v, `${fileName}: buffer '${k}'`);
  const r = this.core.analyseChairHandle(data, String(fileName), ext, JSON.stringify(options ?? {}));
  if (!r.ok) throw new ChairfitError(r.code, `chairfit chair: ${r.error}`);
  return new ChairHandle(r.handle, String(fileName));
};

/** Builds a body from measurements once and keeps it (params as buildBody's): a BodyHandle for tryOn. */
Chairfit.prototype.buildBodyHandle = function buildBodyHandle(params) {
  const r = this.core.buildBodyHandle(JSON.stringify(params));
  if (!r.ok) throw new ChairfitError(r.code, `chairfit avatar: ${r.error}`);
  return new BodyHandle(r.handle);
};

/** Reads, rigs and measures an avatar file once and keeps it (as importAvatar): a BodyHandle for tryOn. */
Chairfit.prototype.importAvatarHandle = function importAvatarHandle(bytes, fileName = 'avatar.glb', externals = {}, stature_m = 0) {
  const ext = {};
  for (const [k, v] of Object.entries(externals)) ext[k] = asBytes(v, `${fileName}: buffer '${k}'`);
  const r = this.core.importAvatarHandle(asBytes(bytes, fileName), String(fileName), ext, Number(stature_m) || 0);
  if (!r.ok) throw new ChairfitError(r.code, `chairfit avatar: ${r.error}`);
  return new BodyHandle(r.handle);
};

/**
 * Tries a body on a chair (fit, deformation rounds, rating) as fitChair does, on handles. The report is
 * fitChair's; everything else only when asked for: options {seat?, material?, deform?, solver?, load?,
 * optimizer?, posedGlb?: false, chairMesh?: false, bodyPressure?: false, pressureMap?: false}.
 */
Chairfit.prototype.tryOn = function tryOn(chair, body, options = {}) {
  const c = liveHandle(chair, ChairHandle, 'chair');
  const b = liveHandle(body, BodyHandle, 'body');
  const r = this.core.tryOn(c, b, JSON.stringify(options));
  if (!r.ok) throw new ChairfitError(r.code, `chairfit fit: ${r.error}`);
  return {
    report: JSON.parse(r.report),
    glb: r.glb ?? null,
    chairMesh: r.positions ? { positions: r.positions, indices: r.indices, parts: r.parts, pressure_kPa: r.chairPressure ?? null } : null,
    bodyPressure_kPa: r.bodyPressure ?? null,
    pressureMap: r.pressureMap ? JSON.parse(r.pressureMap) : null,
  };
};

/** The core's memory: {usedBytes (held by malloc now), heapBytes (the wasm memory's size)}. */
Chairfit.prototype.heapStats = function heapStats() {
  return this.core.heapStats();
};
