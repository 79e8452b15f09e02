// The implementation behind decompress.js's decompressGltf (loaded on first use): glTF Transform reads the
// compressed file with the Draco and meshopt decoders and writes it again as plain GLB.
import { Logger, WebIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { ChairfitError } from './chairfit.js';
import { COMPRESSION_EXTENSIONS, GLB_MAGIC, CHUNK_JSON, asBytes, isGlb, jsonTextOf, parseJson, compressionUsedIn } from './decompress.js';

const CHUNK_BIN = 0x004e4942;
const GLB_BUFFER = '@glb.bin'; // glTF Transform's resource name for a GLB's BIN chunk

// ---- decoders, loaded once on first use -----------------------------------------------------------

// The default Draco loader, for node: draco3dgltf's decoder reads its wasm from node_modules itself. The
// specifier is hidden from bundlers on purpose; the browser worker passes its own loader, which has the
// wasm bundled as a local asset (web/src/decoders.ts).
const DRACO_DECODER_MODULE = 'draco3dgltf/draco_decoder_gltf_nodejs.js';
async function loadDracoFromPackage() {
  const m = await import(/* @vite-ignore */ DRACO_DECODER_MODULE);
  return (m.default ?? m)();
}

async function loadMeshoptFromPackage() {
  const { MeshoptDecoder } = await import('meshoptimizer/decoder');
  await MeshoptDecoder.ready;
  return MeshoptDecoder;
}

const decoderCache = new Map(); // loader -> promise of its decoder

function cachedDecoder(loader) {
  let p = decoderCache.get(loader);
  if (!p) {
    p = Promise.resolve().then(loader);
    decoderCache.set(loader, p);
    p.catch(() => decoderCache.delete(loader));
  }
  return p;
}

// ---- decompression ---------------------------------------------------------------------------------

/** Splits a GLB into its JSON and BIN chunk; throws a plain Error with the problem. */
function splitGlb(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const jsonLength = dv.getUint32(12, true);
  if (dv.getUint32(16, true) !== CHUNK_JSON || 20 + jsonLength > bytes.byteLength) throw new Error('truncated GLB: no complete JSON chunk');
  const json = parseJson(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength)));
  if (!json) throw new Error('bad JSON in the GLB');
  const binStart = 20 + jsonLength + ((4 - (jsonLength % 4)) % 4);
  let bin = null;
  if (binStart + 8 <= bytes.byteLength && dv.getUint32(binStart + 4, true) === CHUNK_BIN) {
    const binLength = dv.getUint32(binStart, true);
    if (binStart + 8 + binLength > bytes.byteLength) throw new Error('truncated GLB: the BIN chunk is cut short');
    bin = bytes.subarray(binStart + 8, binStart + 8 + binLength);
  }
  return { json, bin };
}

function packGlb(json, bin) {
  const pad = (n) => (4 - (n % 4)) % 4;
  const jsonBytes = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = jsonBytes.length + pad(jsonBytes.length);
  const binLength = bin && bin.length ? bin.length + pad(bin.length) : 0;
  const total = 12 + 8 + jsonLength + (binLength ? 8 + binLength : 0);
  const out = new Uint8Array(total);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, GLB_MAGIC, true);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, total, true);
  dv.setUint32(12, jsonLength, true);
  dv.setUint32(16, CHUNK_JSON, true);
  out.fill(0x20, 20, 20 + jsonLength);
  out.set(jsonBytes, 20);
  if (binLength) {
    const o = 20 + jsonLength;
    dv.setUint32(o, binLength, true);
    dv.setUint32(o + 4, CHUNK_BIN, true);
    out.set(bin, o + 8);
  }
  return out;
}

function isMeshoptFallback(bufferDef) {
  return !!(bufferDef && bufferDef.extensions && bufferDef.extensions.EXT_meshopt_compression && bufferDef.extensions.EXT_meshopt_compression.fallback);
}

