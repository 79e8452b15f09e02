// The Draco decoder for the browser worker: draco3dgltf's decoder with its wasm bundled by Vite as a
// local asset, so decoding a Draco file fetches nothing outside the app's own origin. Both are dynamic
// imports: a visitor who never opens a Draco file never downloads them.
import type { DecompressOptions } from '../../wasm/js/decompress.js';

export async function loadDracoDecoder(): Promise<object> {
  const [factory, wasm] = await Promise.all([
    import('draco3dgltf/draco_decoder_gltf_nodejs.js'),
    import('draco3dgltf/draco_decoder_gltf.wasm?url'),
  ]);
  return factory.default({ locateFile: (path: string) => (path.endsWith('.wasm') ? wasm.default : path) });
}

/** decompressGltf options for the worker (meshopt's decoder embeds its wasm, so the default serves). */
export const browserDecoders: Pick<DecompressOptions, 'loadDracoDecoder'> = { loadDracoDecoder };
