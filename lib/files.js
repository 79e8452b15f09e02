// Reading model files for the core, on files nobody checked: one clear error naming the file for anything
// the filesystem refuses, a size limit checked before reading, a glTF's buffer and image URIs confined to
// the model's own folder (or data: URIs), and, for batch and queue jobs, every path confined to a root the
// operator names. Draco/meshopt-compressed glTF is decoded here (wasm/js/decompress.js) before the core.
import { closeSync, fstatSync, openSync, readSync, realpathSync } from 'node:fs';
import { basename, dirname, isAbsolute, join, relative, resolve, sep } from 'node:path';
import { needsDecompression, decompressGltf, parseJson, COMPRESSION_EXTENSIONS } from '../wasm/js/decompress.js';
import { inputError, describeError } from './errors.js';

/** The largest model file read (the core's own LoadLimits::maxFileBytes is the same 512 MiB). */
export const MAX_MODEL_BYTES = 512 * 1024 * 1024;
/** JSON values parsed here at most (the core's LoadLimits::maxJsonValues; it refuses larger JSON itself). */
export const MAX_JSON_VALUES = 2_000_000;

/** The glTF JSON of a GLB (its first chunk) or of a .gltf, as bytes (a view, no copy); null otherwise. */
export function jsonBytesOf(bytes) {
  if (bytes.length >= 20 && bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46) {
    const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const length = dv.getUint32(12, true);
    return dv.getUint32(16, true) === 0x4e4f534a && 20 + length <= bytes.length ? bytes.subarray(20, 20 + length) : null;
  }
  let i = 0;
  while (i < bytes.length && i < 64 && (bytes[i] <= 0x20 || bytes[i] >= 0xef)) ++i;  // whitespace, a UTF-8 BOM
  return bytes[i] === 0x7b ? bytes : null;
}

/** True when `needle` (ASCII) occurs in the bytes: a search without decoding them. */
function mentions(bytes, needle) {
  return Buffer.from(bytes.buffer, bytes.byteOffset, bytes.byteLength).indexOf(needle) >= 0;
}

/** The number of JSON values in the bytes, counted without parsing (as the core's countJsonValues). */
export function countJsonValues(bytes, cap = Infinity) {
  let n = 1;
  let inString = false;
  for (let i = 0; i < bytes.length && n <= cap; ++i) {
    const c = bytes[i];
    if (inString) {
      if (c === 0x5c) ++i;
      else if (c === 0x22) inString = false;
    } else if (c === 0x22) inString = true;
    else if (c === 0x2c || c === 0x5b || c === 0x7b) ++n;
  }
  return n;
}

function megabytes(n) {
  return n >= 2 ** 30 ? `${(n / 2 ** 30).toFixed(1)} GB` : `${(n / 2 ** 20).toFixed(0)} MB`;
}

/** Throws the filesystem error as a one-line ChairfitError naming `shown`. */
function rethrowFs(err, shown) {
  const d = describeError(Object.assign(err, { path: shown }));
  throw inputError(d.code, d.message);
}

/**
 * Reads a whole file with one allocation of exactly its size (never more: a 200 MB file costs 200 MB),
 * refusing directories and files over `maxBytes` before reading. `shown` names it in errors.
 */
export function readFileLimited(path, shown = path, maxBytes = MAX_MODEL_BYTES) {
  let fd;
  try {
    fd = openSync(path, 'r');
  } catch (e) {
    rethrowFs(e, shown);
  }
  try {
    const st = fstatSync(fd);
    if (st.isDirectory()) throw inputError('invalid-input', `${shown}: is a directory, not a file`);
    if (!st.isFile()) throw inputError('invalid-input', `${shown}: not a regular file`);
    if (st.size > maxBytes)
      throw inputError('too-large', `${shown}: file is ${megabytes(st.size)}, over the ${megabytes(maxBytes)} limit`);
    const out = new Uint8Array(st.size);
    let off = 0;
    while (off < out.length) {
      const n = readSync(fd, out, off, out.length - off, off);
      if (n === 0) break;
      off += n;
    }
    return off === out.length ? out : out.subarray(0, off);
  } catch (e) {
    if (e?.name === 'ChairfitError') throw e;
    rethrowFs(e, shown);
  } finally {
    closeSync(fd);
  }
}

/**
 * Why a glTF URI may not be followed, or null when it names a file inside the model's folder. Refused:
 * URLs (any scheme but data:), absolute paths (/x, \x, C:\x), and any '..' segment, also percent-encoded.
 */
export function uriProblem(uri) {
  if (typeof uri !== 'string' || uri === '') return 'is empty';
  if (/^data:/i.test(uri)) return null;
  if (/^[a-z]:[\\/]/i.test(uri) || uri.startsWith('/') || uri.startsWith('\\')) return 'is an absolute path';
  if (/^[a-z][a-z0-9+.-]*:/i.test(uri)) return 'is a URL (chairfit never fetches)';
  let decoded;
  try { decoded = decodeURIComponent(uri); } catch { decoded = uri; }
  if (decoded.includes('\0')) return 'contains a NUL byte';
  if (decoded.startsWith('/') || decoded.startsWith('\\') || /^[a-z]:[\\/]/i.test(decoded)) return 'is an absolute path';
  if (decoded.split(/[\\/]/).includes('..')) return "climbs out of the model's folder ('..')";
  return null;
}

