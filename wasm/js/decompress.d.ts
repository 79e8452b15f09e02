// Types for wasm/js/decompress.js.

/** The extensions decompressGltf removes: KHR_draco_mesh_compression, EXT_meshopt_compression. */
export const COMPRESSION_EXTENSIONS: readonly string[];

/** The compression extensions a GLB or .gltf lists in extensionsUsed/extensionsRequired; [] otherwise. */
export function compressionExtensionsOf(bytes: Uint8Array | ArrayBuffer): string[];

/** True when the file uses Draco or meshopt compression (reads only the JSON; loads nothing). */
export function needsDecompression(bytes: Uint8Array | ArrayBuffer): boolean;

/** draco3dgltf's decoder module (the result of its createDecoderModule()). */
export type DracoDecoderModule = object;
/** meshoptimizer's MeshoptDecoder, ready. */
export type MeshoptDecoderModule = object;

export interface DecompressOptions {
  /** named in error messages */
  fileName?: string;
  /** errors read "chairfit <component>: <fileName>: <problem>"; default "decompress" */
  component?: string;
  /** loads the Draco decoder; default: draco3dgltf from node_modules (node only) */
  loadDracoDecoder?: () => Promise<DracoDecoderModule>;
  /** loads the meshopt decoder; default: meshoptimizer's MeshoptDecoder */
  loadMeshoptDecoder?: () => Promise<MeshoptDecoderModule>;
}

/**
 * Plain GLB bytes (one BIN chunk, no external buffers, no compression extensions) for a Draco- or
 * meshopt-compressed GLB or .gltf. `externals` maps a buffer URI, as written in the .gltf, to its bytes.
 * Throws a ChairfitError (code "invalid-input") naming the file and the problem, e.g. corrupt Draco data.
 */
export function decompressGltf(
  bytes: Uint8Array | ArrayBuffer,
  externals?: Record<string, Uint8Array | ArrayBuffer>,
  options?: DecompressOptions,
): Promise<Uint8Array>;