/** The message for an error thrown while reading the compressed file: the decoder's own words, with context. */
function decodeProblem(err, used) {
  let raw = String(err && err.message ? err.message : err).trim().replace(/\.$/, '');
  const draco = /KHR_draco_mesh_compression/.test(raw) || (used.includes('KHR_draco_mesh_compression') && err && err.name === 'RuntimeError');
  const meshopt = /EXT_meshopt_compression|Malformed buffer data/i.test(raw);
  raw = raw.replace(/^\[?(KHR_draco_mesh_compression|EXT_meshopt_compression)\]?:?\s*/, '') || 'unknown error';
  if (draco) return `the Draco-compressed geometry (KHR_draco_mesh_compression) is corrupt and cannot be decoded (${raw})`;
  if (meshopt) return `the meshopt-compressed data (EXT_meshopt_compression) is corrupt and cannot be decoded (${raw})`;
  return `cannot decompress its ${used.join(' and ') || 'geometry'}: its compressed data or bufferViews are malformed (${raw})`;
}

/** Property lists whose order glTF Transform keeps from reading to writing (their unknown extensions are copied back). */
const ORDERED_LISTS = ['nodes', 'meshes', 'materials', 'skins', 'scenes', 'cameras', 'animations'];

/**
 * Copies back what glTF Transform drops or cannot rebuild: extensions it does not know (VRM, VRMC_vrm,
 * OMI_seat, ...) on the root, nodes, meshes, primitives, materials, skins, scenes, cameras and
 * animations, matched by index; and the URIs of external images that were not handed over (the core
 * never reads images, but a texture must keep its source).
 */
function restoreFromOriginal(out, original, known, missingImages) {
  const copied = new Set();
  const copyUnknown = (from, to) => {
    if (!from || !from.extensions || typeof from.extensions !== 'object' || !to) return;
    for (const [name, value] of Object.entries(from.extensions)) {
      if (known.has(name)) continue;
      to.extensions = to.extensions || {};
      to.extensions[name] = value;
      copied.add(name);
    }
  };
  copyUnknown(original, out);
  for (const list of ORDERED_LISTS) {
    const a = original[list];
    const b = out[list];
    if (!Array.isArray(a) || !Array.isArray(b) || a.length !== b.length) continue;
    for (let i = 0; i < a.length; ++i) {
      copyUnknown(a[i], b[i]);
      if (list === 'meshes' && Array.isArray(a[i].primitives) && Array.isArray(b[i].primitives) && a[i].primitives.length === b[i].primitives.length)
        for (let p = 0; p < a[i].primitives.length; ++p) copyUnknown(a[i].primitives[p], b[i].primitives[p]);
    }
  }
  for (const name of copied) {
    out.extensionsUsed = out.extensionsUsed || [];
    if (!out.extensionsUsed.includes(name)) out.extensionsUsed.push(name);
    if (Array.isArray(original.extensionsRequired) && original.extensionsRequired.includes(name)) {
      out.extensionsRequired = out.extensionsRequired || [];
      if (!out.extensionsRequired.includes(name)) out.extensionsRequired.push(name);
    }
  }
  if (Array.isArray(out.images)) {
    for (const [index, uri] of missingImages) {
      const img = out.images[index];
      if (img && img.uri === undefined && img.bufferView === undefined) img.uri = uri;
    }
  }
}

/**
 * Decodes the Draco and meshopt data of a GLB or .gltf and returns plain GLB bytes (one BIN chunk, no
 * external buffers, no compression extensions), for the core. `externals` maps a buffer URI, as written
 * in the .gltf, to its bytes (images need not be given). Throws a ChairfitError (code "invalid-input")
 * whose message names the file and the problem, e.g. corrupt Draco data.
 *
 * options: {fileName, component ('decompress': the message starts "chairfit <component>: <fileName>: "),
 *           loadDracoDecoder, loadMeshoptDecoder (async functions returning the decoder modules; the
 *           defaults load draco3dgltf and meshoptimizer from node_modules)}
 */
