// Reading model files the user chose or dropped (a chair, or their own avatar): the model, and for a
// .gltf the .bin (and other) files it names, matched by file name. Everything stays in the browser.
import { MAX_FILE_BYTES } from './constants';

export interface ModelFile {
  fileName: string;
  bytes: Uint8Array;
  /** buffer URI as written in the .gltf -> bytes */
  externals: Record<string, Uint8Array>;
}

/** Which files a drop zone takes. */
export interface ModelKind {
  /** the model files it takes */
  pattern: RegExp;
  /** the message when no such file is among those chosen, after "<names>: " */
  notAModel: string;
}

export const CHAIR_FILES: ModelKind = {
  pattern: /\.(glb|gltf)$/i,
  notAModel: 'not a chair model. Choose a .glb file, or a .gltf file together with its .bin files.',
};

export const AVATAR_FILES: ModelKind = {
  pattern: /\.(glb|gltf|obj|ply)$/i,
  notAModel: 'not an avatar file. Choose a .glb, .obj or .ply file, or a .gltf file together with its .bin files.',
};

const lower = (s: string): string => s.toLowerCase();
const baseName = (uri: string): string => {
  let u = uri.split(/[?#]/)[0];
  try { u = decodeURIComponent(u); } catch { /* keep as written */ }
  return u.split(/[\\/]/).pop() ?? u;
};

/**
 * Buffer URIs (not data:) named in a .gltf's JSON; [] if it does not parse (the core will say why). A
 * meshopt fallback buffer is left out: it is never read, and exporters often do not write it.
 */
export function externalUrisOf(gltfBytes: Uint8Array): string[] {
  try {
    const json = JSON.parse(new TextDecoder().decode(gltfBytes)) as
      { buffers?: { uri?: unknown; extensions?: { EXT_meshopt_compression?: { fallback?: unknown } } }[] };
    return (json.buffers ?? [])
      .filter((b) => !b.extensions?.EXT_meshopt_compression?.fallback)
      .map((b) => b.uri)
      .filter((u): u is string => typeof u === 'string' && !u.startsWith('data:'));
  } catch {
    return [];
  }
}

/** A URI with its %-escapes decoded (as written when it has none or bad ones). */
function decodedUri(uri: string): string {
  try { return decodeURIComponent(uri); } catch { return uri; }
}

/** The model among the files (the first that matches), or undefined. */
export const findModel = (files: File[], kind: ModelKind): File | undefined => files.find((f) => kind.pattern.test(f.name));

/**
 * Reads the chosen files into one ModelFile. Throws an Error with a readable message when no model is
 * among them, a file is too big, or a .gltf's .bin is missing.
 */
export async function readModelFiles(files: File[], kind: ModelKind): Promise<ModelFile> {
  const model = findModel(files, kind);
  if (!model) {
    const shown = files.slice(0, 3).map((f) => f.name).join(', ');
    const names = files.length > 3 ? `${shown} and ${files.length - 3} other files` : shown || 'nothing';
    throw new Error(`${names}: ${kind.notAModel}`);
  }
  for (const f of files) {
    if (f.size > MAX_FILE_BYTES) throw new Error(`${f.name} is ${(f.size / 1048576).toFixed(0)} MB; the largest file chairfit takes is ${MAX_FILE_BYTES / 1048576} MB.`);
  }
  const bytes = new Uint8Array(await model.arrayBuffer());
  const externals: Record<string, Uint8Array> = {};
  if (/\.gltf$/i.test(model.name)) {
    const others = files.filter((f) => f !== model);
    const missing: string[] = [];
    for (const uri of externalUrisOf(bytes)) {
      const want = lower(baseName(uri));
      const match = others.find((f) => lower(f.name) === want);
      if (match) {
        const bytes = new Uint8Array(await match.arrayBuffer());
        externals[uri] = bytes;
        // glTF loaders ask for the file by its decoded path ("dining chair.bin" for "dining%20chair.bin"): give both.
        const decoded = decodedUri(uri);
        if (decoded !== uri) externals[decoded] = bytes;
      }
      else missing.push(baseName(uri));
    }
    if (missing.length > 0) {
      throw new Error(`${model.name} keeps its geometry in ${missing.join(', ')}. Choose or drop ${missing.length > 1 ? 'those files' : 'that file'} together with the .gltf.`);
    }
  }
  return { fileName: model.name, bytes, externals };
}

/** A copy of the externals whose buffers may be transferred to the worker while the originals are kept. */
export function copyExternals(externals: Record<string, Uint8Array>): Record<string, Uint8Array> {
  return Object.fromEntries(Object.entries(externals).map(([uri, bytes]) => [uri, bytes.slice()]));
}

/** A copy of a model file to send to the worker (its buffers are transferred), the original kept. */
export function copyModelFile(file: ModelFile): ModelFile {
  return { fileName: file.fileName, bytes: file.bytes.slice(), externals: copyExternals(file.externals) };
}
