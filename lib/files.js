// Reading model files for the core, on files nobody checked: one clear error naming the file for anything
// the filesystem refuses, a size limit checked before reading, a glTF's buffer and image URIs confined to
// the model's own folder (or data: URIs), and, for batch and queue jobs, every path confined to a root the
// operator names. Draco/meshopt-compressed glTF is decoded here (wasm/js/decompress.js) before the core.
import { closeSync, fstatSync, openSync, readSync, realpathSync } from 'node:fs';
import { basename, dirname, isAbsolute, join, relative, resolve, sep } from 'node:path';
import { needsDecompression, decompressGltf, jsonTextOf, parseJson } from '../wasm/js/decompress.js';
import { inputError, describeError } from './errors.js';

/** The largest model file read (the core's own LoadLimits::maxFileBytes is the same 512 MiB). */
export const MAX_MODEL_BYTES = 512 * 1024 * 1024;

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

/** The real path of `path`, which must lie inside the real folder `root`; throws naming both otherwise. */
export function confineToRoot(path, root, shown = path) {
  let real;
  try {
    real = realpathSync(path);
  } catch (e) {
    rethrowFs(e, shown);
  }
  const realRoot = realpathSync(root);
  const rel = relative(realRoot, real);
  if (rel === '' || rel.startsWith('..') || isAbsolute(rel))
    throw inputError('outside-root', `${shown}: outside the folder jobs may read (${root})`);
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
  const externals = readExternals(full, shown, raw, maxBytes - raw.length);
  if (!needsDecompression(raw)) return { bytes: raw, externals, fileName: basename(path), path: shown };
  const bytes = await decompressGltf(raw, externals, { fileName: path, component });
  return { bytes, externals: {}, fileName: basename(path), path: shown };
}

/**
 * The external buffers a .gltf (or a GLB) names, read from beside it after checking every buffer and
 * image URI (images are never read: the core ignores them). A missing buffer is left to the core to name.
 */
function readExternals(full, shown, bytes, budget) {
  const text = jsonTextOf(bytes);
  if (text === null || !text.includes('"uri"')) return {};
  const json = parseJson(text);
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