export async function decompressGltf(bytes, externals = {}, options = {}) {
  const fileName = options.fileName || 'model.glb';
  const component = options.component || 'decompress';
  const fail = (problem, cause) => {
    const e = new ChairfitError('invalid-input', `chairfit ${component}: ${fileName}: ${problem}`);
    if (cause !== undefined) e.cause = cause;
    return e;
  };
  const data = asBytes(bytes);
  if (!data) throw fail('expected bytes (Uint8Array or ArrayBuffer)');

  let json;
  const resources = {};
  if (isGlb(data)) {
    let parts;
    try { parts = splitGlb(data); } catch (e) { throw fail(e.message); }
    json = parts.json;
    if (parts.bin) resources[GLB_BUFFER] = parts.bin;
  } else {
    const text = jsonTextOf(data);
    json = text === null ? null : parseJson(text);
    if (!json) throw fail('not a glTF file: neither GLB nor JSON');
  }
  const used = compressionUsedIn(json);

  // External buffers come from `externals`; a meshopt fallback buffer is never read, so it may be absent.
  const buffers = Array.isArray(json.buffers) ? json.buffers : [];
  for (const b of buffers) {
    if (!b || typeof b.uri !== 'string' || b.uri.startsWith('data:')) continue;
    const given = asBytes(externals[b.uri]);
    if (given) resources[b.uri] = given;
    else if (isMeshoptFallback(b)) resources[b.uri] = new Uint8Array(b.byteLength || 0);
    else throw fail(`missing buffer file '${b.uri}' named by the .gltf`);
  }
  // External images are not needed: they are left out of the decoded copy and their URIs put back.
  const missingImages = new Map();
  const images = Array.isArray(json.images) ? json.images : [];
  images.forEach((img, i) => {
    if (img && typeof img.uri === 'string' && !img.uri.startsWith('data:') && img.bufferView === undefined) {
      const given = asBytes(externals[img.uri]);
      if (given) resources[img.uri] = given;
      else missingImages.set(i, img.uri);
    }
  });

  const dependencies = {};
  try {
    if (used.includes('KHR_draco_mesh_compression'))
      dependencies['draco3d.decoder'] = await cachedDecoder(options.loadDracoDecoder || loadDracoFromPackage);
    if (used.includes('EXT_meshopt_compression'))
      dependencies['meshopt.decoder'] = await cachedDecoder(options.loadMeshoptDecoder || loadMeshoptFromPackage);
  } catch (e) {
    throw fail(`could not load the decoder for ${used.join(' and ')}: ${e && e.message ? e.message : e}`, e);
  }

  // Silent: its warnings (e.g. an unknown extension, put back below) would be extra stderr lines in the CLI.
  const io = new WebIO().setLogger(new Logger(Logger.Verbosity.SILENT)).registerExtensions(ALL_EXTENSIONS).registerDependencies(dependencies);
  const known = new Set(ALL_EXTENSIONS.map((E) => E.EXTENSION_NAME));

  let doc;
  try {
    doc = await io.readJSON({ json, resources });
  } catch (e) {
    // An abort inside the Draco wasm can leave that module unusable: load a fresh one next time.
    if (used.includes('KHR_draco_mesh_compression')) decoderCache.delete(options.loadDracoDecoder || loadDracoFromPackage);
    throw fail(decodeProblem(e, used), e);
  }

  let out;
  try {
    const root = doc.getRoot();
    for (const ext of root.listExtensionsUsed()) if (COMPRESSION_EXTENSIONS.includes(ext.extensionName)) ext.dispose();
    // One buffer for the GLB: move every accessor into the first and drop the rest (e.g. meshopt fallbacks).
    const kept = root.listBuffers();
    if (kept.length === 0 && root.listAccessors().length > 0) kept.push(doc.createBuffer());
    for (const accessor of root.listAccessors()) accessor.setBuffer(kept[0]);
    for (let i = 1; i < kept.length; ++i) kept[i].dispose();
    if (kept[0]) kept[0].setURI('');
    out = await io.writeJSON(doc, { format: 'GLB' });
  } catch (e) {
    throw fail(`cannot rewrite the decompressed model: ${e && e.message ? e.message : e}`, e);
  }
  restoreFromOriginal(out.json, json, known, missingImages);
  const bin = Object.values(out.resources)[0];
  return packGlb(out.json, bin ? asBytes(bin) : null);
}
