// Compressed glTF geometry (KHR_draco_mesh_compression, EXT_meshopt_compression) made plain in JavaScript,
// before the bytes reach the core, so that the C++ core needs no Draco or meshopt decoder (it still refuses
// compressed files from callers that skip this step). Shared by the CLI, the browser worker and the tests.
//
// needsDecompression() only reads the JSON, so it is cheap and loads nothing. decompressGltf() loads the
// implementation (decompress_gltf.js: glTF Transform and the decoders) on first use: most files never
// need it, and in the browser it is a separate chunk, fetched from the app's own origin only when a
// compressed file arrives.

/** The extensions decompressGltf removes. (KHR_meshopt_compression is not read by glTF Transform yet.) */
export const COMPRESSION_EXTENSIONS = ['KHR_draco_mesh_compression', 'EXT_meshopt_compression'];

// The helpers below are shared with decompress_gltf.js; they are not part of the documented API.
export const GLB_MAGIC = 0x46546c67; // 'glTF'
export const CHUNK_JSON = 0x4e4f534a;

export function asBytes(data) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  return null;
}

export function isGlb(bytes) {
  return bytes.byteLength >= 20 && new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(0, true) === GLB_MAGIC;
}

/** The JSON text of a GLB or .gltf, or null when it is neither (the core says what is wrong). */
export function jsonTextOf(bytes) {
  if (isGlb(bytes)) {
    const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const length = dv.getUint32(12, true);
    if (dv.getUint32(16, true) !== CHUNK_JSON || 20 + length > bytes.byteLength) return null;
    return new TextDecoder().decode(bytes.subarray(20, 20 + length));
  }
  let i = 0;
  if (bytes.length >= 3 && bytes[0] === 0xef && bytes[1] === 0xbb && bytes[2] === 0xbf) i = 3;
  while (i < bytes.length && (bytes[i] === 0x20 || bytes[i] === 0x0a || bytes[i] === 0x0d || bytes[i] === 0x09)) ++i;
  if (bytes[i] !== 0x7b) return null; // '{'
  return new TextDecoder().decode(bytes.subarray(i));
}

export function parseJson(text) {
  try {
    const j = JSON.parse(text);
    return j && typeof j === 'object' && !Array.isArray(j) ? j : null;
  } catch {
    return null;
  }
}

export function compressionUsedIn(json) {
  const names = new Set();
  for (const key of ['extensionsUsed', 'extensionsRequired']) {
    if (!Array.isArray(json[key])) continue;
    for (const e of json[key]) if (COMPRESSION_EXTENSIONS.includes(e)) names.add(e);
  }
  return [...names];
}

/**
 * The compression extensions a GLB or .gltf lists in extensionsUsed/extensionsRequired (decompressGltf
 * removes them); [] for anything else, including files that are not glTF or do not parse.
 */
export function compressionExtensionsOf(bytes) {
  const b = asBytes(bytes);
  if (!b) return [];
  const text = jsonTextOf(b);
  // Cheap test first: most files never name either extension, and then nothing is parsed.
  if (text === null || !COMPRESSION_EXTENSIONS.some((e) => text.includes(e))) return [];
  const json = parseJson(text);
  return json ? compressionUsedIn(json) : [];
}

/** True when the file uses Draco or meshopt compression, so decompressGltf must run before the core. */
export function needsDecompression(bytes) {
  return compressionExtensionsOf(bytes).length > 0;
}

/**
 * Decodes the Draco and meshopt data of a GLB or .gltf and returns plain GLB bytes (see
 * decompress_gltf.js); the implementation and its decoders are loaded on the first call.
 */
export async function decompressGltf(bytes, externals = {}, options = {}) {
  const impl = await import('./decompress_gltf.js');
  return impl.decompressGltf(bytes, externals, options);
}