/** The buffer and image URIs a glTF names (not data: ones), with the list each came from. */
function externalUris(json) {
  const out = [];
  for (const [list, what] of [['buffers', 'buffer'], ['images', 'image']]) {
    if (!Array.isArray(json[list])) continue;
    json[list].forEach((item, i) => {
      if (item && typeof item === 'object' && typeof item.uri === 'string') out.push({ uri: item.uri, what: `${what} ${i}`, read: list === 'buffers' });
    });
  }
  return out;
}

/**
 * The real path of `path`, which must lie inside the folder `root`: first as written (so that a path out of
 * the root is refused whether or not it exists), then after following symbolic links.
 */
export function confineToRoot(path, root, shown = path) {
  const outside = () => inputError('outside-root', `${shown}: outside the folder jobs may read (${root})`);
  const inside = (p, r) => { const rel = relative(r, p); return rel !== '' && rel !== '..' && !rel.startsWith(`..${sep}`) && !isAbsolute(rel); };
  if (!inside(resolve(path), resolve(root))) throw outside();
  let real;
  try {
    real = realpathSync(path);
  } catch (e) {
    rethrowFs(e, shown);
  }
  if (!inside(real, realpathSync(root))) throw outside();
  return real;
}

/**
 * A model file ready for the core: {bytes, externals, fileName, path}. `root` (batch and queue jobs)
 * confines the file, resolved against it when relative, to that folder. `component` ("chair", "avatar")
 * names the model in decompression errors.
 */
export async function readModel(path, { root = null, component = 'chair', maxBytes = MAX_MODEL_BYTES } = {}) {
  if (typeof path !== 'string' || path === '') throw inputError('invalid-input', `${component}: no file given`);
  const shown = path;
  let full = root ? resolve(root, path) : path;
  if (root) full = confineToRoot(full, root, shown);
  const raw = readFileLimited(full, shown, maxBytes);
  const json = jsonBytesOf(raw);
  const externals = json ? readExternals(full, shown, json, maxBytes - raw.length) : {};
  return { ...(await decompressed(raw, externals, shown, component)), fileName: basename(path), path: shown };
}

/**
 * A model given as bytes (a library caller's upload): {bytes, externals, fileName, path}. Its URIs are
 * checked like a file's; its external buffers are the caller's `externals` ({uri: bytes}), never files.
 */
export async function modelFromBytes({ bytes, fileName = 'model.glb', externals = {} }, component = 'chair') {
  if (!(bytes instanceof Uint8Array)) {
    if (bytes instanceof ArrayBuffer) bytes = new Uint8Array(bytes);
    else throw inputError('invalid-input', `${fileName}: bytes must be a Uint8Array or an ArrayBuffer`);
  }
  if (bytes.length > MAX_MODEL_BYTES) throw inputError('too-large', `${fileName}: ${megabytes(bytes.length)}, over the ${megabytes(MAX_MODEL_BYTES)} limit`);
  const json = jsonBytesOf(bytes);
  if (json && mentions(json, '"uri"') && countJsonValues(json, MAX_JSON_VALUES) <= MAX_JSON_VALUES) {
    const parsed = parseJson(new TextDecoder().decode(json));
    for (const { uri, what } of parsed ? externalUris(parsed) : []) {
      const problem = uriProblem(uri);
      if (problem) throw inputError('unsafe-uri', `${fileName}: ${what} URI '${uri.slice(0, 80)}' ${problem}: refused (only files beside the model, or data: URIs)`);
    }
  }
  return { ...(await decompressed(bytes, externals, fileName, component)), fileName, path: fileName };
}

/** Plain glTF bytes for the core: Draco/meshopt decoded when the JSON names them (a byte search first). */
async function decompressed(raw, externals, shown, component) {
  const json = jsonBytesOf(raw);
  if (!json || !COMPRESSION_EXTENSIONS.some((e) => mentions(json, e)) || !needsDecompression(raw)) return { bytes: raw, externals };
  return { bytes: await decompressGltf(raw, externals, { fileName: shown, component }), externals: {} };
}

/**
 * The external buffers a .gltf (or a GLB) names, read from beside it after checking every buffer and
 * image URI (images are never read: the core ignores them). A missing buffer is left to the core to name.
 */
function readExternals(full, shown, jsonBytes, budget) {
  if (!mentions(jsonBytes, '"uri"')) return {};
  if (countJsonValues(jsonBytes, MAX_JSON_VALUES) > MAX_JSON_VALUES) return {};  // the core refuses it, naming the size
  const json = parseJson(new TextDecoder().decode(jsonBytes));
  if (!json) return {};  // the core names the bad JSON
  const externals = {};
  const folder = realpathSync(dirname(full));
  for (const { uri, what, read } of externalUris(json)) {
    const problem = uriProblem(uri);
    if (problem) throw inputError('unsafe-uri', `${shown}: ${what} URI '${uri.slice(0, 80)}' ${problem}: refused (only files beside the model, or data: URIs)`);
    if (!read || /^data:/i.test(uri) || Object.hasOwn(externals, uri)) continue;
    let rel;
    try { rel = decodeURIComponent(uri); } catch { rel = uri; }
    const target = join(folder, rel);
    let real;
    try {
      real = realpathSync(target);
    } catch (e) {
      if (e.code === 'ENOENT') continue;
      rethrowFs(e, `${shown}: ${what} '${uri}'`);
    }
    if (!(real + sep).startsWith(folder + sep) || real === folder)
      throw inputError('unsafe-uri', `${shown}: ${what} URI '${uri}' leads outside the model's folder (a symbolic link): refused`);
    const data = readFileLimited(real, `${shown}: ${what} '${uri}'`, Math.max(0, budget));
    budget -= data.length;
    externals[uri] = data;
  }
  return externals;
}

